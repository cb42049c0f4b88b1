"""TriangleSurface checks: closed, oriented, Euler characteristic, components, genus, volume."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meshloom
from meshloom.image import marching_tetrahedra
from meshloom.surface import TriangleSurface
from surface_shapes import union


def octahedron(center=(0.0, 0.0, 0.0), scale=1.0) -> TriangleSurface:
    points = scale * np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    triangles = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
    return TriangleSurface(points + center, triangles)


def test_octahedron_properties():
    s = octahedron(scale=2.0)
    assert s.is_closed_manifold() and s.is_consistently_oriented()
    assert s.euler_characteristic() == 2 and s.genus() == 0
    assert s.volume() == pytest.approx(4 / 3 * 2.0 ** 3)  # two pyramids of base 2 a^2, height a
    flipped = TriangleSurface(s.points, s.triangles[:, ::-1])
    assert flipped.volume() == pytest.approx(-s.volume())


@settings(max_examples=20, deadline=None)
@given(st.integers(1, 5))
def test_components_count_disjoint_spheres(count):
    s = union(*[octahedron((3.0 * n, 0, 0)) for n in range(count)])
    labels = s.components()
    assert labels.shape == (8 * count,) and labels.max() + 1 == count
    assert np.all(np.bincount(labels) == 8)
    assert s.euler_characteristic() == 2 * count and s.genus() == 0


def test_genus_of_a_torus_and_an_open_surface():
    z, y, x = np.mgrid[-4:5, -9:10, -9:10].astype(float)
    torus = (np.hypot(x, y) - 5.0) ** 2 + z ** 2 <= 2.2 ** 2  # fits inside the box
    assert not torus[[0, -1]].any() and not torus[:, [0, -1]].any() and not torus[:, :, [0, -1]].any()
    s = marching_tetrahedra(torus.astype(np.uint8), 0.5)
    assert s.is_closed_manifold() and s.euler_characteristic() == 0 and s.genus() == 1
    half = TriangleSurface(octahedron().points, octahedron().triangles[:4])
    assert not half.is_closed_manifold() and half.components().max() == 0


def test_bad_arrays_are_refused():
    with pytest.raises(meshloom.InputError, match=r"\(n, 3\)"):
        TriangleSurface(np.zeros((4, 2)), np.zeros((1, 3), np.int64))
    with pytest.raises(meshloom.InputError, match="do not exist"):
        TriangleSurface(np.zeros((3, 3)), np.array([[0, 1, 3]]))
