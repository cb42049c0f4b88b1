"""Grids whose outer boundary reaches the requested farfield: march_to_farfield on model marches,
and the hyperbolic C and O airfoil grids whose lines fell short where they fan out (NACA 0012 C
121 x 31 from 1e-5 reached 11.4 of 15 chords, blunt 2412 O 350 x 31 from 1e-6 8.5)."""
import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.airfoil.farfield_reach import REACHED, march_to_farfield
from meshloom.structured.hyperbolic import layer_distances

from conftest import corner_cross_products


class ModelMarch:
    """A march whose reach is ``reach(distance)``; it counts its calls and folds beyond ``folds``."""

    def __init__(self, reach, folds=np.inf):
        self.reach, self.folds, self.asked = reach, folds, []

    def __call__(self, distance):
        self.asked.append(distance)
        if distance > self.folds:
            raise meshloom.MeshingError(f"folds at {distance}")
        return {"distance": distance, "reach": self.reach(distance)}


def reach_of(built):
    return built["reach"]


@pytest.mark.parametrize("reach", [lambda d: 0.7 * d + 0.3, lambda d: 0.55 * d, lambda d: 0.8 * d - 0.004 * d ** 2])
def test_a_short_march_is_corrected_to_the_farfield(reach):
    march = ModelMarch(reach)
    result = march_to_farfield(march, 15.0, reach_of)
    assert reach(15.0) < REACHED * 15  # the first march fell short
    assert REACHED * 15 <= result.reached <= 1.01 * 15
    assert result.reached == reach(result.aimed) == result.grid["reach"]
    assert result.aimed > 15 and 1 <= result.passes <= 2 and result.stopped is None
    assert march.asked[0] == 15.0 and len(march.asked) == result.passes + 1
    assert result.first["distance"] == 15.0


def test_a_march_that_reaches_is_marched_once():
    march = ModelMarch(lambda d: 1.001 * d)
    result = march_to_farfield(march, 15.0, reach_of)
    assert march.asked == [15.0] and result.passes == 0 and result.aimed == 15.0
    assert result.grid is result.first


def test_a_correction_that_folds_keeps_the_best_march_and_says_why():
    reach = lambda d: 0.5 * d - 0.006 * d ** 2  # noqa: E731 (the first correction, to ~37, falls short)
    march = ModelMarch(reach, folds=40.0)  # and the second (~60) folds
    result = march_to_farfield(march, 15.0, reach_of)
    assert result.passes == 1 and result.aimed == march.asked[1] < 40 < march.asked[2]
    assert result.reached == reach(result.aimed) < REACHED * 15
    assert "folds" in result.stopped and f"{march.asked[2]:.3g}" in result.stopped


def test_a_correction_that_comes_no_nearer_ends_the_tries():
    march = ModelMarch(lambda d: min(d, 12.0) if d <= 15 else 11.0)
    result = march_to_farfield(march, 15.0, reach_of)
    assert len(march.asked) == 2 and result.passes == 0 and result.reached == 12.0
    assert "no nearer" in result.stopped
    assert march_to_farfield(ModelMarch(lambda d: 0.5 * d), 15.0, reach_of, passes=0).passes == 0


@pytest.mark.parametrize("kw,match", [(dict(farfield=0.0), "farfield must be"), (dict(farfield=float("nan")),
                                      "farfield must be"), (dict(passes=-1), "passes"), (dict(passes=1.5), "passes")])
def test_bad_requests(kw, match):
    args = dict(march=ModelMarch(lambda d: d), farfield=15.0, nearest=reach_of) | kw
    with pytest.raises(meshloom.InputError, match=match):
        march_to_farfield(**args)


CASES = [("0012", True, "C", 121, 31, 1e-5), ("0012", True, "C", 121, 61, 1e-5), ("0012", True, "C", 350, 100, 1.04e-5),
         ("23012", True, "C", 250, 31, 1e-5), ("23012", False, "C", 250, 61, 1e-6), ("2412", False, "O", 350, 31, 1e-6),
         ("2412", True, "O", 200, 61, 1e-5), ("0012", False, "O", 121, 31, 1e-5)]


@pytest.mark.parametrize("code,sharp,topology,ni,nj,first", CASES,
                         ids=[f"{c}{'' if s else '-blunt'}-{t}-{ni}x{nj}" for c, s, t, ni, nj, _ in CASES])
def test_hyperbolic_airfoil_grids_reach_the_farfield(code, sharp, topology, ni, nj, first):
    result = airfoil_grid(naca(code, sharp_te=sharp), topology, ni=ni, nj=nj, first_cell=first, farfield=15.0)
    r = result.report()
    # The nearest outer point (measured here, not by the report) is at the farfield, not far over.
    outer, chord = result.grid.points[:, -1], result.airfoil.chord
    nearest = np.linalg.norm(outer[:, None] - result.airfoil.points[None], axis=-1).min(axis=1) / chord
    assert 0.98 * 15 <= nearest.min() <= 1.1 * 15
    assert r["farfield_min"] == pytest.approx(nearest.min())
    assert not any("outer boundary is" in note for note in result.notes)
    # The first cell is still the request, the grid unfolded.
    assert abs(r["first_cell_min"] / first - 1) < 1e-6 and abs(r["first_cell_max"] / first - 1) < 1e-6
    assert r["folded_cells"] == 0 and corner_cross_products(result.grid.points).min() > 0
    # The march went farther only where it fell short, and the note says to where.
    assert result.marched_to >= 15
    if result.marched_to > 15:
        assert any(f"marched to {result.marched_to:.3g} chords" in note for note in result.notes)
    # The layers the march was given grow geometrically; the marched block's normal growth stays
    # near theirs. Left out: a blunt C-grid's base block (it grows along the wake from the base's
    # first cell) and the lines from its two trailing-edge corners, whose first cells the corner
    # sets whatever the distance marched (0.36 at 23012 blunt C 250 x 61, 1e-6, at j = 0).
    steps = np.diff(np.r_[0.0, layer_distances(nj, first * chord, result.marched_to * chord)])
    lines = np.ones(len(result.grid.points), bool)
    if topology == "C" and not sharp:
        lines[list(result.wall)] = False
    along = np.linalg.norm(np.diff(result.grid.points[lines], axis=1), axis=-1)
    growth = (np.maximum(along[:, 1:] / along[:, :-1], along[:, :-1] / along[:, 1:]) - 1).max()
    assert growth < 1.15 * (steps[1] / steps[0] - 1) + 0.01


def test_the_farthest_point_moves_out_with_the_correction_only_where_lines_did_not_lag():
    # A C-grid's wake lines reached the farfield before the correction (the nose lines lagged):
    # marched farther, the outflow corners lie farther out, by no more than the march went farther.
    coarse = airfoil_grid(naca("0012"), "C", ni=121, nj=31, first_cell=1e-5, farfield=15.0)
    far = coarse.farfield_distances()
    assert coarse.marched_to > 1.2 * 15
    corner = np.hypot(15.0, coarse.grid.points[-1, -1, 1])  # from the trailing edge to the outflow corner
    assert far.max() == pytest.approx(corner, rel=1e-3)
    assert coarse.grid.points[-1, -1, 1] <= 1.01 * coarse.marched_to
