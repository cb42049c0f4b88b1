"""Open ends: boundary loops, their centres, normals and radii, and the holes that are not ends."""
import numpy as np
import pytest

import meshloom
from meshloom.surface import TriangleSurface, boundary_loops, open_ends
from surface_shapes import cube, cube_faces, cylinder, merged


def test_a_closed_surface_has_no_loops():
    assert boundary_loops(cube()) == [] and open_ends(cube()) == []


def test_an_open_tube_has_two_ends_with_exact_centres_normals_and_radii():
    s = cylinder(radius=3.0, length=20.0, around=32)
    loops = boundary_loops(s)
    assert [len(loop) for loop in loops] == [32, 32]
    ends = open_ends(s)
    assert len(ends) == 2
    by_z = sorted(ends, key=lambda e: e.centre[2])
    for end, z, normal in zip(by_z, (0.0, 20.0), ([0, 0, -1], [0, 0, 1])):
        assert np.allclose(end.centre, [0, 0, z], atol=1e-9)
        assert np.allclose(end.normal, normal, atol=1e-9)  # out of the tube
        assert end.radius == pytest.approx(3.0)  # the rim's vertices lie on the circle
        assert end.area == pytest.approx(0.5 * 32 * 9.0 * np.sin(2 * np.pi / 32))  # the inscribed polygon
        assert sorted(end.rim.tolist()) == sorted(range(0, 32) if z == 0 else range(640, 672))
    # the winding does not matter: the normals point away from the wall next to the rim
    flipped = open_ends(TriangleSurface(s.points, s.triangles[:, ::-1]))
    assert np.allclose(sorted(e.normal[2] for e in flipped), [-1, 1])


def test_an_oblique_uneven_end_is_found_where_it_is():
    s = cylinder(radius=2.0, length=10.0, around=40, along=8)
    p = s.points.copy()
    top = np.abs(p[:, 2] - 10.0) < 1e-9
    p[top, 2] += 0.5 * p[top, 0]  # cut at 26.6 degrees: an ellipse in the plane z = 10 + x / 2
    rng = np.random.default_rng(0)
    p[~top] += rng.normal(0, 0.01, (np.count_nonzero(~top), 3))
    ends = open_ends(TriangleSurface(p, s.triangles))
    oblique = max(ends, key=lambda e: e.centre[2])
    assert np.allclose(oblique.centre, [0, 0, 10], atol=1e-6)
    assert np.allclose(oblique.normal, np.array([-0.5, 0, 1]) / np.hypot(0.5, 1), atol=1e-9)


def slit_cube() -> TriangleSurface:
    """A cube (8 x 8 squares a face) slit along four edges of its top face: the triangles on one
    side of the slit get their own copies of the three vertices inside it."""
    points, triangles, face = cube_faces(8)
    s = merged(points, triangles)
    p = s.points
    on_line = (np.abs(p[:, 2] - 5) < 1e-9) & (np.abs(p[:, 1]) < 1e-9) & (np.abs(p[:, 0]) < 2.5 - 1e-9) \
        & (np.abs(p[:, 0]) > -2.5)
    inner = np.flatnonzero(on_line & (np.abs(p[:, 0]) < 2.0))
    assert len(inner) == 3
    copies = {int(v): len(p) + n for n, v in enumerate(inner)}
    tri = s.triangles.copy()
    centroid_y = p[tri].mean(axis=1)[:, 1]
    top = np.all(np.abs(p[tri][:, :, 2] - 5) < 1e-9, axis=1)
    for f in np.flatnonzero(top & (centroid_y > 0)):
        tri[f] = [copies.get(int(v), int(v)) for v in tri[f]]
    return TriangleSurface(np.vstack([p, p[inner]]), tri)


def test_a_slit_is_a_crack_not_an_end():
    s = slit_cube()
    loops = boundary_loops(s)
    assert [len(loop) for loop in loops] == [8]
    with pytest.raises(meshloom.InputError, match="is a crack, not an open end"):
        open_ends(s)


def cube_without(squares) -> TriangleSurface:
    """A cube (8 x 8 squares a face) without the listed squares (i, j) of its top face."""
    points, triangles, face = cube_faces(8)
    keep = np.ones(len(triangles), bool)
    for i, j in squares:
        start = 5 * 128 + 2 * (j * 8 + i)  # face 5 (top) is the sixth block of 128 triangles
        keep[start:start + 2] = False
    assert np.all(face[~keep] == 5)
    return merged(points, triangles[keep])


def test_small_holes_and_holes_in_the_wall_are_not_ends():
    with pytest.raises(meshloom.InputError, match="hole of 4 edges .* too small to be an open end"):
        open_ends(cube_without([(3, 3)]))
    block = [(i, j) for i in range(2, 5) for j in range(2, 5)]
    with pytest.raises(meshloom.InputError, match="hole of 12 edges .* is a hole in the vessel wall"):
        open_ends(cube_without(block))


def test_a_saddle_shaped_end_is_not_planar():
    s = cylinder(radius=3.0, around=32, lift=lambda theta: 1.5 * np.cos(2 * theta))
    with pytest.raises(meshloom.InputError, match="is not planar.*leaves its best-fit plane by 1.5 mm"):
        open_ends(s)
    gentle = cylinder(radius=3.0, around=32, lift=lambda theta: 0.3 * np.cos(2 * theta))
    assert len(open_ends(gentle)) == 2  # 10 % of the radius: a slightly uneven cut is still an end


def test_a_rim_through_a_vertex_twice_is_not_simple():
    # two holes of the top face that touch at one corner
    s = cube_without([(2, 2), (3, 3)])
    with pytest.raises(meshloom.InputError, match="passes vertex .* more than once"):
        boundary_loops(s)
