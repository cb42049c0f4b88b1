"""Airfoil grids under the requests of a robustness sweep (NACA 4- and 5-digit sections, C/O/H,
every method, coarse to fine, first cells 1e-6 to 1e-2, farfields 5 to 50): what the sweep found
returned silently, misreported or refused where a grid could be built."""

import importlib

import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.airfoil.wall_spacing import points_for_growth
from meshloom.structured.quality import grid_quality

from conftest import corner_cross_products


def test_report_counts_dart_cells_as_folded():
    result = airfoil_grid(naca("0012"), "C", ni=121, nj=31, first_cell=1e-4, farfield=10)
    p = result.grid.points
    i, j = 60, 10  # pull one corner across its cell's diagonal: a dart, centre Jacobian still positive
    p[i + 1, j + 1] = p[i, j] + 0.4 * (p[i + 1, j + 1] - p[i, j])
    assert grid_quality(result.grid).folded == 0 and (corner_cross_products(p) <= 0).sum() == 1
    assert result.report()["folded_cells"] == 1


def test_a_dart_at_a_blunt_base_corner_is_raised_not_returned():
    # A first cell (0.01) over twice the base's thickness (0.0044): the second layer's cells at the
    # base corners are darts that the marching's area test passes.
    with pytest.raises(meshloom.MeshingError, match=r"O-grid's block .* non-positive corner Jacobian.*first_cell"):
        airfoil_grid(naca("23021", sharp_te=False), "O", ni=121, nj=100, first_cell=0.01, farfield=50)


def test_blunt_o_grid_report_leaves_the_base_corners_out():
    foil = naca("6409", sharp_te=False)
    result = airfoil_grid(foil, "O", ni=121, nj=31, first_cell=1e-3, farfield=5, method="elliptic")
    p = result.grid.points
    # The wall ranges end at the base's corners, the two trailing-edge points of the contour.
    ends = sorted({i for _, _, r in result.walls for i in r})
    assert [tuple(p[i, 0]) for i in ends] == [tuple(foil.points[-1]), tuple(foil.points[0]), tuple(foil.points[-1])]
    r = result.report()
    assert abs(r["first_cell_min"] / 1e-3 - 1) < 0.01 and abs(r["first_cell_max"] / 1e-3 - 1) < 0.01
    assert r["folded_cells"] == 0


def nearest_farfield(result):
    outer = result.grid.points[:, -1]
    return np.linalg.norm(outer[:, None] - result.airfoil.points[None], axis=-1).min()


def test_a_farfield_short_of_the_request_is_corrected_or_noted():
    # 31 points from 1e-5 to 15 chords: the large outer steps are shortened where the lines fan out
    # (11.4 chords at the nose); the grid is marched farther until its nearest point is at 15.
    coarse = airfoil_grid(naca("0012"), "C", ni=121, nj=31, first_cell=1e-5, farfield=15)
    assert nearest_farfield(coarse) >= 0.98 * 15
    assert not any("outer boundary is" in note for note in coarse.notes)
    # The hyperbolic grid marched to 5.58 chords for a farfield of 5 folds in the elliptic solve:
    # it is solved on the grid marched to 5, whose shortfall is said, with how much it is.
    short = airfoil_grid(naca("6409", sharp_te=False), "O", ni=121, nj=31, first_cell=1e-3, farfield=5,
                         method="elliptic")
    reached = nearest_farfield(short)
    assert reached < 0.98 * 5 and short.marched_to == 5 and short.report()["folded_cells"] == 0
    percent = f"{100 * (1 - reached / 5):.2g} % short"
    assert any(f"outer boundary is {reached:.3g} chords" in note and f"5 requested, {percent}" in note
               for note in short.notes)
    assert any("folds in the solve; solved on the grid marched to 5 chords" in note for note in short.notes)
    marched = airfoil_grid(naca("6409", sharp_te=False), "O", ni=121, nj=31, first_cell=1e-3, farfield=5)
    assert marched.marched_to > 5 and nearest_farfield(marched) >= 0.98 * 5


@pytest.mark.parametrize("code,topology,kw", [
    ("23021", "C", dict(ni=201, first_cell=1e-6, farfield=15, method="layers")),  # retry asked 7817 points
    ("4415", "O", dict(ni=350, first_cell=1e-3, farfield=5)),  # the sharp-TE corner sets the growth
    ("44012", "C", dict(ni=350, first_cell=1e-6, farfield=50, method="layers")),  # a retry's layers fold
])
def test_max_growth_keeps_a_built_grid_when_the_retries_cannot_meet_it(code, topology, kw):
    # Each grid builds at the geometric point count; the bound is out of reach by more points.
    # The first two used to end in an InputError ("max_growth 1.05 needs N points"), the third in
    # the retry's MeshingError.
    result = airfoil_grid(naca(code), topology, max_growth=1.05, **kw)
    nj = result.grid.index_shape[1]
    assert nj >= points_for_growth(kw["first_cell"], kw["farfield"], 1.05)
    r = result.report()
    assert r["folded_cells"] == 0 and r["max_normal_growth"] > 0.05
    assert corner_cross_products(result.grid.points).min() > 0
    assert any(f"max_growth 1.05: nj = {nj}" in note and "bound not met" in note for note in result.notes)


@pytest.mark.parametrize("kw,message", [
    (dict(first_cell="thin"), "first_cell must be a number"), (dict(first_cell=None), "first_cell must be a number"),
    (dict(farfield="far"), "farfield must be a number"), (dict(farfield=float("inf")), "farfield must be positive"),
    (dict(dissipation="a"), "dissipation must be a number"), (dict(wake_points=-3), "wake_points must be at least 2"),
    (dict(wake_points=1.5), "wake_points must be an integer"),
    (dict(first_cell="thin", max_growth=1.2), "first_cell must be a number"),
    (dict(ni=81.5), "ni must be a whole number"),
])
def test_bad_numbers_are_input_errors(kw, message):
    # Each was a TypeError, a ValueError or an error naming an internal function.
    args = {**dict(topology="C", ni=81, nj=21), **{k: v for k, v in kw.items() if k == "ni"}}
    kw = {k: v for k, v in kw.items() if k != "ni"}
    if "max_growth" in kw:
        del args["nj"]
    with pytest.raises(meshloom.InputError, match=message):
        airfoil_grid(naca("0012", n=101), **args, **kw)


@pytest.mark.parametrize("airfoil", ["0012", None])
def test_an_airfoil_that_is_not_one_is_an_input_error(airfoil):
    with pytest.raises(meshloom.InputError, match="airfoil must be an Airfoil"):
        airfoil_grid(airfoil, ni=81, nj=21)


def test_a_huge_max_growth_still_gives_the_fewest_points_a_grid_takes():
    # Three points reach the farfield within a ratio of 1e9; a grid needs five (was "nj >= 5, got 201 x 3").
    result = airfoil_grid(naca("0012", n=101), "C", ni=81, first_cell=1e-3, farfield=5, max_growth=1e9)
    assert result.grid.index_shape == (81, 5)
    assert any("bound met" in note for note in result.notes)


@pytest.mark.parametrize("topology,kw", [
    ("C", dict(ni=201, nj=31, first_cell=0.01, farfield=15, code="0006")),
    ("H", dict(ni=201, nj=31, first_cell=0.01, farfield=15, code="23021")),
    ("C", dict(ni=201, nj=61, first_cell=1e-4, farfield=15, code="0012", interior_control="none")),
])
def test_an_elliptic_fold_says_what_to_change_in_airfoil_grid_terms(topology, kw):
    # The solver's own advice ("start from a better initial grid or smooth the control functions
    # less") names nothing airfoil_grid takes; the grid it started from builds.
    code = kw.pop("code")
    with pytest.raises(meshloom.MeshingError, match=rf"elliptic solve of the {topology}-grid folds \(elliptic_2d "
                                                    r"folded cell .*method 'hyperbolic'.*first_cell"):
        airfoil_grid(naca(code), topology, method="elliptic", **kw)
    airfoil_grid(naca(code), topology, method="hyperbolic", **{k: v for k, v in kw.items() if k != "interior_control"})


def test_max_growth_returns_the_best_grid_built_when_a_retry_comes_out_worse(monkeypatch):
    airfoil_grids = importlib.import_module("meshloom.airfoil.airfoil_grid")  # the package's name is the function

    real, growths, built = airfoil_grids._airfoil_grid, iter([0.30, 0.31]), []

    def worse_on_retry(airfoil, nj, **kw):  # the retry's grid grows more than the first one
        grid = real(airfoil, nj=nj, **kw)
        grid.report = (lambda g: lambda: {"max_normal_growth": g})(next(growths))
        built.append(grid)
        return grid

    monkeypatch.setattr(airfoil_grids, "_airfoil_grid", worse_on_retry)
    result = airfoil_grid(naca("0012", n=101), "C", ni=81, first_cell=1e-3, farfield=5, max_growth=1.2)
    assert len(built) == 2 and result is built[0]
    assert f"nj = {result.grid.index_shape[1]} (max normal growth 0.3000" in result.notes[-1]
