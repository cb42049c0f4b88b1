"""The hyperbolic O-grid around a sharp trailing edge: the corner's grid line marches the requested
layer distances and the wall-normal spacing does not jump near it (it used to stall and then jump
by a factor of ~140 on NACA 0012, 350 x 100); the elliptic solve around it holds that line."""
import numpy as np
import pytest

from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.structured.hyperbolic import layer_distances

FIRST, FAR = 1.04e-5, 15.0
CASES = [(code, ni, nj) for code in ("0012", "4415") for ni, nj in ((350, 100), (176, 50))]


@pytest.fixture(scope="module", params=CASES, ids=lambda c: f"{c[0]}-{c[1]}x{c[2]}")
def o_grid(request):
    code, ni, nj = request.param
    return airfoil_grid(naca(code), "O", ni=ni, nj=nj, first_cell=FIRST, farfield=FAR)


def normal_spacing(points):
    return np.linalg.norm(np.diff(points, axis=1), axis=-1)


def test_no_folds_and_growth_like_a_c_grid(o_grid):
    report = o_grid.report()
    assert report["folded_cells"] == 0
    assert report["max_normal_growth"] < 0.5
    g = o_grid.grid.points
    assert np.array_equal(g[0], g[-1])  # the branch cut through the trailing edge
    ni, nj = g.shape[:2]
    c_grid = airfoil_grid(o_grid.airfoil, "C", ni=ni, nj=nj, first_cell=FIRST, farfield=FAR).report()
    assert report["max_normal_growth"] < 1.25 * c_grid["max_normal_growth"]
    # Growth was not bought with skew: off the two trailing-edge cells it stays moderate.
    assert report["max_skew_deg_excluding_trailing_edge"] < 25


def test_trailing_edge_line_marches_the_layer_increments(o_grid):
    g = o_grid.grid.points
    chord = o_grid.airfoil.chord
    # The layers the march was given: to the farfield, or farther where it fell short (176 x 50).
    assert o_grid.marched_to >= FAR
    d = layer_distances(g.shape[1], FIRST * chord, o_grid.marched_to * chord)
    increments = np.diff(np.concatenate([[0.0], d]))
    assert np.allclose(normal_spacing(g)[0], increments, rtol=1e-9)


def test_symmetric_section_keeps_the_trailing_edge_line_on_its_axis():
    g = airfoil_grid(naca("0012"), "O", ni=176, nj=50, first_cell=FIRST, farfield=FAR).grid.points
    assert np.abs(g[0, :, 1]).max() < 1e-9 * FAR
    assert np.all(np.diff(g[0, :, 0]) > 0)  # straight downstream


def test_no_spacing_jump_on_the_lines_next_to_the_trailing_edge(o_grid):
    s = normal_spacing(o_grid.grid.points)
    near = np.r_[0:4, -4:0]
    ratio = s[near, 1:] / s[near, :-1]
    assert ratio.min() > 1 / 1.5 and ratio.max() < 1.5


def test_first_cell_is_the_request_off_the_corner(o_grid):
    g = o_grid.grid.points
    wall, first = g[1:-1, 0], g[1:-1, 1]
    tangent = g[2:, 0] - g[:-2, 0]
    off = first - wall
    height = np.abs(tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]) / np.linalg.norm(tangent, axis=1)
    assert np.allclose(height, FIRST * o_grid.airfoil.chord, rtol=0.01)


def test_c_grid_has_no_corner_to_treat():
    """The C-grid's curve turns only slightly at the trailing edge (toward the grid): its lines keep
    the growth of the layer distances."""
    r = airfoil_grid(naca("0012"), "C", ni=350, nj=100, first_cell=FIRST, farfield=FAR).report()
    d = layer_distances(100, FIRST, FAR)
    geometric = float(np.max(np.diff(d)[1:] / np.diff(d)[:-1]) - 1)
    assert r["folded_cells"] == 0
    assert r["max_normal_growth"] < 1.1 * geometric


@pytest.mark.parametrize("code", ["0012", "4415"])
def test_elliptic_o_grid_holds_the_trailing_edge_line_and_meets_the_wall_targets(code):
    # Solved through, the sharp edge's corner line folds its cells; held on the bisector (a
    # Dirichlet cut, the edge point without wall control) the solve converges around it.
    hyperbolic = airfoil_grid(naca(code), "O", ni=176, nj=50, first_cell=1.04e-5, farfield=15.0)
    grid = airfoil_grid(naca(code), "O", ni=176, nj=50, first_cell=1.04e-5, farfield=15.0, method="elliptic")
    report = grid.report()
    assert any(n.startswith("elliptic:") and "residual" in n for n in grid.notes)
    assert not any("not converged" in n for n in grid.notes)
    assert report["folded_cells"] == 0
    assert report["wall_orthogonality_max_deviation_deg"] < 0.5
    assert abs(report["first_cell_min"] / 1.04e-5 - 1) < 0.01 and abs(report["first_cell_max"] / 1.04e-5 - 1) < 0.01
    np.testing.assert_array_equal(grid.grid.points[0], hyperbolic.grid.points[0])
    np.testing.assert_array_equal(grid.grid.points[-1], grid.grid.points[0])
    assert np.abs(grid.grid.points[1:-1] - hyperbolic.grid.points[1:-1]).max() > 1e-3  # the rest was solved
