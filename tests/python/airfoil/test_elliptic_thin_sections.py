"""Elliptic O-grids around thin sharp sections (issue 3): NACA 0006's nose (radius 0.004 chord)
folded its leading-edge cell under full Hilgenstock-White steps, which overshot and alternated; a
step that reverses the last one now moves the first line by at most half its height
(cpp/src/structured/elliptic/wall_control.cpp)."""
import numpy as np
import pytest

from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.structured import elliptic

FIRST_CELL = 1.04e-5


def signed_areas(p):
    d1 = p[1:, 1:] - p[:-1, :-1]
    d2 = p[:-1, 1:] - p[1:, :-1]
    return d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]


@pytest.mark.parametrize("code", ["0006", "0008"])
def test_thin_section_o_grid_is_unfolded_and_meets_the_wall_targets(code):
    # 0006 folded at (174, 0), iteration 41; 0008 converged but its first line strayed 1.6 heights.
    g = airfoil_grid(naca(code), "O", ni=350, nj=100, first_cell=FIRST_CELL, farfield=15.0, method="elliptic")
    r = g.report()
    assert r["folded_cells"] == 0
    assert r["wall_orthogonality_max_deviation_deg"] < 0.5
    assert abs(r["first_cell_min"] / FIRST_CELL - 1) < 0.01 and abs(r["first_cell_max"] / FIRST_CELL - 1) < 0.01
    assert not any("not converged" in note for note in g.notes)


def test_thin_section_o_grid_converges_from_the_hyperbolic_grid():
    # The solve airfoil_grid runs (held branch cut from the sharp trailing edge), on the thinnest
    # section tried and on a coarser grid, called directly for its convergence figures.
    start = airfoil_grid(naca("0004"), "O", ni=250, nj=80, first_cell=FIRST_CELL, farfield=15.0).grid.points
    r = elliptic(start, periodic_i=True, periodic_cut=False, first_cell=FIRST_CELL)
    assert r.converged and r.residual < 1e-8 < r.initial_residual
    assert r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 0.01
    sign = np.sign(signed_areas(start).sum())
    assert (sign * signed_areas(r.grid.points) > 0).all()
    np.testing.assert_array_equal(r.grid.points[0], start[0])  # the held cut stays
    np.testing.assert_array_equal(r.grid.points[:, 0], start[:, 0])  # the wall points stay


def test_thin_section_c_grid_is_unfolded_and_meets_the_wall_targets():
    g = airfoil_grid(naca("0006"), "C", ni=350, nj=100, first_cell=FIRST_CELL, farfield=15.0, method="elliptic")
    r = g.report()
    assert r["folded_cells"] == 0 and r["wall_orthogonality_max_deviation_deg"] < 0.5
    assert abs(r["first_cell_min"] / FIRST_CELL - 1) < 0.01 and abs(r["first_cell_max"] / FIRST_CELL - 1) < 0.01
    assert not any("not converged" in note for note in g.notes)


def nose_turn_deg(wall):
    """Largest turn of the wall polygon's direction at a point near the leading edge (min x)."""
    k = int(np.argmin(wall[:, 0]))
    e = np.diff(wall[k - 3:k + 4], axis=0)
    heading = np.unwrap(np.arctan2(e[:, 1], e[:, 0]))
    return float(np.degrees(np.abs(np.diff(heading))).max())


@pytest.mark.parametrize("code,expected", [("0004", 0.0018), ("0006", 0.0040), ("0012", 0.0159)])
def test_nose_radius_estimate(code, expected):
    # The analytic 1.1019 t^2; 0004's nose (0.0018) is narrower than its 201 points' spacing (0.002).
    assert naca(code).nose_radius == pytest.approx(expected, rel=0.25 if code == "0004" else 0.05)


@pytest.mark.parametrize("ni,nj,first", [(120, 40, 1e-5), (200, 60, 1e-3), (200, 60, 1e-4)])
def test_coarse_thin_section_nose_is_resolved_and_its_elliptic_o_grid_unfolded(ni, nj, first):
    # At the old default leading-edge spacing (0.4 / ni) NACA 0004's nose turned by 74 degrees at
    # 120 points, a corner the wall control leaves out, and the first two grids folded at the nose;
    # the third folded there until airfoil_grid stopped smoothing Q along xi.
    g = airfoil_grid(naca("0004"), "O", ni=ni, nj=nj, first_cell=first, farfield=15.0, method="elliptic")
    assert nose_turn_deg(g.grid.points[:, 0]) < 40
    r = g.report()
    assert r["folded_cells"] == 0 and r["wall_orthogonality_max_deviation_deg"] < 0.5
    assert abs(r["first_cell_min"] / first - 1) < 0.01 and abs(r["first_cell_max"] / first - 1) < 0.01
    assert not any("not converged" in note for note in g.notes)


def test_default_leading_edge_spacing_of_thick_sections_is_unchanged():
    g = airfoil_grid(naca("0012"), "O", ni=120, nj=40, first_cell=1e-5, farfield=15.0).grid.points[:, 0]
    k = int(np.argmin(g[:, 0]))
    assert np.linalg.norm(g[k + 1] - g[k]) == pytest.approx(0.4 / 120, rel=0.05)
