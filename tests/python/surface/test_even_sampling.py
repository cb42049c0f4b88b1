"""Even point sampling on a surface."""
import numpy as np
import pytest
from scipy.spatial import cKDTree

import meshloom
from meshloom.image import marching_tetrahedra
from meshloom.surface import sample_evenly


def test_samples_lie_on_the_surface_and_are_spread_evenly():
    z, y, x = np.mgrid[-12:13, -12:13, -12:13].astype(float)
    s = marching_tetrahedra((10.0 - np.sqrt(x * x + y * y + z * z)).astype(np.float32), 0.0)
    spacing = 1.5
    samples = sample_evenly(s, spacing)
    corners = s.points[s.triangles[samples.triangle]]
    assert np.allclose(np.einsum("nk,nkd->nd", samples.barycentric, corners), samples.points)
    assert np.all(samples.barycentric >= 0) and np.allclose(samples.barycentric.sum(axis=1), 1)
    assert 0.7 < len(samples.points) * spacing ** 2 / s.area() < 1.3
    gap = cKDTree(samples.points).query(samples.points, k=2)[0][:, 1]
    vertex_gap = cKDTree(s.points).query(s.points, k=2)[0][:, 1]
    # spread out: no crowding as Marching Tetrahedra's vertices near voxel corners
    assert np.percentile(gap, 5) > 0.2 * spacing
    assert np.percentile(gap, 5) / np.median(gap) > np.percentile(vertex_gap, 5) / np.median(vertex_gap)
    again = sample_evenly(s, spacing)
    assert np.array_equal(again.points, samples.points)  # same seed, same points
    normals = samples.interpolate(s, s.vertex_normals())
    assert normals.shape == samples.points.shape


def test_a_spacing_asking_for_too_many_points_is_refused():
    z, y, x = np.mgrid[-3:4, -3:4, -3:4].astype(float)
    s = marching_tetrahedra((2.0 - np.sqrt(x * x + y * y + z * z)).astype(np.float32), 0.0)
    with pytest.raises(meshloom.InputError, match="choose a larger spacing"):
        sample_evenly(s, 1e-4)
    with pytest.raises(meshloom.InputError, match="spacing_mm"):
        sample_evenly(s, -1.0)
