import numpy as np
import pytest

import meshloom
from meshloom.examples import elliptic_3d_walls as wx
from meshloom.examples.hyperbolic import sphere_band
from meshloom.structured import elliptic_3d

_AXIS = {"imin": 0, "jmin": 1, "kmin": 2}


def _band():
    return sphere_band(32, 13, 17).points


# name: (initial grid, held wall, periodic flags); the wall cases and a hyperbolic_3d grid
CASES = {name: (build, face, periodic) for name, (build, face, periodic, _) in wx.CASES.items()}
CASES["sphere-band"] = (_band, "kmin", (True, False, False))


@pytest.mark.parametrize("layers", [1, 3])
@pytest.mark.parametrize("name", sorted(CASES))
def test_held_layers_stay_bit_identical_and_the_field_beyond_kinks_less(name, layers, corner_jacobians):
    build, face, periodic = CASES[name]
    p0 = build()
    axis = _AXIS[face]
    r = elliptic_3d(p0, periodic=periodic, walls={face}, wall_control="hold", hold_layers=layers,
                    max_iterations=300)
    p = r.grid.points
    assert r.converged and r.residual < 1e-8
    np.testing.assert_array_equal(np.take(p, range(layers + 1), axis=axis), np.take(p0, range(layers + 1), axis=axis))
    assert (corner_jacobians(p) > 0).all()
    solved = wx.solved_points(p0.shape, face, layers, periodic)
    assert np.abs(p - p0)[solved].max() > 1e-5  # solved, not copied
    assert r.held_points == solved.sum() // (p0.shape[axis] - 2 - layers) * layers
    # The result reports the held first cells: the initial grid's lean and heights, exactly.
    before = wx.first_cells(p0, face, periodic)
    assert r.wall_points == before["angle_deg"].size
    assert r.wall_angle_max_deg == pytest.approx(before["angle_deg"].max(), abs=1e-5)  # arccos near 0
    assert r.first_cell_max_error == 0.0
    turn0, turn = wx.line_turns(p0, periodic)[solved].max(), wx.line_turns(p, periodic)[solved].max()
    assert turn < turn0, f"max line turn {turn0:.3f} -> {turn:.3f} deg"


def test_hold_differs_from_wall_control_which_moves_the_first_layer():
    p0 = wx.twisted_shell(13, 13)
    held = elliptic_3d(p0, walls="kmin", wall_control="hold")
    controlled = elliptic_3d(p0, walls="kmin")
    assert controlled.wall_angle_max_deg < 0.5 < 30 < held.wall_angle_max_deg
    np.testing.assert_array_equal(held.grid.points[:, :, 1], p0[:, :, 1])
    assert np.abs(controlled.grid.points[:, :, 1] - p0[:, :, 1]).max() > 1e-3
    default = elliptic_3d(p0, walls="kmin", wall_control="hilgenstock-white")  # the default, named
    np.testing.assert_array_equal(default.grid.points, controlled.grid.points)
    assert controlled.held_points == 0


def test_two_held_walls_meeting_at_an_edge_keep_both_slabs(corner_jacobians):
    p0 = wx.twisted_shell()
    n = p0.shape[0]
    r = elliptic_3d(p0, walls=("kmin", "imin"), wall_control="hold", max_iterations=300)
    assert r.converged
    np.testing.assert_array_equal(r.grid.points[:, :, :2], p0[:, :, :2])
    np.testing.assert_array_equal(r.grid.points[:2], p0[:2])
    assert (corner_jacobians(r.grid.points) > 0).all()
    assert r.held_points == 2 * (n - 2) ** 2 - (n - 2)  # the shared line once
    assert r.wall_points == 2 * (n - 2) ** 2  # every line measured, the shared edge's too


def test_sliding_sides_next_to_a_held_wall_keep_the_held_slab(corner_jacobians):
    p0 = wx.perturbed_bump()
    sides = ("imin", "imax", "jmin", "jmax")
    r = elliptic_3d(p0, walls="kmin", wall_control="hold", hold_layers=2, sliding=sides, sliding_edges=True,
                    max_iterations=300)
    assert r.converged and r.residual < 1e-8
    np.testing.assert_array_equal(r.grid.points[:, :, :3], p0[:, :, :3])  # the sides' points there included
    assert (corner_jacobians(r.grid.points) > 0).all()
    n, nk = p0.shape[0], p0.shape[2]
    assert r.sliding_points == 4 * (n - 2) * (nk - 2 - 2)
    assert np.abs(r.grid.points[0, 1:-1, 3:-1] - p0[0, 1:-1, 3:-1]).max() > 1e-3  # the sides slide above it
    assert max(wx.first_cells(r.grid.points, f)["angle_deg"][:, 2:].max() for f in sides) < 1e-2


@pytest.mark.parametrize("kwargs, words", [
    (dict(walls="kmin", wall_control="normal"), "wall_control must be one of hilgenstock-white, hold"),
    (dict(walls="kmin", wall_control=True), "wall_control must be one of"),
    (dict(walls="kmin", wall_control="hold", hold_layers=0), "hold_layers must be >= 1"),
    (dict(walls="kmin", wall_control="hold", hold_layers=1.5), "hold_layers must be an integer"),
    (dict(walls="kmin", wall_control="hold", hold_layers=True), "hold_layers must be an integer"),
    (dict(walls="kmin", wall_control="hold", hold_layers=2 ** 40), "hold_layers must be an integer below"),
    (dict(walls="kmin", wall_control="hold", hold_layers=-2 ** 40), "hold_layers must be >= 1"),
    (dict(walls="kmin", wall_control="hold", wall_decay=0.4), "wall_decay: held walls have no corrections"),
    (dict(walls="kmin", wall_control="hold", hold_layers=7), r"k wall leave no free interior layer \(k has 9 points, "
                                                             r"10 needed\)"),
    (dict(walls={"kmin", "kmax"}, wall_control="hold", hold_layers=4), "k walls leave no free interior layer"),
    (dict(walls="kmin", wall_control="hold", first_cell=0.01), "held walls keep the initial grid's first cells"),
    (dict(wall_control="hold"), "no walls to hold"),
    (dict(walls="kmin", hold_layers=2), "hold_layers is for held walls"),
])
def test_bad_hold_options_raise_input_error(kwargs, words):
    with pytest.raises(meshloom.InputError, match=words):
        elliptic_3d(wx.twisted_shell(9, 9), **kwargs)


def test_line_turns_measures_a_known_kink_and_a_ring():
    # x-lines bent by 30 degrees at i = 2 in the (x, y) plane; j-lines straight along x, k-lines along z.
    t, s = np.radians(30), np.arange(6.0)
    x = np.where(s <= 2, s, 2 + (s - 2) * np.cos(t))
    y = np.where(s <= 2, 0.0, (s - 2) * np.sin(t))
    I, J, K = np.meshgrid(np.arange(6), np.arange(3.0), np.arange(4.0), indexing="ij")
    p = np.stack([x[I] + 0.5 * J, y[I], K], axis=-1)
    turns = wx.line_turns(p)
    assert turns.shape == (6, 3, 4)
    np.testing.assert_allclose(turns[2], 30, atol=1e-9)
    np.testing.assert_allclose(np.delete(turns, 2, axis=0), 0, atol=1e-6)
    # A ring of 12 points around (periodic i, its last point the first): 30 degrees everywhere.
    a = 2 * np.pi * np.arange(13) / 12
    A, R, Z = np.meshgrid(a, 1 + np.arange(3.0), np.arange(3.0), indexing="ij")
    ring = np.stack([R * np.cos(A), R * np.sin(A), Z], axis=-1)
    np.testing.assert_allclose(wx.line_turns(ring, (True, False, False)), 30, atol=1e-9)
    open_ring = wx.line_turns(ring)  # not periodic: the cut's points are the lines' ends
    assert open_ring[0].max() == 0 == open_ring[-1].max()
    np.testing.assert_allclose(open_ring[1:-1], 30, atol=1e-9)


def test_solved_points_leave_out_the_boundary_and_the_held_layers():
    mask = wx.solved_points((6, 7, 8), "kmin", 2)
    assert mask.sum() == 4 * 5 * 4 and not mask[..., :3].any() and mask[1:-1, 1:-1, 3:-1].all()
    top = wx.solved_points((6, 7, 8), "kmax", 2)
    assert top.sum() == 4 * 5 * 4 and not top[..., -3:].any() and top[1:-1, 1:-1, 1:-3].all()
    ring = wx.solved_points((9, 5, 5), "jmin", 1, (True, False, False))
    assert ring[0].any() and not ring[-1].any()  # the periodic copy left out, the cut plane kept


@pytest.mark.parametrize("first_z", [-0.1, float("nan"), 1.0])
def test_sheared_annulus_refuses_a_bad_first_z(first_z):
    with pytest.raises(meshloom.InputError, match="first_z"):
        wx.sheared_annulus(first_z=first_z)
