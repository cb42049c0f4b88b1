"""Cutting a surface by a plane: what stays, and a clean planar rim."""
import numpy as np
import pytest

from meshloom.image import marching_tetrahedra
from meshloom.surface import TriangleSurface, boundary_loops, check_surface, clip_by_plane, open_ends
from surface_shapes import cube, cylinder, union


def ball_surface():
    z, y, x = np.mgrid[-12:13, -12:13, -12:13].astype(float)
    return marching_tetrahedra((10.0 - np.sqrt(x * x + y * y + z * z)).astype(np.float32), 0.0,
                               origin=(-12.0, -12.0, -12.0))


def test_a_sphere_cut_by_a_plane_has_a_round_planar_rim():
    s = ball_surface()
    normal = np.array([1.0, 2.0, 2.0]) / 3
    cut = clip_by_plane(s, 4.0 * normal, normal)
    assert np.all((cut.points - 4.0 * normal) @ normal <= 1e-12)
    loops = boundary_loops(cut)
    assert len(loops) == 1
    rim = cut.points[loops[0]]
    assert np.allclose((rim - 4.0 * normal) @ normal, 0, atol=1e-12)  # on the plane
    check_surface(cut)  # no slivers, still manifold, no self-intersection
    (end,) = open_ends(cut)
    assert np.allclose(end.normal, normal, atol=1e-3)  # out of the cut ball
    assert np.linalg.norm(end.centre - 4.0 * normal) < 0.05
    assert end.radius == pytest.approx(np.sqrt(100 - 16), rel=0.02)


def test_the_part_behind_the_plane_is_kept_whole():
    s = cube()
    assert len(clip_by_plane(s, [0, 0, 6.0], [0, 0, 1]).triangles) == len(s.triangles)
    assert len(clip_by_plane(s, [0, 0, -6.0], [0, 0, 1]).triangles) == 0
    half = clip_by_plane(s, [0, 0, 0.3], [0, 0, 1])
    assert half.points[:, 2].max() == pytest.approx(0.3)
    assert half.area() == pytest.approx(100 + 4 * 10 * 5.3)


def test_a_local_cut_opens_one_end_only():
    first, second = cylinder(radius=2.0, length=20.0), cylinder(radius=2.0, length=20.0)
    both = union(first, TriangleSurface(second.points + [10.0, 0, 0], second.triangles))
    cut = clip_by_plane(both, [0, 0, 15.0], [0, 0, 1], within=5.0)  # both tubes run past the plane
    near, far = cut.points[:, 0] < 5, cut.points[:, 0] > 5
    assert cut.points[near, 2].max() == pytest.approx(15.0)
    assert cut.points[far, 2].max() == pytest.approx(20.0)
    assert len(boundary_loops(cut)) == 4  # the cut end and the three ends the tubes had
    untouched = clip_by_plane(both, [0, 0, 25.0], [0, 0, 1], within=5.0)
    assert len(untouched.triangles) == len(both.triangles)
