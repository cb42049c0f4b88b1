"""Outward orientation of closed and open surfaces, whatever the winding they come with."""
import numpy as np
import pytest

import meshloom
from meshloom.surface import TriangleSurface, orient_outward
from surface_shapes import cube, cylinder, union


def scrambled(s: TriangleSurface, seed: int = 0) -> TriangleSurface:
    flip = np.random.default_rng(seed).random(len(s.triangles)) < 0.4
    tri = s.triangles.copy()
    tri[flip] = tri[flip][:, ::-1]
    return TriangleSurface(s.points, tri)


@pytest.mark.parametrize("make", [cube, cylinder])
def test_any_winding_comes_out_consistent_and_outward(make):
    s = make()
    outward = s.vertex_normals()
    for given in (s, TriangleSurface(s.points, s.triangles[:, ::-1]), scrambled(s)):
        result = orient_outward(given)
        assert result.surface.is_consistently_oriented() if s.is_closed_manifold() else True
        assert np.allclose(result.surface.vertex_normals(), outward)
        assert result.components == 1
    assert orient_outward(s).flipped == 0
    assert orient_outward(TriangleSurface(s.points, s.triangles[:, ::-1])).flipped == len(s.triangles)


def test_each_component_is_oriented_on_its_own():
    a = cube()
    b = TriangleSurface(cube().points + [30.0, 0, 0], cube().triangles[:, ::-1])
    result = orient_outward(union(a, b))
    assert result.components == 2 and result.flipped == len(b.triangles)
    assert result.surface.volume() == pytest.approx(2000.0)


def test_a_moebius_band_is_not_orientable():
    n = 24
    t = 2 * np.pi * np.arange(n) / n
    points = []
    for w in (-1.0, 1.0):  # the band's two edges, the width turning half a turn on the way round
        points.append(np.stack([(5 + w * np.cos(t / 2)) * np.cos(t), (5 + w * np.cos(t / 2)) * np.sin(t),
                                w * np.sin(t / 2)], axis=1))
    points = np.vstack(points)
    triangles = []
    for k in range(n):
        a, b, c, d = k, (k + 1) % n, n + (k + 1) % n, n + k
        if k == n - 1:  # the half turn joins edge 0 to edge 1
            b, c = n, 0
        triangles += [(a, b, c), (a, c, d)]
    with pytest.raises(meshloom.InputError, match="not orientable"):
        orient_outward(TriangleSurface(points, triangles))
