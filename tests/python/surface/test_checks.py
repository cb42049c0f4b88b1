"""Surface checks: degenerate triangles, non-manifold edges and vertices, self-intersections and
units, each on a made-up surface that has the problem and on clean ones that do not."""
import numpy as np
import pytest

import meshloom
from meshloom.image import marching_tetrahedra
from meshloom.surface import (TriangleSurface, check_surface, check_units, degenerate_triangles, non_manifold_edges,
                              non_manifold_vertices, self_intersections)
from surface_shapes import cube, cube_faces, cylinder, merged, tetrahedron, union


def two_tetrahedra(shared: int) -> TriangleSurface:
    """Two tetrahedra (10 mm) sharing one edge (shared=2) or one vertex (shared=1), nothing else."""
    a = [[0, 0, 0], [10, 0, 0], [0, 10, 0], [0, 0, 10]]
    b = [[0, 0, 0], [10, 0, 0], [0, -10, 0], [0, 0, -10]] if shared == 2 else \
        [[0, 0, 0], [-10, 0, 0], [0, -10, 0], [0, 0, -10]]
    (pa, ta), (pb, tb) = tetrahedron(a), tetrahedron(b)
    return merged(np.vstack([pa, pb]), np.vstack([ta, tb + 4]))


def crossing_squares() -> TriangleSurface:
    square = np.array([[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]], float)
    upright = square[:, [2, 0, 1]] + [0.3, 0.2, 0.1]  # in the plane x = 0.3, crossing the first
    return TriangleSurface(np.vstack([square, upright]), [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])


def cube_with_degenerate_triangle() -> TriangleSurface:
    """A closed cube whose edge (a, b) is split at its midpoint m on one side only, with the
    zero-area triangle (a, b, m) closing the gap: still closed and manifold."""
    s = cube(n=2)
    tri = s.triangles.copy()
    a, b = (int(v) for v in tri[0, :2])
    m = len(s.points)
    points = np.vstack([s.points, (s.points[a] + s.points[b]) / 2])
    c = int(tri[0, 2])
    tri = np.vstack([tri[1:], [[a, m, c], [m, b, c], [a, b, m]]])
    return TriangleSurface(points, tri)


def test_clean_surfaces_pass_every_check():
    for s in (cube(), cylinder(), marching_tetrahedra(np.pad(np.ones((4, 5, 6), np.uint8), 2), 0.5)):
        assert len(degenerate_triangles(s)) == 0 and len(non_manifold_edges(s)) == 0
        assert len(non_manifold_vertices(s)) == 0 and len(self_intersections(s)) == 0
        check_surface(s)


def test_a_zero_area_triangle_is_found_and_named():
    s = cube_with_degenerate_triangle()
    assert s.is_closed_manifold()
    assert degenerate_triangles(s).tolist() == [len(s.triangles) - 1]
    with pytest.raises(meshloom.InputError, match="1 degenerate \\(zero-area\\) triangle"):
        check_surface(s)
    repeated = TriangleSurface(s.points, np.vstack([cube(n=2).triangles, [[0, 0, 1]]]))
    assert degenerate_triangles(repeated).tolist() == [len(repeated.triangles) - 1]


def test_two_tetrahedra_sharing_an_edge_have_a_non_manifold_edge():
    s = two_tetrahedra(shared=2)
    edges = non_manifold_edges(s)
    assert len(edges) == 1
    assert {tuple(s.points[v]) for v in edges[0]} == {(0.0, 0.0, 0.0), (10.0, 0.0, 0.0)}
    with pytest.raises(meshloom.InputError, match="1 non-manifold edge.*shared by three or more triangles"):
        check_surface(s)


def test_two_tetrahedra_sharing_a_vertex_have_a_non_manifold_vertex():
    s = two_tetrahedra(shared=1)
    assert len(non_manifold_edges(s)) == 0
    vertices = non_manifold_vertices(s)
    assert len(vertices) == 1 and np.all(s.points[vertices[0]] == 0)
    with pytest.raises(meshloom.InputError, match="1 non-manifold vertex"):
        check_surface(s)


def test_crossing_squares_intersect():
    s = crossing_squares()
    pairs = self_intersections(s)
    assert {tuple(p) for p in pairs.tolist()} <= {(0, 2), (0, 3), (1, 2), (1, 3)} and len(pairs) >= 2
    with pytest.raises(meshloom.InputError, match="intersects itself"):
        check_surface(s)
    check_surface(s, intersections=False)  # the test can be skipped


def test_overlapping_closed_surfaces_and_folds_intersect():
    a, b = cube(n=3), cube(n=3)
    b = TriangleSurface(b.points + [3.0, 2.0, 1.0], b.triangles)
    assert len(self_intersections(union(a, b))) > 0
    apart = TriangleSurface(b.points + [20.0, 0, 0], b.triangles)
    assert len(self_intersections(union(a, apart))) == 0
    # coplanar overlap: the same square twice, shifted within its plane
    square = np.array([[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0]], float)
    s = TriangleSurface(np.vstack([square, square + [3, 4, 0]]), [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
    assert len(self_intersections(s)) > 0
    # a fold: two triangles sharing an edge, the second turned over onto the first
    fold = TriangleSurface([[0, 0, 0], [10, 0, 0], [3, 8, 0], [6, 5, 0]], [[0, 1, 2], [1, 0, 3]])
    assert self_intersections(fold).tolist() == [[0, 1]]
    flat = TriangleSurface([[0, 0, 0], [10, 0, 0], [3, 8, 0], [6, -5, 0]], [[0, 1, 2], [1, 0, 3]])
    assert len(self_intersections(flat)) == 0


def test_a_dent_pushed_through_the_opposite_wall_is_found():
    s = cylinder(radius=3.0, around=24, along=10)
    points = s.points.copy()
    ring = (np.abs(points[:, 2] - 10.0) < 1e-9) & (points[:, 0] > 2.9)  # one vertex, pushed across the tube
    points[ring, 0] = -4.0
    pairs = self_intersections(TriangleSurface(points, s.triangles))
    assert len(pairs) > 0


def test_units_in_metres_and_micrometres_are_refused():
    s = cube(size=10.0)
    check_units(s)
    with pytest.raises(meshloom.InputError, match="probably in metres.*scale by 1000"):
        check_units(TriangleSurface(s.points * 1e-3, s.triangles))
    with pytest.raises(meshloom.InputError, match="micrometres"):
        check_units(TriangleSurface(s.points * 1e3, s.triangles))
    with pytest.raises(meshloom.InputError, match="metres"):
        check_surface(TriangleSurface(s.points * 1e-3, s.triangles))


def test_a_marching_tetrahedra_surface_does_not_intersect_itself_but_a_shifted_copy_does():
    z, y, x = np.mgrid[-12:13, -20:21, -20:21].astype(float)
    torus = ((np.hypot(x, y) - 11.0) ** 2 + z ** 2 <= 6.5 ** 2).astype(np.float32)
    s = marching_tetrahedra(np.pad(torus, 1), 0.5)
    assert len(s.triangles) > 10_000
    assert len(self_intersections(s)) == 0
    # a copy moved by less than a triangle crosses the original everywhere
    moved = TriangleSurface(s.points + [0.31, 0.17, 0.05], s.triangles)
    assert len(self_intersections(union(s, moved))) > 1000


def test_a_cube_with_merged_faces_is_one_closed_surface():
    points, triangles, face = cube_faces(4)
    s = merged(points, triangles)
    assert s.is_closed_manifold() and s.is_consistently_oriented() and s.volume() == pytest.approx(1000.0)
    assert set(face.tolist()) == set(range(6))
