"""Thomas-Middlecoff interior control on C-grids (issue 3); the CLI's --interior-control is tested
in tests/python/cli/test_airfoil_cli.py."""
import numpy as np
import pytest

from meshloom.structured import elliptic
from meshloom.structured.hyperbolic import hyperbolic

NW = 12  # points per wake half


def teardrop_c_grid(first=0.01, growth=1.15, layers=16):
    """C-grid marched from a teardrop with a straight wake on y = 0: the grid is symmetric about
    that line, its wake cut (the first and last NW points of j = 0) lies on it."""
    wake = [[1 + 3 * (i / (NW - 1)) ** 1.3, 0.0] for i in range(1, NW)]
    t = -2 * np.pi * np.arange(41) / 40
    body = np.stack([np.cos(t), 0.5 * np.sin(t) * (1 - np.cos(t))], axis=1)
    curve = np.vstack([wake[::-1], body, wake])
    return hyperbolic(curve, first * np.cumsum(growth ** np.arange(layers)), ends=("constant-x", "constant-x")).points


def signed_areas(p):
    d1 = p[1:, 1:] - p[:-1, :-1]
    d2 = p[:-1, 1:] - p[1:, :-1]
    return d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]


def wall_fraction_deviation(p, j):
    """Largest difference between the normalized arc-length positions of line j's body part and
    those of the wall (j = 0, from trailing edge to trailing edge)."""
    def fractions(line):
        s = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
        return s / s[-1]
    body = slice(NW - 1, p.shape[0] - NW + 1)
    return np.abs(fractions(p[body, j]) - fractions(p[body, 0])).max()


@pytest.mark.parametrize("first_cell", [0.01, 0.008])
def test_c_grid_converges_unfolded_with_the_wall_targets(first_cell):
    p0 = teardrop_c_grid()
    r = elliptic(p0, wake_points=NW, first_cell=first_cell, interior_control="thomas-middlecoff")
    p = r.grid.points
    assert r.converged and r.residual < 1e-8 < r.initial_residual
    sign = np.sign(signed_areas(p0).sum())
    assert (sign * signed_areas(p) > 0).all()  # zero folded cells
    assert r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 0.01
    np.testing.assert_array_equal(p[:NW, 0], p[::-1][:NW, 0])  # the cut's two halves coincide


def test_wake_cut_keeps_its_symmetry_line():
    # Q at a cut point comes from the distribution across the cut, zero on this symmetric grid; the
    # outflow lines' value (-0.14 next to their corner) had pushed the cut 0.037 off y = 0.
    p0 = teardrop_c_grid()
    for wall in (True, False):
        p = elliptic(p0, wake_points=NW, wall_control=wall, interior_control="thomas-middlecoff").grid.points
        assert np.abs(p[:NW, 0, 1]).max() < 1e-7
        below = np.linalg.norm(p[1:NW - 1, 1] - p[1:NW - 1, 0], axis=-1)
        above = np.linalg.norm(p[::-1][1:NW - 1, 1] - p[1:NW - 1, 0], axis=-1)
        np.testing.assert_allclose(above, below, rtol=1e-5)


def test_lines_off_the_wall_keep_the_wall_point_distribution():
    # The point of Thomas-Middlecoff control: the near-wall j-lines take the wall's distribution,
    # closer than the initial (hyperbolic) grid's lines and than its own inverse control keeps them.
    p0 = teardrop_c_grid()
    tm = elliptic(p0, wake_points=NW, interior_control="thomas-middlecoff").grid.points
    initial = elliptic(p0, wake_points=NW, interior_control="initial").grid.points
    np.testing.assert_array_equal(tm[NW - 1:-NW + 1, 0], p0[NW - 1:-NW + 1, 0])  # the wall points stay
    for j in (2, 4, 8):
        assert wall_fraction_deviation(tm, j) < 0.8 * wall_fraction_deviation(p0, j)
        assert wall_fraction_deviation(tm, j) < 0.8 * wall_fraction_deviation(initial, j)
    assert wall_fraction_deviation(tm, 1) < 2e-3
