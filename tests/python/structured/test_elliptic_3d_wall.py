import numpy as np
import pytest

import meshloom
from meshloom.examples import elliptic_3d_walls as wx
from meshloom.structured import elliptic_3d


@pytest.mark.parametrize("name", sorted(wx.CASES))
def test_wall_lines_leave_normal_at_the_requested_first_cell(name, corner_jacobians):
    build, face, periodic, first_cell = wx.CASES[name]
    p0 = build()
    before = wx.first_cells(p0, face, periodic)
    assert before["angle_deg"].max() > 30  # the initial grid leans far off the wall normal
    assert np.abs(before["height"] / first_cell - 1).max() > 0.1  # and has another first cell
    r = elliptic_3d(p0, periodic=periodic, walls={face}, first_cell=first_cell, max_iterations=300)
    assert r.converged and r.residual < 1e-8
    after = wx.first_cells(r.grid.points, face, periodic)
    assert after["angle_deg"].max() < 0.5
    np.testing.assert_allclose(after["height"], first_cell, rtol=1e-2)
    assert r.wall_points == after["height"].size  # every interior face point is held
    assert r.wall_angle_max_deg == pytest.approx(after["angle_deg"].max(), abs=1e-6)
    assert r.first_cell_max_error == pytest.approx(np.abs(after["height"] / first_cell - 1).max(), abs=1e-9)
    assert (corner_jacobians(r.grid.points) > 0).all()
    p = r.grid.points
    for axis in range(3):  # boundary points stay (a periodic cut is no boundary)
        if not periodic[axis]:
            for index in (0, -1):
                np.testing.assert_array_equal(np.take(p, index, axis=axis), np.take(p0, index, axis=axis))


def test_first_cell_zero_keeps_the_initial_heights():
    p0 = wx.twisted_shell(13, 13)
    h0 = wx.first_cells(p0)["height"]
    r = elliptic_3d(p0, walls="kmin")
    assert r.converged
    after = wx.first_cells(r.grid.points)
    assert after["angle_deg"].max() < 0.5
    np.testing.assert_allclose(after["height"], h0, rtol=1e-2)
    plain = elliptic_3d(p0)  # interior control only keeps the initial lean
    assert wx.first_cells(plain.grid.points)["angle_deg"].max() > 20


def test_no_walls_reproduces_the_solve_without_wall_control():
    p0 = wx.twisted_shell(11, 11)
    plain = elliptic_3d(p0)
    ignored = elliptic_3d(p0, walls=(), first_cell=0.3, wall_decay=3.0)
    assert plain.wall_points == ignored.wall_points == 0
    assert plain.iterations == ignored.iterations
    np.testing.assert_array_equal(plain.grid.points, ignored.grid.points)
    held = elliptic_3d(p0, walls="kmin")
    assert np.abs(held.grid.points - plain.grid.points).max() > 1e-3


def test_faces_can_be_named_as_a_string_a_set_or_a_list():
    p0 = wx.twisted_shell(9, 9)
    grids = [elliptic_3d(p0, walls=w).grid.points for w in ("kmin", {"kmin"}, ["kmin"])]
    np.testing.assert_array_equal(grids[0], grids[1])
    np.testing.assert_array_equal(grids[0], grids[2])


def test_a_stronger_decay_keeps_the_corrections_nearer_the_wall():
    p0 = wx.twisted_shell(13, 13)
    plain = elliptic_3d(p0).grid.points
    far = []
    for decay in (0.2, 1.0):
        r = elliptic_3d(p0, walls="kmin", wall_decay=decay)
        assert r.converged and r.wall_angle_max_deg < 0.5
        far.append(np.linalg.norm(r.grid.points - plain, axis=-1)[:, :, 4:].max())
    assert far[1] < 0.8 * far[0]


def test_wall_at_the_max_face_of_a_mirrored_grid_gives_the_mirrored_grid():
    p0 = wx.twisted_shell(11, 11)
    a = elliptic_3d(p0, walls="kmin")
    b = elliptic_3d(p0[::-1, :, ::-1].copy(), walls="kmax")  # still right-handed
    assert b.wall_points == a.wall_points
    np.testing.assert_allclose(b.grid.points[::-1, :, ::-1], a.grid.points, atol=1e-7)


def test_bad_wall_options_raise_input_error():
    p0 = wx.twisted_shell(9, 9)
    with pytest.raises(meshloom.InputError, match="unknown face 'bottom'"):
        elliptic_3d(p0, walls="bottom")
    with pytest.raises(meshloom.InputError, match="unknown face"):
        elliptic_3d(p0, walls=[4])
    with pytest.raises(meshloom.InputError, match="twice"):
        elliptic_3d(p0, walls=["kmin", "kmin"])
    with pytest.raises(meshloom.InputError, match="first_cell"):
        elliptic_3d(p0, walls="kmin", first_cell=-0.01)
    with pytest.raises(meshloom.InputError, match="wall_decay"):
        elliptic_3d(p0, walls="kmin", wall_decay=-1.0)
    with pytest.raises(meshloom.InputError, match="wall_decay"):
        elliptic_3d(p0, walls="kmin", wall_decay=float("nan"))
    with pytest.raises(meshloom.InputError, match="periodic"):
        elliptic_3d(wx.sheared_annulus(17, 9, 5), periodic=(True, False, False), walls="imax")
    with pytest.raises(meshloom.InputError, match="at least 4"):
        elliptic_3d(wx.twisted_shell(9, 3), walls={"kmin", "kmax"})
    for walls in (None, 5, b"kmin"):
        with pytest.raises(meshloom.InputError, match="walls must be a face name"):
            elliptic_3d(p0, walls=walls)
    for first in ("abc", None):
        with pytest.raises(meshloom.InputError, match="first_cell must be a number"):
            elliptic_3d(p0, walls="kmin", first_cell=first)
    # A 3 x 6 x 6 box: walls kmin and imin share every first point kmin has off its edges.
    u, v = np.linspace(0, 1, 3), np.linspace(0, 1, 6)
    box = np.stack(np.meshgrid(u, v, v, indexing="ij"), axis=-1)
    with pytest.raises(meshloom.InputError, match="face min k has no wall point"):
        elliptic_3d(box, walls={"kmin", "imin"})


def test_first_cells_measures_a_known_lean():
    # A box leaned by 30 degrees along x off its k = 0 face, first cell 0.1 high.
    u = np.linspace(0, 1, 5)
    U, V, W = np.meshgrid(u, u, 0.1 * np.arange(4), indexing="ij")
    p = np.stack([U + np.tan(np.radians(30)) * W, V, W], axis=-1)
    m = wx.first_cells(p, "kmin")
    assert m["angle_deg"].shape == (3, 3)
    np.testing.assert_allclose(m["angle_deg"], 30)
    np.testing.assert_allclose(m["height"], 0.1)
    top = wx.first_cells(p, "kmax")
    np.testing.assert_allclose(top["angle_deg"], 30)
    np.testing.assert_allclose(top["height"], 0.1)


def test_two_walls_meeting_at_an_edge_leave_the_edge_line_out(corner_jacobians):
    p0 = wx.twisted_shell(twist=0.2, shear=0.1)
    n = p0.shape[0]
    r = elliptic_3d(p0, walls=["kmin", "imin"], max_iterations=300)
    assert r.converged
    # Each face's interior points, less the line next to the edge both first points share.
    assert r.wall_points == 2 * (n - 2) ** 2 - 2 * (n - 2)
    assert (corner_jacobians(r.grid.points) > 0).all()
    kmin = wx.first_cells(r.grid.points, "kmin")["angle_deg"]
    imin = wx.first_cells(r.grid.points, "imin")["angle_deg"]
    assert kmin[1:].max() < 0.5 and imin[:, 1:].max() < 0.5  # away from the shared edge line
    assert r.wall_angle_max_deg < 0.5


def test_two_walls_at_a_first_cell_their_shared_edge_already_has_converge(corner_jacobians):
    # The annulus' jmin and kmin walls asked for 0.03: from z uniform (kmin's first cell 0.125, the
    # jmin wall's fixed points 0.125 apart along the shared edge) the edge cells collapse; from z
    # clustered to kmin at 0.03 (the jmin wall's points there 0.03 apart) it converges unfolded.
    kw = dict(periodic=(True, False, False), walls=("jmin", "kmin"), first_cell=0.03, max_iterations=300)
    with pytest.raises(meshloom.MeshingError, match="folded"):
        elliptic_3d(wx.sheared_annulus(), **kw)
    p0 = wx.sheared_annulus(first_z=0.03)
    np.testing.assert_allclose(p0[0, 0, 1, 2], 0.03)
    assert np.all(np.diff(p0[..., 2], axis=2) > 0)
    r = elliptic_3d(p0, **kw)
    assert r.converged and r.residual < 1e-8
    assert r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 1e-2
    assert (corner_jacobians(r.grid.points) > 0).all()
