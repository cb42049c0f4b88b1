import numpy as np
import pytest

import meshloom
from meshloom.structured import hyperbolic, layer_distances
from meshloom.structured.quality import grid_quality


def ellipse(n, a=1.0, b=0.3, clockwise=True):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False) * (-1 if clockwise else 1)
    return np.stack([a * np.cos(t), b * np.sin(t)], axis=-1)


def test_layer_distances_are_geometric():
    d = layer_distances(60, 1e-4, 10.0)
    assert len(d) == 59 and np.isclose(d[0], 1e-4) and np.isclose(d[-1], 10.0)
    h = np.diff(np.concatenate([[0], d]))
    assert np.allclose(h[1:] / h[:-1], h[1] / h[0])


def test_ellipse_o_grid_is_orthogonal_at_the_wall_and_unfolded(cell_areas):
    d = layer_distances(50, 1e-3, 8.0)
    g = hyperbolic(ellipse(160), d, periodic=True).points
    assert g.shape == (161, 50, 2)
    assert np.allclose(g[0], g[-1])
    assert cell_areas(g).min() > 0
    # First layer: exactly the first-cell height, orthogonal to the surface.
    wall, first = g[:-1, 0], g[:-1, 1]
    tangent = np.roll(wall, -1, axis=0) - np.roll(wall, 1, axis=0)
    off = first - wall
    cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
    angle = np.degrees(np.arctan2(np.abs(np.einsum("ij,ij->i", tangent, off)), np.abs(cross)))
    assert angle.max() < 0.5  # deviation from the normal
    assert np.allclose(np.linalg.norm(off, axis=1), 1e-3, rtol=2e-3)


def test_outer_layer_distance(cell_areas):
    pytest.importorskip("scipy")
    from scipy.spatial import cKDTree

    body = ellipse(400)
    g = hyperbolic(body[::4], layer_distances(40, 1e-3, 5.0), periodic=True).points
    distance, _ = cKDTree(body).query(g[:, -1])
    assert np.all(distance > 0.95 * 5.0) and np.all(distance < 1.05 * 5.0)


def test_open_curve_with_constant_x_ends():
    x = np.linspace(0, 1, 41)
    bump = np.stack([x, 0.05 * np.sin(np.pi * x) ** 2], axis=-1)
    g = hyperbolic(bump, layer_distances(30, 1e-3, 1.0), ends=("constant-x", "constant-x")).points
    assert np.allclose(g[0, :, 0], 0.0) and np.allclose(g[-1, :, 0], 1.0)
    assert np.all(np.diff(g[20, :, 1]) > 0)


def test_progress_and_errors():
    seen = []
    hyperbolic(ellipse(40), layer_distances(20, 1e-3, 1.0), periodic=True, progress=lambda f, s: seen.append(f))
    assert seen[-1] == 1.0
    with pytest.raises(meshloom.MeshingError, match="folds at layer"):
        hyperbolic(ellipse(40, clockwise=False), layer_distances(30, 1e-2, 5.0), periodic=True, dissipation=0)
    with pytest.raises(meshloom.InputError, match="increase strictly"):
        hyperbolic(ellipse(40), [0.1, 0.1, 0.2], periodic=True)
    with pytest.raises(meshloom.InputError, match="coordinates"):
        hyperbolic(np.zeros((10, 3)), [0.1])
    with pytest.raises(meshloom.InputError, match="end condition"):
        hyperbolic(ellipse(10)[:5], [0.1], ends=("free", "wall"))
    with pytest.raises(meshloom.InputError, match="repeat its first point"):
        hyperbolic(np.vstack([ellipse(10), ellipse(10)[:1]]), [0.1], periodic=True)


def concave_vee(n, half_angle_deg=6.0, first=1e-3):
    """An open curve with a mildly concave corner at the origin (toward the marching side, +y) and
    points clustered there, like a C-grid's trailing edge."""
    from meshloom.structured.stretching import tanh_one_sided

    s = tanh_one_sided(n, first, 1.0)
    a = np.radians(half_angle_deg)
    right = np.stack([s * np.cos(a), s * np.sin(a)], axis=-1)
    left = np.stack([-s[::-1] * np.cos(a), s[::-1] * np.sin(a)], axis=-1)
    return np.vstack([left[:-1], right])


def test_many_layers_from_a_clustered_concave_corner_do_not_fold(cell_areas):
    curve = concave_vee(60)
    d = layer_distances(200, 1e-4, 3.0)
    # Without smoothing the corner's grid lines converge until cells fold or shear by over 45 degrees.
    try:
        bare = hyperbolic(curve, d, dissipation=0, area_smoothing=0)
        assert np.nanmax(grid_quality(bare).fields["max_angle_deviation_deg"]) > 45
    except meshloom.MeshingError as error:
        assert "folds at layer" in str(error)
    smoothed = hyperbolic(curve, d)
    assert np.nanmax(grid_quality(smoothed).fields["max_angle_deviation_deg"]) < 10
    g = smoothed.points
    assert cell_areas(g).min() > 0
    # The outer layer keeps the order of the grid lines and reaches its distance at the corner.
    assert np.all(np.diff(g[:, -1, 0]) > 0)
    assert g[len(curve) // 2, -1, 1] > 0.98 * 3.0
    # Smoothing starts above the first layer: it is the requested height, normal to the curve.
    off = g[1:-1, 1] - g[1:-1, 0]
    tangent = g[2:, 0] - g[:-2, 0]
    cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
    assert np.allclose(np.abs(cross) / np.linalg.norm(tangent, axis=1), 1e-4, rtol=1e-3)
    assert np.abs(np.einsum("ij,ij->i", tangent, off)).max() / np.abs(cross).min() < 1e-2
