"""Blunt trailing-edge C-grids: the surface graded from the TE corners (redistribute's te_growth)."""
import math

import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.airfoil.base_block import BASE_GROWTH
from meshloom.airfoil.section import redistribute, usual_te_spacing
from meshloom.structured.stretching import ramped_tanh, tanh_two_sided

FIRST = 1e-5


def spacings(points):
    return np.linalg.norm(np.diff(points, axis=0), axis=1)


def worst_neighbour_ratio(ds):
    r = ds[1:] / ds[:-1]
    return float(np.maximum(r, 1 / r).max())


def mid_chord_spacing(points):
    """The spacing of the upper-surface interval nearest x = 0.5 (points in Selig order)."""
    ds = spacings(points)
    x = 0.5 * (points[1:, 0] + points[:-1, 0])
    upper = np.arange(len(ds)) < len(ds) // 2
    return float(ds[upper][np.argmin(np.abs(x[upper] - 0.5))])


def wall_line(result):
    lo, hi = result.wall
    return result.grid.points[lo:hi + 1, 0]


def test_ramped_tanh_meets_both_ends_and_bounds_the_ratio():
    s = ramped_tanh(126, 1e-5, 1.2, 3e-3, 1.5e-3)
    ds = np.diff(s)
    assert len(s) == 126 and s[0] == 0 and s[-1] == 1 and (ds > 0).all()
    assert ds[0] == pytest.approx(1e-5, rel=1e-12) and ds[-1] == pytest.approx(1.5e-3, rel=1e-6)
    m = math.ceil(math.log(3e-3 / 1e-5) / math.log(1.2))
    r = (3e-3 / 1e-5) ** (1 / m)
    assert np.allclose(ds[1:m + 1] / ds[:m], r, rtol=1e-9)  # the ramp, one ratio <= 1.2
    assert ds[m] == pytest.approx(3e-3, rel=1e-6)  # where the tanh takes over
    assert worst_neighbour_ratio(ds) <= 1.2 + 1e-9
    # A first spacing already at the blend spacing: the plain tanh.
    assert np.array_equal(ramped_tanh(40, 0.02, 1.2, 0.01, 0.01), tanh_two_sided(40, 0.02, 0.01))


@pytest.mark.parametrize("growth", [1.0, 0.8, -1.2, math.nan, math.inf])
def test_ramped_tanh_rejects_bad_ratios(growth):
    with pytest.raises(meshloom.InputError, match="growth"):
        ramped_tanh(100, 1e-5, growth, 1e-2, 1e-2)


def test_ramped_tanh_says_how_many_points_the_ramp_takes():
    with pytest.raises(meshloom.InputError, match="takes 38 cells"):
        ramped_tanh(40, 1e-5, 1.2, 1e-2, 1e-2)


@pytest.mark.parametrize("code", ["0012", "2412"])
@pytest.mark.parametrize("growth", [1.15, 1.2])
def test_redistribute_grades_from_the_trailing_edge_corners(code, growth):
    blunt = naca(code, n=401, sharp_te=False)
    n, le = 252, 1.6e-3
    foil = redistribute(blunt, n, le, FIRST, 2, te_growth=growth)
    p = foil.points
    ds = spacings(p)
    assert p.shape == (n, 2) and foil.le_index == n // 2  # even n: the upper surface has the extra point
    # Exact corner points and spacings (in chords) at both TE points.
    assert np.array_equal(p[0], blunt.points[0]) and np.array_equal(p[-1], blunt.points[-1])
    assert ds[0] == pytest.approx(FIRST * foil.chord, rel=1e-3)
    assert ds[-1] == pytest.approx(FIRST * foil.chord, rel=1e-3)
    # Monotone along the surface: x falls to the LE and rises after it.
    assert (np.diff(p[: foil.le_index + 1, 0]) < 0).all() and (np.diff(p[foil.le_index:, 0]) > 0).all()
    # Chords between spline points against arc length: the bound holds to ~1e-4.
    assert worst_neighbour_ratio(ds) <= growth + 2e-3
    # The ramp ends at the usual TE spacing: the tanh from there runs as with that TE spacing.
    usual = redistribute(blunt, n, le, usual_te_spacing(n), 2)
    plain = redistribute(blunt, n, le, FIRST, 2)
    # 0012: 0.0141 usual, 0.0283 from the first cell, graded 0.0205 at 1.2 (the ramp takes 32
    # points a side) and 0.0234 at 1.15 (41).
    assert mid_chord_spacing(plain.points) > 1.9 * mid_chord_spacing(usual.points)
    assert mid_chord_spacing(p) < (0.75 if growth == 1.2 else 0.9) * mid_chord_spacing(plain.points)
    if growth == 1.2:
        assert mid_chord_spacing(p) < 1.5 * mid_chord_spacing(usual.points)


def test_redistribute_blend_spacing_sets_where_the_ramp_ends():
    blunt = naca("0012", n=401, sharp_te=False)
    foil = redistribute(blunt, 252, 1.6e-3, FIRST, 2, te_growth=1.2, te_blend_spacing=1e-3)
    ds = spacings(foil.points)
    m = math.ceil(math.log(1e-3 / FIRST) / math.log(1.2))
    assert ds[m] == pytest.approx(1e-3 * foil.chord, rel=1e-3)
    assert ds[m - 1] < ds[m] and ds[m - 1] == pytest.approx(1e-3 * foil.chord / (1e-3 / FIRST) ** (1 / m), rel=1e-3)
    assert worst_neighbour_ratio(ds) <= 1.2 + 2e-3


@pytest.mark.parametrize("kwargs,match", [
    (dict(te_growth=1.0), "above 1"), (dict(te_growth=0.9), "above 1"), (dict(te_growth=-2), "positive"),
    (dict(te_growth=math.nan), "positive"), (dict(te_growth=math.inf), "positive"), (dict(te_growth=True), "ratio"),
    (dict(te_growth="fast"), "number"), (dict(te_growth=1.2, te_blend_spacing=0.0), "positive"),
    (dict(te_growth=1.2, te_blend_spacing=math.nan), "positive"), (dict(te_blend_spacing=1e-3), "te_growth too"),
])
def test_redistribute_bad_ramps(kwargs, match):
    with pytest.raises(meshloom.InputError, match=match):
        redistribute(naca("0012", sharp_te=False), 252, 1.6e-3, FIRST, 2, **kwargs)


def test_redistribute_ramp_that_does_not_fit_is_an_input_error():
    blunt = naca("0012", sharp_te=False)
    with pytest.raises(meshloom.InputError, match="ramp"):
        redistribute(blunt, 60, 4e-3, FIRST, 2, te_growth=1.2)
    # At 1.1 the ramp takes 61 of 127 points a side, and the tanh on the rest would grow by 1.13.
    with pytest.raises(meshloom.InputError, match=r"grows by 1\.1[0-9]* .*more than the growth 1\.1"):
        redistribute(blunt, 252, 1.6e-3, FIRST, 2, te_growth=1.1)
    ds = spacings(redistribute(blunt, 300, 1.6e-3, FIRST, 2, te_growth=1.1).points)  # more points: fits
    assert worst_neighbour_ratio(ds) <= 1.1 + 2e-3


@pytest.fixture(scope="module")
def sharp_mid():
    return mid_chord_spacing(wall_line(airfoil_grid(naca("0012"), "C", 350, 100, first_cell=FIRST, farfield=15)))


@pytest.mark.parametrize("method", ["hyperbolic", "elliptic", "layers"])
def test_blunt_c_grid_surface_is_graded_from_the_corners(method, sharp_mid):
    r = airfoil_grid(naca("0012", sharp_te=False), "C", 350, 100, first_cell=FIRST, farfield=15, method=method)
    wall = wall_line(r)
    ds = spacings(wall)
    assert ds[0] == pytest.approx(FIRST, rel=1e-3) and ds[-1] == pytest.approx(FIRST, rel=1e-3)
    assert worst_neighbour_ratio(ds) <= BASE_GROWTH + 2e-3
    # Mid-chord toward the sharp-TE grid's 0.0141: 0.0205, from 0.0283 with the tanh from the
    # first cell (the ramp's 32 points a side are the tanh's fewer).
    assert mid_chord_spacing(wall) < 1.5 * sharp_mid
    assert mid_chord_spacing(wall) < 0.75 * 0.0283
    rep = r.report()
    assert rep["folded_cells"] == 0
    assert rep["base_first_cell"] == pytest.approx(FIRST, rel=0.01)
    assert rep["base_interface_size_ratio"] < 1.2
    assert abs(rep["first_cell_min"] / FIRST - 1) < 0.02 and abs(rep["first_cell_max"] / FIRST - 1) < 0.02
    assert not any("not graded" in n for n in r.notes)
    if method == "elliptic":
        assert rep["converged"] and rep["elliptic_residual"] <= 1e-8


def test_blunt_c_grid_te_growth_option():
    foil = naca("0012", sharp_te=False)
    r = airfoil_grid(foil, "C", 350, 60, first_cell=FIRST, farfield=15, te_growth=1.15)
    ds = spacings(wall_line(r))
    assert worst_neighbour_ratio(ds) <= 1.15 + 2e-3 and ds[0] == pytest.approx(FIRST, rel=1e-3)
    assert worst_neighbour_ratio(ds) > 1.14  # the ramp's own ratio, not the default's 1.2 nor none
    assert r.report()["folded_cells"] == 0
    with pytest.raises(meshloom.InputError, match="te_growth"):  # does not fit 350: asked for, refused
        airfoil_grid(foil, "C", 350, 60, first_cell=FIRST, farfield=15, te_growth=1.1)
    # A te_spacing the user gave is not graded unless te_growth says so.
    given = wall_line(airfoil_grid(foil, "C", 350, 60, first_cell=FIRST, farfield=15, te_spacing=2 * FIRST))
    assert spacings(given)[0] == pytest.approx(2 * FIRST, rel=1e-3)
    assert mid_chord_spacing(given) > 0.026  # the one tanh from 2e-5: 0.027 mid-chord


def test_blunt_c_grid_with_too_few_points_for_the_ramp_falls_back_and_says_so():
    foil = naca("0012", sharp_te=False)
    r = airfoil_grid(foil, "C", 120, 40, first_cell=FIRST, farfield=10)
    assert any("not graded" in n for n in r.notes)
    assert spacings(wall_line(r))[0] == pytest.approx(FIRST, rel=1e-3)
    assert r.report()["folded_cells"] == 0
    with pytest.raises(meshloom.InputError, match="ramp"):  # asked for: refused
        airfoil_grid(foil, "C", 120, 40, first_cell=FIRST, farfield=10, te_growth=1.2)


@pytest.mark.parametrize("value", [1.0, 0.5, math.nan, math.inf, True, "1.2x"])
def test_airfoil_grid_bad_te_growth(value):
    with pytest.raises(meshloom.InputError, match="te_growth"):
        airfoil_grid(naca("0012", sharp_te=False), "C", 350, 100, te_growth=value)


def test_h_grid_refuses_te_growth():
    with pytest.raises(meshloom.InputError, match="te_growth"):
        airfoil_grid(naca("0012"), "H", 200, 40, te_growth=1.2)


def test_a_ramp_of_a_billion_cells_is_refused_before_it_is_built():
    import time

    start = time.perf_counter()
    with pytest.raises(meshloom.InputError, match="takes .* cells"):
        ramped_tanh(50, 1e-6, 1 + 1e-8, 0.1, 0.01)
    assert time.perf_counter() - start < 1.0  # no 1e9-cell ramp was summed first


def test_te_growth_that_grades_nothing_says_so():
    grid = airfoil_grid(naca("0012"), "C", ni=200, nj=40, first_cell=1e-4, farfield=10, te_growth=1.2)
    assert any("te_growth 1.2 has no effect" in note for note in grid.report()["notes"])
