import numpy as np
import pytest

import meshloom
from meshloom.examples import elliptic_3d_walls as wx
from meshloom.structured import elliptic_3d

_FACE = {"imin": (0, 0), "imax": (0, -1), "jmin": (1, 0), "jmax": (1, -1), "kmin": (2, 0), "kmax": (2, -1)}


def _face(p, name):
    axis, index = _FACE[name]
    return np.take(p, index, axis=axis)


def _off_edges(face, periodic_axes=()):
    """A face's points off its edges (all of a periodic direction)."""
    keep = tuple(slice(None) if a in periodic_axes else slice(1, -1) for a in range(2))
    return face[keep]


def _side_angle(p, faces, periodic=(False, False, False)):
    return max(wx.first_cells(p, f, periodic)["angle_deg"].max() for f in faces)


def test_sliding_sides_meet_the_lines_at_right_angles_on_their_planes(corner_jacobians):
    p0 = wx.sheared_box(13, 0.8)
    faces = ("imin", "imax")
    fixed = elliptic_3d(p0)
    slide = elliptic_3d(p0, sliding=faces)
    assert fixed.converged and slide.converged and slide.residual < 1e-8
    assert _side_angle(fixed.grid.points, faces) > 20  # fixed sides keep the initial lean
    assert _side_angle(slide.grid.points, faces) < 1e-3
    assert slide.sliding_points == 2 * 11 * 11 and fixed.sliding_points == 0
    assert slide.sliding_angle_max_deg < 1e-3
    assert (corner_jacobians(slide.grid.points) > 0).all()
    p = slide.grid.points
    assert np.abs(p[0, ..., 0]).max() < 1e-12 and np.abs(p[-1, ..., 0] - 1).max() < 1e-12  # on the planes
    for name in faces:  # edges and corners stay, the points off them move
        before, after = _face(p0, name), _face(p, name)
        np.testing.assert_array_equal(after[[0, -1]], before[[0, -1]])
        np.testing.assert_array_equal(after[:, [0, -1]], before[:, [0, -1]])
        assert np.abs(after - before).max() > 1e-2
    for name in ("jmin", "jmax", "kmin", "kmax"):  # the faces not listed are fixed
        np.testing.assert_array_equal(_face(p, name), _face(p0, name))


def test_sliding_sides_next_to_a_wall_hold_both_the_wall_and_the_sides(corner_jacobians):
    p0 = wx.sheared_sector()
    faces = ("imin", "imax")
    fixed = elliptic_3d(p0, walls="jmin", first_cell=0.03, max_iterations=300)
    slide = elliptic_3d(p0, walls="jmin", first_cell=0.03, sliding=faces, max_iterations=300)
    assert slide.converged and slide.residual < 1e-8
    assert slide.wall_angle_max_deg < 0.5 and slide.first_cell_max_error < 1e-2
    assert _side_angle(slide.grid.points, faces) < 1e-3 < 1 < _side_angle(fixed.grid.points, faces)
    assert (corner_jacobians(slide.grid.points) > 0).all()
    p = slide.grid.points
    for name, angle in (("imin", 0.0), ("imax", -np.pi / 2)):  # still on the radial planes
        normal = np.array([-np.sin(angle), np.cos(angle), 0.0])
        assert np.abs(_face(p, name) @ normal).max() < 1e-12


def test_a_curved_sliding_face_keeps_its_points_on_the_cylinder(corner_jacobians):
    p0 = wx.sheared_annulus()
    periodic = (True, False, False)
    r = elliptic_3d(p0, periodic=periodic, walls="jmin", first_cell=0.03, sliding="jmax", max_iterations=300)
    assert r.converged and r.residual < 1e-8
    assert r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 1e-2
    outer = _off_edges(_face(r.grid.points, "jmax"), periodic_axes=(0,))
    moved = np.abs(outer - _off_edges(_face(p0, "jmax"), periodic_axes=(0,))).max()
    assert moved > 1e-2
    radius = np.hypot(outer[..., 0], outer[..., 1])
    sag = 3 * (1 - np.cos(np.pi / (p0.shape[0] - 1)))  # of the chords between the points on r = 3
    assert radius.max() < 3 + 1e-12 and radius.min() > 3 - sag
    assert ((outer[..., 2] > 0) & (outer[..., 2] < 1)).all()
    # The lines meet the face's quads at 90 degrees; against the cylinder's own normal (radial) the
    # angle is bounded by the angle a quad spans around the axis.
    def off_radial(p):
        base, inner = p[:-1, -1, 1:-1], p[:-1, -2, 1:-1]
        edge, radial = inner - base, -base * np.array([1.0, 1.0, 0.0])
        cos = (edge * radial).sum(-1) / np.linalg.norm(edge, axis=-1) / np.linalg.norm(radial, axis=-1)
        return np.degrees(np.arccos(np.clip(cos, -1, 1))).max()
    assert off_radial(p0) > 30 and off_radial(r.grid.points) < 360 / (p0.shape[0] - 1)
    assert r.sliding_angle_max_deg < 1e-3
    assert (corner_jacobians(r.grid.points) > 0).all()


def test_the_bump_keeps_its_wall_targets_with_sliding_sides(corner_jacobians):
    build, walls, faces, periodic, first_cell = wx.SLIDING_CASES["perturbed-bump"]
    p0 = build()
    r = elliptic_3d(p0, walls=walls, sliding=faces, first_cell=first_cell, max_iterations=300)
    assert r.converged
    assert r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 1e-2
    assert _side_angle(r.grid.points, faces) < 1e-2
    assert (corner_jacobians(r.grid.points) > 0).all()


def test_no_sliding_faces_is_the_solve_with_fixed_boundaries():
    p0 = wx.sheared_box(9, 0.5)
    plain, none = elliptic_3d(p0), elliptic_3d(p0, sliding=())
    assert plain.iterations == none.iterations
    np.testing.assert_array_equal(plain.grid.points, none.grid.points)


@pytest.mark.parametrize("sliding, walls, periodic, words", [
    ({"imid"}, (), (False, False, False), "unknown face 'imid'"),
    (["imin", "imin"], (), (False, False, False), "listed twice"),
    (3, (), (False, False, False), "sliding must be"),
    ({"kmin"}, {"kmin"}, (False, False, False), "kmin is also under wall control"),
    ({"imax"}, (), (True, False, False), "periodic"),
])
def test_bad_sliding_faces_raise_input_error(sliding, walls, periodic, words):
    p0 = wx.sheared_annulus(9, 5, 4) if periodic[0] else wx.sheared_box(7, 0.3)
    with pytest.raises(meshloom.InputError, match=words):
        elliptic_3d(p0, periodic=periodic, walls=walls, sliding=sliding)


def test_sliding_edges_keep_their_points_on_the_initial_straight_edges(corner_jacobians):
    p0 = wx.sheared_sector()
    faces = ("imin", "imax")
    r = elliptic_3d(p0, walls="jmin", first_cell=0.03, sliding=faces, sliding_edges=True, max_iterations=300)
    assert r.converged and r.residual < 1e-8
    assert r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 1e-2
    assert _side_angle(r.grid.points, faces) < 1e-3
    ni, nj, nk = p0.shape[:3]
    assert r.sliding_edge_points == 2 * (2 * (nj - 2) + 2 * (nk - 2))
    assert (corner_jacobians(r.grid.points) > 0).all()
    p = r.grid.points
    for i, angle in ((0, 0.0), (-1, -np.pi / 2)):
        direction = np.array([np.cos(angle), np.sin(angle), 0.0])
        for k in (0, -1):  # the radial edges at z = 0 and z = 1, next to the fixed end faces
            edge, before = p[i, :, k], p0[i, :, k]
            radial = edge @ direction
            off_line = edge - radial[:, None] * direction - np.array([0.0, 0.0, before[0, 2]])
            assert np.abs(off_line).max() < 1e-12
            assert ((radial >= 1 - 1e-12) & (radial <= 3 + 1e-12)).all()
            assert (np.diff(radial) > 0).all()  # in order along the edge
            np.testing.assert_array_equal(edge[[0, -1]], before[[0, -1]])  # corners stay
        assert np.abs(p[i, :, 0] - p0[i, :, 0]).max() > 1e-3  # the edge points moved
    np.testing.assert_array_equal(p[1:-1, 0, 1:-1], p0[1:-1, 0, 1:-1])  # the wall stays off its edges


def test_sliding_edges_on_the_annulus_straighten_the_outer_cylinder_next_to_its_edges(corner_jacobians):
    p0 = wx.sheared_annulus()
    periodic = (True, False, False)
    kw = dict(periodic=periodic, walls="jmin", first_cell=0.03, sliding="jmax", max_iterations=300)
    faces_only, edges = elliptic_3d(p0, **kw), elliptic_3d(p0, sliding_edges=True, **kw)
    assert edges.converged and edges.residual < 1e-8
    assert edges.wall_angle_max_deg < 0.5 and edges.first_cell_max_error < 1e-2
    assert edges.sliding_angle_max_deg < 1e-3
    assert edges.sliding_edge_points == 2 * (p0.shape[0] - 1) and faces_only.sliding_edge_points == 0
    # The face's cells next to its edges are no longer sheared, so its discrete normal (central
    # differences) agrees with the quads' to which the lines are perpendicular.
    assert _side_angle(edges.grid.points, ("jmax",), periodic) < 5 < 20 < _side_angle(faces_only.grid.points, ("jmax",), periodic)
    assert (corner_jacobians(edges.grid.points) > 0).all()
    sag = 3 * (1 - np.cos(np.pi / (p0.shape[0] - 1)))
    for k, z in ((0, 0.0), (-1, 1.0)):  # the circles r = 3 at z = 0 and 1, all around (no corners)
        circle = edges.grid.points[:, -1, k]
        assert np.abs(circle[:, 2] - z).max() < 1e-12
        radius = np.hypot(circle[:, 0], circle[:, 1])
        assert radius.max() < 3 + 1e-12 and radius.min() > 3 - sag
        assert np.abs(circle - p0[:, -1, k]).max() > 1e-2


def test_the_twisted_shell_with_sliding_sides_and_a_wall_converges_with_sliding_edges_and_a_margin(corner_jacobians):
    p0 = wx.twisted_shell()
    sides = ("imin", "imax", "jmin", "jmax")
    kw = dict(walls="kmin", first_cell=0.025, sliding=sides, max_iterations=300)
    with pytest.raises(meshloom.MeshingError, match="folded"):  # faces alone pile up at the edges
        elliptic_3d(p0, **kw)
    r = elliptic_3d(p0, sliding_edges=True, sliding_margin=0.3, **kw)
    assert r.converged and r.residual < 1e-8
    assert r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 1e-2
    assert (corner_jacobians(r.grid.points) > 0).all()
    p = r.grid.points
    for name in sides:
        after, before = wx.first_cells(p, name)["angle_deg"], wx.first_cells(p0, name)["angle_deg"]
        assert after.max() < 0.6 * before.max()
        # Away from the rows the margin holds next to the wall and the outer sphere the lines
        # meet the sides within a few degrees where they left them at 15-40.
        assert np.median(after[:, 1:-1]) < 3 < 15 < np.median(before[:, 1:-1])
    wall, wall0 = p[:, :, 0], p0[:, :, 0]
    np.testing.assert_array_equal(wall[1:-1, 1:-1], wall0[1:-1, 1:-1])  # the wall's points off its edges stay
    for corner in ((0, 0), (0, -1), (-1, 0), (-1, -1)):
        np.testing.assert_array_equal(p[corner[0], corner[1], [0, -1]], p0[corner[0], corner[1], [0, -1]])
    # The wall's edges are arcs of r = 1: their sliding points stay on the chords between the points.
    rim = np.concatenate([wall[0], wall[-1], wall[:, 0], wall[:, -1]])
    radius = np.linalg.norm(rim, axis=-1)
    assert radius.max() < 1 + 1e-12 and radius.min() > 1 - 0.02
    assert np.abs(wall[1:-1, 0] - wall0[1:-1, 0]).max() > 1e-3


@pytest.mark.parametrize("kwargs, words", [
    (dict(sliding_edges=1), "sliding_edges must be True or False"),
    (dict(sliding_margin=-0.1), "sliding_margin"),
    (dict(sliding_margin=1.0), r"sliding_margin must be in \[0, 1\)"),
    (dict(sliding_margin="x"), "sliding_margin must be a number"),
])
def test_bad_sliding_edge_options_raise_input_error(kwargs, words):
    with pytest.raises(meshloom.InputError, match=words):
        elliptic_3d(wx.sheared_box(7, 0.3), sliding={"imin"}, **kwargs)


@pytest.mark.parametrize("kwargs", [dict(sliding_edges=True), dict(sliding_margin=0.3)])
def test_sliding_edge_options_without_sliding_faces_raise_input_error(kwargs):
    with pytest.raises(meshloom.InputError, match="act on sliding faces"):
        elliptic_3d(wx.sheared_box(7, 0.3), **kwargs)


def test_the_annulus_with_two_walls_at_their_initial_heights_converges_only_with_sliding_edges(corner_jacobians):
    p0 = wx.sheared_annulus()
    periodic = (True, False, False)
    faces = ("jmax", "kmax")
    kw = dict(periodic=periodic, walls=("jmin", "kmin"), max_iterations=300)
    for sliding in ((), faces):  # fixed faces, and sliding faces with fixed edges, fold
        with pytest.raises(meshloom.MeshingError, match="folded"):
            elliptic_3d(p0, sliding=sliding, **kw)
    r = elliptic_3d(p0, sliding=faces, sliding_edges=True, **kw)
    assert r.converged and r.residual < 1e-8
    assert r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 1e-2
    assert r.sliding_angle_max_deg < 1e-3
    assert (corner_jacobians(r.grid.points) > 0).all()
    p, ni = r.grid.points, p0.shape[0]
    # Three circles slide all around: r = 3 at z = 0 (next to the kmin wall) and z = 1 (between the
    # two sliding faces), r = 1 at z = 1 (next to the jmin wall, where the shear vanishes and nothing
    # needs to move); they stay on their chords.
    for j, k, radius, z in ((-1, 0, 3, 0.0), (-1, -1, 3, 1.0), (0, -1, 1, 1.0)):
        circle = p[:, j, k]
        assert np.abs(circle[:, 2] - z).max() < 1e-12
        rho = np.hypot(circle[:, 0], circle[:, 1])
        assert rho.max() < radius + 1e-12 and rho.min() > radius * np.cos(np.pi / (ni - 1)) - 1e-12
        assert (np.abs(circle - p0[:, j, k]).max() > 1e-2) == (radius == 3)
    # Walls' points off their edges stay.
    np.testing.assert_array_equal(p[:, 0, 1:-1], p0[:, 0, 1:-1])
    np.testing.assert_array_equal(p[:, 1:-1, 0], p0[:, 1:-1, 0])


def _slanted_box(n, s):
    """0 <= x <= 1, s x <= y <= 1 + s x, 0 <= z <= 1 on a uniform lattice: x = 0 is the unit square's
    lattice (face coordinates (n - 1) (y, z)) and from its row next to y = 1 the foot of the
    perpendicular lies (s - 1) index steps past that edge."""
    a = np.linspace(0, 1, n)
    X, Y, Z = np.meshgrid(a, a, a, indexing="ij")
    return np.stack([X, Y + s * X, Z], axis=-1)


def _kept(face, n):
    """Per sliding point of the x = 0 face its smallest share kept of the initial index distance to
    either end of each of its directions (the clamp's guarantee): the face's points off its edges,
    then its edges' points off the corners."""
    last = n - 1
    u, v = face[..., 1] * last, face[..., 2] * last
    a, b = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    with np.errstate(divide="ignore", invalid="ignore"):
        su, sv = np.minimum(u / a, (last - u) / (last - a)), np.minimum(v / b, (last - v) / (last - b))
    inner = (slice(1, -1), slice(1, -1))
    edges = np.concatenate([sv[0, 1:-1], sv[-1, 1:-1], su[1:-1, 0], su[1:-1, -1]])
    return np.minimum(su, sv)[inner], edges


def test_sliding_margin_keeps_every_sliding_point_its_share_of_the_distance_to_the_edges(corner_jacobians):
    n, m = 9, 0.3
    p0 = _slanted_box(n, 1.3)
    kw = dict(sliding="imin", sliding_edges=True)
    r = elliptic_3d(p0, sliding_margin=m, **kw)
    assert r.converged and r.sliding_edge_points == 4 * (n - 2)
    assert (corner_jacobians(r.grid.points) > 0).all()
    face, edges = _kept(r.grid.points[0], n)
    assert face.min() >= m - 1e-12 and edges.min() >= m - 1e-12
    assert face.min() < m + 1e-9 and edges.min() < m + 1e-9  # the clamp acts on both
    # Without the margin the same points come closer (after 10 iterations; converged they pile up
    # against the edge in collapsed cells).
    free = elliptic_3d(p0, sliding_margin=0.0, max_iterations=10, **kw)
    face, edges = _kept(free.grid.points[0], n)
    assert face.min() < m and edges.min() < m


def test_a_held_slab_is_a_fixed_edge_of_a_sliding_face_for_the_margin():
    n, m, layers = 9, 0.3, 2
    p0 = _slanted_box(n, 1.3)
    r = elliptic_3d(p0, walls="jmax", wall_control="hold", hold_layers=layers, sliding="imin", sliding_margin=m,
                    max_iterations=300)
    assert r.converged
    top = n - 1 - layers  # the held slab's last layer: rows j >= top stay
    np.testing.assert_array_equal(r.grid.points[:, top:], p0[:, top:])
    u = r.grid.points[0, 1:top, 1:-1, 1] * (n - 1)
    kept = (top - u) / (top - np.arange(1, top))[:, None]
    assert kept.min() >= m - 1e-12 and kept.min() < m + 1e-9
