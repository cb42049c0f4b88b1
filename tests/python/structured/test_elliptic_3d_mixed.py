import numpy as np
import pytest

import meshloom
from meshloom.examples import elliptic_3d_walls as wx
from meshloom.structured import elliptic_3d

PERIODIC = (True, False, False)
HOLD, CONTROL = "hold", "hilgenstock-white"


def _annulus():
    """The sheared annulus with z clustered to kmin at 0.03 (a boundary layer to hold) and 17
    points in z; its k-lines leave both end planes ~50 degrees off their normal."""
    return wx.sheared_annulus(nk=17, first_z=0.03)


def _solve(p0, modes, **kw):
    return elliptic_3d(p0, periodic=PERIODIC, walls=set(modes), wall_control=modes, max_iterations=300, **kw)


def _moved(shape, layers):
    """Points every solve with kmin and kmax walls held ``layers`` deep moves."""
    return wx.solved_points(shape, "kmin", layers, PERIODIC) & wx.solved_points(shape, "kmax", layers, PERIODIC)


@pytest.mark.parametrize("layers", [1, 3])
def test_a_held_kmin_slab_stays_while_the_kmax_wall_is_controlled_to_its_own_first_cell(layers, corner_jacobians):
    p0 = _annulus()
    request = 0.8 * (p0[0, 0, -1, 2] - p0[0, 0, -2, 2])
    assert wx.first_cells(p0, "kmax", PERIODIC)["angle_deg"].max() > 30
    r = _solve(p0, {"kmin": HOLD, "kmax": CONTROL}, hold_layers=layers, first_cell=request)
    p = r.grid.points
    assert r.converged and r.residual < 1e-8
    np.testing.assert_array_equal(p[:, :, :layers + 1], p0[:, :, :layers + 1])
    assert np.abs(p - p0)[:, :, layers + 1].max() > 1e-4  # solved beyond the slab
    assert (corner_jacobians(p) > 0).all()
    top = wx.first_cells(p, "kmax", PERIODIC)
    assert top["angle_deg"].max() < 0.5
    assert np.abs(top["height"] / request - 1).max() < 0.01
    # The result reports the controlled wall's lines, every one off the face's edges.
    assert r.wall_points == top["angle_deg"].size
    assert r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 0.01
    assert r.held_points == top["angle_deg"].size * layers
    assert wx.first_cells(p, "kmin", PERIODIC)["angle_deg"].max() > 30  # still leaning, as held


def test_swapped_modes_hold_kmax_and_control_kmin(corner_jacobians):
    p0, layers, request = _annulus(), 3, 0.025
    r = _solve(p0, {"kmin": CONTROL, "kmax": HOLD}, hold_layers=layers, first_cell=request)
    p = r.grid.points
    assert r.converged and r.residual < 1e-8
    np.testing.assert_array_equal(p[:, :, -layers - 1:], p0[:, :, -layers - 1:])
    assert (corner_jacobians(p) > 0).all()
    bottom = wx.first_cells(p, "kmin", PERIODIC)
    assert bottom["angle_deg"].max() < 0.5 and np.abs(bottom["height"] / request - 1).max() < 0.01
    assert r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 0.01


def test_mixed_walls_against_all_held_and_all_controlled(corner_jacobians):
    # Same grid and walls at their initial heights: all held keeps both walls' lean, all controlled
    # squares both and moves the kmin layer; mixed keeps kmin and squares kmax.
    p0 = _annulus()
    held = _solve(p0, {"kmin": HOLD, "kmax": HOLD})
    controlled = _solve(p0, {"kmin": CONTROL, "kmax": CONTROL})
    mixed = _solve(p0, {"kmin": HOLD, "kmax": CONTROL})
    angle = {name: {f: wx.first_cells(r.grid.points, f, PERIODIC)["angle_deg"].max() for f in ("kmin", "kmax")}
             for name, r in (("held", held), ("controlled", controlled), ("mixed", mixed))}
    for r in (held, controlled, mixed):
        assert r.converged and (corner_jacobians(r.grid.points) > 0).all()
    assert angle["mixed"]["kmax"] < 0.5 and angle["controlled"]["kmax"] < 0.5 < 30 < angle["held"]["kmax"]
    assert angle["controlled"]["kmin"] < 0.5 < 30 < angle["mixed"]["kmin"] == angle["held"]["kmin"]
    np.testing.assert_array_equal(mixed.grid.points[:, :, :2], p0[:, :, :2])
    assert np.abs(controlled.grid.points[:, :, 1] - p0[:, :, 1]).max() > 1e-3
    # The held-only result measures its held lines; the mixed one only its controlled lines.
    assert held.wall_points == 2 * mixed.wall_points and held.wall_angle_max_deg > 30 > 0.5 > mixed.wall_angle_max_deg
    # Every solve unkinks the points all three move.
    moved = _moved(p0.shape, 1)
    turn0 = wx.line_turns(p0, PERIODIC)[moved].max()
    for r in (held, controlled, mixed):
        assert wx.line_turns(r.grid.points, PERIODIC)[moved].max() < turn0


def test_a_controlled_wall_next_to_a_held_slab_leaves_the_slabs_rows_alone(corner_jacobians):
    # jmin held 3 layers deep, kmin controlled at a new first cell: kmin's lines whose first point
    # lies in the jmin slab (rows j = 1..3) stay, the others leave kmin along its normal.
    p0, layers, request = _annulus(), 3, 0.02
    r = _solve(p0, {"jmin": HOLD, "kmin": CONTROL}, hold_layers=layers, first_cell=request)
    p = r.grid.points
    assert r.converged and (corner_jacobians(p) > 0).all()
    np.testing.assert_array_equal(p[:, :layers + 1], p0[:, :layers + 1])  # its points next to kmin included
    bottom, bottom0 = wx.first_cells(p, "kmin", PERIODIC), wx.first_cells(p0, "kmin", PERIODIC)
    assert r.wall_points == bottom["angle_deg"][:, layers:].size
    assert bottom["angle_deg"][:, layers:].max() < 0.5 < 30 < bottom0["angle_deg"][:, layers:].max()
    assert np.abs(bottom["height"][:, layers:] / request - 1).max() < 0.01
    np.testing.assert_array_equal(bottom["height"][:, :layers], bottom0["height"][:, :layers])


@pytest.mark.parametrize("mode", [HOLD, CONTROL])
def test_one_mode_as_a_string_or_as_a_mapping_gives_the_same_grid(mode):
    p0 = wx.twisted_shell(9, 9)
    walls = {"kmin", "imin"}
    one = elliptic_3d(p0, walls=walls, wall_control=mode, max_iterations=300)
    mapped = elliptic_3d(p0, walls=walls, wall_control={face: mode for face in walls}, max_iterations=300)
    np.testing.assert_array_equal(one.grid.points, mapped.grid.points)
    assert (one.wall_points, one.held_points) == (mapped.wall_points, mapped.held_points)


def test_wall_decay_applies_to_the_controlled_wall():
    p0 = _annulus()
    modes = {"kmin": HOLD, "kmax": CONTROL}
    slow, fast = _solve(p0, modes, wall_decay=0.2), _solve(p0, modes, wall_decay=0.8)
    assert slow.converged and fast.converged
    assert slow.wall_angle_max_deg < 0.5 and fast.wall_angle_max_deg < 0.5
    assert np.abs(slow.grid.points - fast.grid.points).max() > 1e-4  # the decay reaches the field


@pytest.mark.parametrize("kwargs, words", [
    (dict(walls="kmin", wall_control={"kmin": HOLD, "kmax": CONTROL}), "face kmax is not one of the walls"),
    (dict(walls={"kmin", "kmax"}, wall_control={"kmin": HOLD}), "wall kmax has no mode"),
    (dict(walls="kmin", wall_control={"kbottom": HOLD}), "unknown face 'kbottom'"),
    (dict(walls="kmin", wall_control={2: HOLD}), "unknown face 2"),
    (dict(walls="kmin", wall_control={"kmin": "normal"}), "the mode of kmin must be one of hilgenstock-white, hold"),
    (dict(walls="kmin", wall_control={"kmin": None}), "the mode of kmin must be one of"),
    (dict(walls="kmin", wall_control=["kmin", HOLD]), "wall_control must be one of .* or a mapping"),
    (dict(wall_control={"kmin": HOLD}), r"face kmin is not one of the walls \(none\)"),
    (dict(walls={"kmin", "kmax"}, wall_control={"kmin": HOLD, "kmax": HOLD}, first_cell=0.01),
     "held walls keep the initial grid's first cells"),
    (dict(walls={"kmin", "kmax"}, wall_control={"kmin": HOLD, "kmax": HOLD}, wall_decay=0.4),
     "wall_decay: held walls have no corrections"),
    (dict(walls="kmin", wall_control={"kmin": CONTROL}, hold_layers=2), "hold_layers is for held walls"),
    (dict(walls={"kmin", "kmax"}, wall_control={"kmin": HOLD, "kmax": CONTROL}, hold_layers=7),
     "k wall leave no free interior layer"),
])
def test_bad_wall_modes_raise_input_error(kwargs, words):
    with pytest.raises(meshloom.InputError, match=words):
        elliptic_3d(wx.twisted_shell(9, 9), **kwargs)


