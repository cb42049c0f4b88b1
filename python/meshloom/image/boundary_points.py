"""Boundary points with sub-voxel precision (chapter 7.2.1), in patient coordinates (mm).

1. The image gradient by derivative-of-Gaussian filtering, with the smoothing width given in mm and
   converted per axis (sigma_mm / spacing voxels), so anisotropic voxels are smoothed by the same
   physical amount in every direction; the derivatives are per mm.
2. Voxels whose gradient magnitude is below a threshold are dropped.
3. Non-maximum suppression along the gradient (C++): a voxel stays when its magnitude exceeds the
   magnitudes where its gradient line leaves the 3x3x3 neighbourhood cube, interpolated linearly on
   that face of the cube; the parabola through the three magnitudes puts the boundary between voxels.
   By default the parabola goes through the log-magnitudes (exact for a blurred edge's Gaussian
   profile), and each point is moved out by width^2 x mean curvature: on a blurred curved wall the
   magnitude peaks that far inside (0.27 voxel on a 3.5-voxel tube, the largest error of the plain
   method). fit="parabola", correct_curvature=False is the chapter's method as written.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._arrays import non_negative_number, positive_number, real_array
from .._core import InputError
from .._core import image as _image
from ..progress import ProgressArg, progress_callback
from .volume import Volume

__all__ = ["BoundaryPoints", "boundary_points", "curvature_corrected", "cylinder_radius_from_peak", "default_threshold", "image_gradient"]

# Default threshold: this fraction of the strongest walls' gradient magnitude, estimated as the
# 99.99th percentile (robust to single hot voxels). The vessel walls are the sharpest, highest-contrast
# edges of an angiogram, and they may be well under 1 % of the voxels of a clinical volume, so a lower
# percentile would land in the noise. Half of it drops noise (5 % noise gives magnitudes ~20x below
# the walls' after smoothing) and the gentle slopes of background clutter, and keeps walls whose
# contrast is down by half (partial volume in small vessels); still thinner vessels need an explicit
# threshold.
THRESHOLD_FRACTION = 0.5
THRESHOLD_PERCENTILE = 99.99
# Defaults as in C++ (BoundaryOptions): the log-parabola fit and the curvature correction; "parabola"
# without the correction is the chapter's method as written (a quarter voxel inside a 3-voxel tube).
FIT = "gaussian"
CORRECT_CURVATURE = True
_PERCENTILE_SAMPLES = 2_000_000  # a strided sample is enough for a percentile and keeps it fast


@dataclass
class BoundaryPoints:
    """``points`` float64 (n, 3) mm; ``normals`` float64 (n, 3) unit vectors against the gradient
    (from bright to dark: outward for bright vessels); ``magnitude`` float64 (n,) the gradient
    magnitude at the fitted maximum (intensity per mm); ``mean_curvature`` float64 (n,) of the
    isophote at the voxel (1/mm, > 0 where convex); ``width`` float64 (n,) the standard deviation of
    the magnitude profile across the wall (mm: scanner blur and filter together)."""

    points: np.ndarray
    normals: np.ndarray
    magnitude: np.ndarray
    mean_curvature: np.ndarray
    width: np.ndarray

    def __len__(self) -> int:
        return int(self.points.shape[0])


def _check_volume(volume) -> Volume:
    if not isinstance(volume, Volume):
        volume = Volume(np.asarray(volume))  # a bare [k, j, i] array: unit spacing; validates it
    return volume


def _filter_slices(data: np.ndarray, sigma: float, order: int) -> np.ndarray:
    """gaussian_filter1d(data, sigma, axis=0, order=order, mode="nearest") as a sum of whole
    k-slices: scipy walks lines along the slowest axis one strided element at a time, about 15x
    slower than this on a 512 x 512 x 200 volume."""
    radius = int(4.0 * sigma + 0.5)  # scipy's default truncation
    taps = np.arange(-radius, radius + 1)
    weights = np.exp(-0.5 * (taps / sigma) ** 2)
    weights /= weights.sum()
    if order == 1:
        weights *= taps / sigma ** 2  # out[k] = sum_t data[k + t] * t / sigma^2 * g(t): the derivative
    out = np.empty_like(data, dtype=np.float32)
    last = data.shape[0] - 1
    for k in range(data.shape[0]):
        out[k] = 0
        for t, w in zip(taps, weights.astype(np.float32)):
            if w != 0:
                out[k] += w * data[min(max(k + t, 0), last)]
    return out


def image_gradient(volume, sigma_mm: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Derivative-of-Gaussian gradient of ``volume``: three float32 arrays [k, j, i], the derivatives
    along the i, j and k axes in intensity per mm, smoothed by a Gaussian of ``sigma_mm`` mm."""
    from scipy.ndimage import gaussian_filter1d

    volume = _check_volume(volume)
    sigma = positive_number(sigma_mm, "sigma_mm (mm)")
    data = volume.data.astype(np.float32, copy=False)
    si, sj, sk = volume.spacing
    # Separable passes, sharing the smoothing along k: 8 one-dimensional filters instead of 9.
    # numpy axes: 0 = k, 1 = j, 2 = i.
    def filt(a, axis, order, spacing):
        return gaussian_filter1d(a, sigma / spacing, axis=axis, order=order, mode="nearest", output=np.float32)

    smooth_k = _filter_slices(data, sigma / sk, 0)
    grad_i = filt(filt(smooth_k, 1, 0, sj), 2, 1, si)
    grad_j = filt(filt(smooth_k, 1, 1, sj), 2, 0, si)
    del smooth_k
    grad_k = filt(filt(_filter_slices(data, sigma / sk, 1), 1, 0, sj), 2, 0, si)
    # order=1 differentiates per voxel; per mm divides by the spacing.
    grad_i *= np.float32(1 / si)
    grad_j *= np.float32(1 / sj)
    grad_k *= np.float32(1 / sk)
    return grad_i, grad_j, grad_k


def default_threshold(grad_i, grad_j, grad_k) -> float:
    """THRESHOLD_FRACTION x the THRESHOLD_PERCENTILE-th percentile of the gradient magnitude
    (estimated on a strided sample of the voxels)."""
    step = max(1, grad_i.size // _PERCENTILE_SAMPLES)
    sample = [np.asarray(g).reshape(-1)[::step].astype(np.float64) for g in (grad_i, grad_j, grad_k)]
    magnitude = np.sqrt(sample[0] ** 2 + sample[1] ** 2 + sample[2] ** 2)
    return THRESHOLD_FRACTION * float(np.percentile(magnitude, THRESHOLD_PERCENTILE))


def boundary_points(volume, sigma_mm: float | None = None, threshold: float | None = None, *,
                    fit: str = FIT, correct_curvature: bool = CORRECT_CURVATURE,
                    gradient=None, progress: ProgressArg = None) -> BoundaryPoints:
    """Sub-voxel boundary points of ``volume`` (a meshloom Volume, or a 3-D array [k, j, i] with
    unit spacing) with unit normals from bright to dark and the gradient magnitude per point.

    ``sigma_mm``: the derivative-of-Gaussian width in mm (default: the largest voxel spacing; wider
    filters average more noise away but round off thin vessels). ``threshold``: the least gradient
    magnitude (intensity per mm) of a boundary point; default: see default_threshold.
    ``fit``: "parabola" (the chapter's, through the three magnitudes) or "gaussian" (the parabola
    through their logarithms: exact for a blurred edge's Gaussian profile). ``correct_curvature``:
    move each point out by width^2 x mean curvature, the inward shift of the magnitude peak on a
    blurred curved wall (sigma^2 / (2 R) on a tube of radius R). ``gradient``: image_gradient(volume,
    sigma_mm) if the caller has it already (it is not checked against the volume).
    """
    volume = _check_volume(volume)
    sigma = max(volume.spacing) if sigma_mm is None else positive_number(sigma_mm, "sigma_mm (mm)")
    grad_i, grad_j, grad_k = image_gradient(volume, sigma) if gradient is None else gradient
    if threshold is None:
        threshold = default_threshold(grad_i, grad_j, grad_k)
    else:
        threshold = non_negative_number(threshold, "threshold (intensity per mm)")
    with progress_callback(progress, volume.data.size) as callback:
        arrays = _image.boundary_points(
            grad_i, grad_j, grad_k, [float(v) for v in volume.spacing], [float(v) for v in volume.origin],
            volume.direction.ravel().tolist(), threshold, str(fit), bool(correct_curvature), callback)
    return BoundaryPoints(*arrays)


def curvature_corrected(found: BoundaryPoints) -> np.ndarray:
    """The points of ``found`` (boundary_points with ``correct_curvature=False``) where the curvature
    correction would have put them (C++ image::correct_for_curvature): (n, 3) mm."""
    if not isinstance(found, BoundaryPoints):
        raise InputError(f"found must be meshloom.image.BoundaryPoints, got {type(found).__name__}")
    return _image.correct_for_curvature(found.points, found.normals, found.mean_curvature, found.width)


def cylinder_radius_from_peak(peak_mm, blur_mm: float) -> np.ndarray:
    """The radius (mm) of the solid cylinder whose wall, blurred by a Gaussian of ``blur_mm`` (scanner
    and derivative filter together: the median ``width`` of boundary points), has its gradient
    magnitude peak at ``peak_mm`` from the axis: the exact inverse of the blur model the curvature
    correction rests on (C++ image::cylinder_radius_from_peak). Wide vessels gain blur^2 / (2 R);
    vessels near the blur's width, whose peak lies *outside* the wall, shrink; a peak within one blur
    of the axis gives 0. InputError for a blur that is not positive or a negative peak."""
    blur = positive_number(blur_mm, "blur_mm (mm)")
    peak = real_array(peak_mm, "peak_mm")
    if np.any(peak < 0):
        raise InputError("peak_mm: distances from the axis cannot be negative")
    radius = blur * _image.cylinder_radius_from_peak(peak / blur)
    return radius.reshape(np.shape(peak_mm))  # a number gives a 0-d array, as numpy's functions do
