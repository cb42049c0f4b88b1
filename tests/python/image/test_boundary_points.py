import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meshloom
from meshloom.examples.phantoms import make_phantom
from meshloom.image import Volume, boundary_points, image_gradient
from meshloom.image.boundary_points import _filter_slices


def tube(spacing=(0.4, 0.4, 0.4), shape=(73, 73, 49), seed=1, noise=0.05):
    # Same physical box for every spacing ((shape - 1) * spacing = 28.8 x 28.8 x 19.2 mm): same tube.
    return make_phantom("tube", shape=shape, spacing=spacing, noise=noise, seed=seed, radius=1.5)


def sd_gradient(truth, points, h=1e-3):
    grad = np.stack([(truth.signed_distance(points + h * e) - truth.signed_distance(points - h * e)) / (2 * h)
                     for e in np.eye(3)], axis=1)
    return grad / np.linalg.norm(grad, axis=1, keepdims=True)


@pytest.mark.parametrize("seed", [1, 2])
def test_tube_points_are_within_a_tenth_of_a_voxel(seed):
    phantom = tube(seed=seed)  # noise sigma = 5 % of the contrast, scanner blur, background clutter
    b = boundary_points(phantom.volume)
    assert len(b) > 500
    distance = phantom.truth.signed_distance(b.points) / 0.4  # in voxels; every point counts
    rms = np.sqrt(np.mean(distance ** 2))
    assert rms <= 0.1  # the bound (0.066-0.071 voxel measured)
    # The chapter's method as written (parabola, no curvature correction) sits inside the wall by
    # about width^2 / (2 R): the correction is what meets the bound.
    plain = boundary_points(phantom.volume, fit="parabola", correct_curvature=False)
    assert np.mean(phantom.truth.signed_distance(plain.points)) / 0.4 < -0.15


def test_normals_are_unit_and_point_outward():
    phantom = tube()
    b = boundary_points(phantom.volume)
    assert np.allclose(np.linalg.norm(b.normals, axis=1), 1.0)
    outward = np.einsum("ij,ij->i", b.normals, sd_gradient(phantom.truth, b.points))
    assert np.mean(outward > 0.9) > 0.95
    assert np.all(b.magnitude > 0) and b.magnitude.shape == (len(b),)
    assert np.all(b.width > 0) and np.all(np.isfinite(b.mean_curvature))
    # a convex tube of radius 1.5 mm: mean curvature ~ 1 / (2 R) on most of it
    assert np.median(b.mean_curvature) == pytest.approx(1 / 3.0, rel=0.35)


def test_direction_and_origin_move_the_points_rigidly():
    phantom = tube(shape=(49, 49, 37), spacing=(0.6, 0.6, 0.6))
    b = boundary_points(phantom.volume, sigma_mm=0.6)
    c, s = np.cos(0.7), np.sin(0.7)
    rotation = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    moved = Volume(phantom.volume.data, phantom.volume.spacing, np.array([10.0, -20.0, 5.0]), rotation)
    m = boundary_points(moved, sigma_mm=0.6)
    assert len(m) == len(b)
    assert np.allclose(m.points, moved.origin + (b.points - phantom.volume.origin) @ rotation.T, atol=1e-9)
    assert np.allclose(m.normals, b.normals @ rotation.T, atol=1e-12)


def test_anisotropic_spacing_gives_the_same_physical_surface():
    iso = tube(spacing=(0.4, 0.4, 0.4), shape=(73, 73, 49))
    aniso = tube(spacing=(0.36, 0.4, 0.6), shape=(81, 73, 33))
    assert np.allclose(iso.truth.points, aniso.truth.points)
    stats = []
    for phantom in (iso, aniso):
        b = boundary_points(phantom.volume, sigma_mm=0.5)  # the same physical filter on both
        d = phantom.truth.signed_distance(b.points)
        stats.append((np.sqrt(np.mean(d ** 2)), np.mean(d), np.ptp(b.points, axis=0)))
    (rms_iso, mean_iso, extent_iso), (rms_aniso, mean_aniso, extent_aniso) = stats
    assert rms_iso < 0.04 and rms_aniso < 0.06  # mm: a tenth of the coarsest voxel
    assert abs(mean_aniso - mean_iso) < 0.03
    assert np.allclose(extent_aniso, extent_iso, atol=0.3)


def test_gradient_is_per_mm_and_threshold_drops_everything_above_the_peak():
    # A linear ramp of (1, 2, 3) per mm along (x, y, z): the derivative-of-Gaussian gradient is exact
    # inside (up to the kernel truncation).
    spacing = (0.3, 0.5, 0.7)
    k, j, i = np.meshgrid(np.arange(16), np.arange(16), np.arange(30), indexing="ij")
    volume = Volume((1.0 * 0.3 * i + 2.0 * 0.5 * j + 3.0 * 0.7 * k).astype(np.float32), spacing)
    gradient = image_gradient(volume, 0.6)
    inner = (slice(6, -6), slice(6, -6), slice(10, -10))  # beyond the kernels' reach (4 sigma)
    for component, expected in zip(gradient, (1.0, 2.0, 3.0)):
        assert component.dtype == np.float32
        assert np.allclose(component[inner], expected, rtol=1e-3)
    # The k pass (summed slices) is scipy's filter, borders included.
    from scipy.ndimage import gaussian_filter1d
    noise = np.random.default_rng(0).standard_normal((9, 5, 4)).astype(np.float32)
    for order in (0, 1):
        reference = gaussian_filter1d(noise, 1.3, axis=0, order=order, mode="nearest")
        assert np.allclose(_filter_slices(noise, 1.3, order), reference, atol=1e-5)
    phantom = tube(shape=(49, 49, 37), spacing=(0.6, 0.6, 0.6))
    b = boundary_points(phantom.volume)
    assert len(boundary_points(phantom.volume, threshold=1.01 * b.magnitude.max() + 1)) == 0


def test_default_threshold_keeps_no_noise_points():
    phantom = tube()
    b = boundary_points(phantom.volume)
    assert np.max(np.abs(phantom.truth.signed_distance(b.points))) < 0.5 * 0.4  # no stray points


@pytest.mark.parametrize("volume,kwargs,match", [
    (np.zeros((5, 5)), {}, "3-D"),
    (np.full((6, 6, 6), np.nan, dtype=np.float32), {}, "NaN"),
    (np.zeros((6, 6, 6)), {"sigma_mm": 0.0}, "sigma"),
    (np.zeros((6, 6, 6)), {"sigma_mm": -1.0}, "sigma"),
    (np.zeros((6, 6, 6)), {"sigma_mm": float("nan")}, "sigma"),
    (np.zeros((6, 6, 6)), {"threshold": -1.0}, "threshold"),
    (np.zeros((6, 6, 6)), {"threshold": float("nan")}, r"threshold \(intensity per mm\) must be finite"),
    (np.zeros((6, 6, 6)), {"threshold": "high"}, r"threshold \(intensity per mm\) must be a number"),
    (np.zeros((6, 6, 6)), {"fit": "cubic"}, "fit"),
])
def test_bad_input(volume, kwargs, match):
    with pytest.raises(meshloom.InputError, match=match):
        boundary_points(volume, **kwargs)


def test_default_threshold_finds_sparse_tree_walls_not_background():
    # Vessel walls are a fraction of a percent of a tree's voxels; the default threshold must still
    # sit above the noise and the clutter.
    phantom = make_phantom("tree", shape=(256, 256, 160), spacing=(0.3, 0.3, 0.4), noise=0.05, seed=0)
    b = boundary_points(phantom.volume)
    assert len(b) > 1000
    # Thin vessels (radius 1.5-2.5 voxels): the capped curvature correction keeps the tree at 0.28
    # voxel RMS (0.40 with the uncapped first-order shift, 0.28 without any correction).
    rms = np.sqrt(np.mean(phantom.truth.signed_distance(b.points) ** 2)) / 0.3
    assert rms < 0.33
    distance = np.abs(phantom.truth.signed_distance(b.points)) / 0.4
    assert np.mean(distance > 2) < 0.02


def test_progress_is_reported_and_interrupt_stops_the_kernel():
    phantom = tube(shape=(49, 49, 37), spacing=(0.6, 0.6, 0.6))
    seen = []
    boundary_points(phantom.volume, progress=lambda fraction, stage: seen.append((fraction, stage)))
    assert seen and seen[-1][0] == pytest.approx(1.0) and "boundary" in seen[-1][1]

    def interrupt(fraction, stage):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        boundary_points(phantom.volume, progress=interrupt)


def test_the_correction_applied_afterwards_puts_the_points_where_boundary_points_does():
    from meshloom.image import curvature_corrected

    phantom = tube(seed=3)
    plain = boundary_points(phantom.volume, correct_curvature=False)
    corrected = boundary_points(phantom.volume)
    np.testing.assert_allclose(curvature_corrected(plain), corrected.points, atol=1e-12)
    with pytest.raises(meshloom.InputError, match="BoundaryPoints"):
        curvature_corrected(plain.points)


def _blurred_cylinder_peak(radius, blur):
    """Where the gradient magnitude of a solid cylinder blurred by ``blur`` peaks, by brute force on
    the closed form (R / s^2) exp(-(r^2 + R^2) / (2 s^2)) I1(r R / s^2), scaled to avoid overflow."""
    from scipy.special import ive

    r = np.linspace(1e-6, radius + 4 * blur, 400_001)
    x = r * radius / blur ** 2
    log_magnitude = np.log(ive(1, x)) + x - r ** 2 / (2 * blur ** 2)
    return r[np.argmax(log_magnitude)]


@settings(max_examples=40, deadline=None)
@given(radius=st.floats(0.3, 12.0), blur=st.floats(0.2, 1.5))
def test_cylinder_radius_from_peak_inverts_the_blurred_cylinder(radius, blur):
    from meshloom.image import cylinder_radius_from_peak

    peak = _blurred_cylinder_peak(radius, blur)
    # the brute-force peak is exact to its grid step; near the flat start of the map the inverse
    # magnifies that step by 1 / (dr*/drho), ~3 at rho = 1, ~20 at rho = 0.3
    slack = (radius + 4 * blur) / 400_000 * (30 if radius < blur else 3)
    assert cylinder_radius_from_peak(peak, blur) == pytest.approx(radius, abs=slack + 1e-5 * blur)


def test_cylinder_radius_from_peak_shapes_and_bad_input():
    from meshloom.image import cylinder_radius_from_peak

    assert np.shape(cylinder_radius_from_peak(2.0, 0.5)) == ()
    values = cylinder_radius_from_peak(np.array([[0.1, 0.5], [1.0, 3.0]]), 0.5)
    assert values.shape == (2, 2) and values[0, 0] == 0 and values[0, 1] == 0  # within one blur: nothing
    assert np.all(np.diff(values.ravel()[1:]) > 0)
    assert cylinder_radius_from_peak(3.0, 0.5) > 3.0  # wide vessels: the peak lies inside the wall
    with pytest.raises(meshloom.InputError, match="blur_mm"):
        cylinder_radius_from_peak(1.0, 0.0)
    with pytest.raises(meshloom.InputError, match="negative"):
        cylinder_radius_from_peak(-1.0, 0.5)
    with pytest.raises(meshloom.InputError, match="NaN"):
        cylinder_radius_from_peak(np.nan, 0.5)
