"""Fuzzy connectedness (Udupa & Samarasekera 1996): fuzzy connected-threshold region growing
(chapter 7.2.2), under the same topological control as :func:`connected_threshold`.

Face neighbours have an affinity in [0, 1]: an object-feature Gaussian of the pair's mean intensity
around the object's ``mean`` (width ``sigma``) times a homogeneity Gaussian of their intensity step
(width ``homogeneity_sigma``). A voxel's connectedness to the seeds is the strength of its strongest
face path, a path being as strong as its weakest affinity (C++, Dijkstra-like max-min propagation).
The object is {connectedness >= threshold}, then the edge/corner post-check of connected_threshold,
so its 6-connected components are the components of its Marching Tetrahedra surface.

Parameters not given are estimated from a ball around the seeds as in estimate_thresholds: Otsu's
split into object (the seeds' side) and background, C the difference of the class means. ``mean`` is
the object class mean and the feature is one-sided (``side`` +1 for bright seeds: a vessel's core is
brighter than its class mean, which includes the partial-volume rim, and must not count against it).
``sigma`` = 0.3 C and ``homogeneity_sigma`` = 0.5 C: with both terms the affinity falls to 1/2 about
where the blurred wall crosses the class-mean midpoint, so threshold 1/2 ends the object near the 50 %
iso-level. These widths were calibrated on blurred, noisy tube and tree phantoms (noise 5 % of the
contrast): Dice 0.95 / 0.93 against the exact inside, against 0.93 / 0.92 for the crisp estimate;
wider object features take in the rim (0.42 C: Dice 0.83), narrower ones lose it.
"""
from __future__ import annotations

import math

import numpy as np

from .._core import InputError
from .._core import image as _image
from ..progress import ProgressArg, progress_callback
from .region_growing import connected_threshold, otsu_threshold, seed_ball_values, seed_voxels
from .volume import Volume

__all__ = ["fuzzy_connectedness", "fuzzy_connectivity", "estimate_fuzzy_affinity"]

# Default widths per unit of class contrast (see the module docstring).
_SIGMA = 0.3
_HOMOGENEITY = 0.5


def _volume(volume) -> Volume:
    if not isinstance(volume, Volume):
        raise InputError(f"volume must be a meshloom.image.Volume, got {type(volume).__name__}")
    if volume.data.size == 0:
        raise InputError(f"the volume is empty (shape {volume.data.shape})")
    if volume.data.dtype.kind not in "biuf":
        raise InputError(f"the volume must hold numbers, got dtype {volume.data.dtype}")
    return volume


def estimate_fuzzy_affinity(volume: Volume, seeds, radius_mm: float = 5.0, *,
                            seeds_in: str = "physical") -> tuple[float, float, float, int]:
    """(mean, sigma, homogeneity_sigma, side) of the affinity, from the voxels within ``radius_mm`` mm
    of the seeds (see the module docstring); side is +1 for bright seeds, -1 for dark ones. InputError
    when that ball is uniform or the seeds straddle Otsu's split."""
    volume = _volume(volume)
    ijk = seed_voxels(volume, seeds, seeds_in)
    data = np.asarray(volume.data)
    values = seed_ball_values(volume, ijk, radius_mm, "give mean/sigma")
    split = otsu_threshold(values)
    high, low = values[values > split].mean(), values[values <= split].mean()
    seed_values = data[ijk[:, 2], ijk[:, 1], ijk[:, 0]].astype(np.float64)
    if np.all(seed_values > split):
        mean, side = high, 1
    elif np.all(seed_values <= split):
        mean, side = low, -1
    else:
        raise InputError(f"the seeds' values {seed_values.tolist()} lie on both sides of Otsu's split {split:g}: "
                         "give mean/sigma")
    contrast = float(high - low)
    return float(mean), _SIGMA * contrast, _HOMOGENEITY * contrast, side


def _affinity(volume, ijk, mean, sigma, homogeneity_sigma, side, radius_mm):
    if mean is None or sigma is None or homogeneity_sigma is None or side is None:
        est = estimate_fuzzy_affinity(volume, ijk, radius_mm, seeds_in="voxel")
        mean = est[0] if mean is None else mean
        sigma = est[1] if sigma is None else sigma
        homogeneity_sigma = est[2] if homogeneity_sigma is None else homogeneity_sigma
        side = est[3] if side is None else side
    if side not in (-1, 0, 1):
        raise InputError(f"side must be -1, 0 or +1, got {side!r}")
    for name, v in (("mean", mean), ("sigma", sigma), ("homogeneity_sigma", homogeneity_sigma)):
        try:
            v = float(v)
        except (TypeError, ValueError):
            raise InputError(f"{name} must be a number, got {v!r}") from None
        if not math.isfinite(v) or (name != "mean" and v <= 0):
            raise InputError(f"{name} must be finite{'' if name == 'mean' else ' and > 0'}, got {v!r}")
    return float(mean), float(sigma), float(homogeneity_sigma), int(side)


def fuzzy_connectivity(volume: Volume, seeds, *, seeds_in: str = "physical", mean: float | None = None,
                       sigma: float | None = None, homogeneity_sigma: float | None = None, side: int | None = None,
                       floor: float = 0.0,
                       radius_mm: float = 5.0, progress: ProgressArg = None) -> Volume:
    """The float32 connectedness map in [0, 1] (seeds 1), same geometry as ``volume``; voxels below
    ``floor`` are not propagated and hold 0 (a floor makes it much faster on large volumes)."""
    volume = _volume(volume)
    data = np.asarray(volume.data)
    if data.dtype == np.bool_:
        data = data.view(np.uint8)
    ijk = seed_voxels(volume, seeds, seeds_in)
    mean, sigma, homogeneity_sigma, side = _affinity(volume, ijk, mean, sigma, homogeneity_sigma, side, radius_mm)
    with progress_callback(progress, data.size) as callback:
        strength = _image.fuzzy_connectedness(np.ascontiguousarray(data), ijk, mean, sigma, homogeneity_sigma,
                                              side, float(floor), callback)
    return volume.with_data(strength)


def fuzzy_connectedness(volume: Volume, seeds, *, seeds_in: str = "physical", mean: float | None = None,
                        sigma: float | None = None, homogeneity_sigma: float | None = None,
                        side: int | None = None, threshold: float = 0.5, radius_mm: float = 5.0, progress: ProgressArg = None) -> Volume:
    """The uint8 mask (1 = object) of the voxels whose fuzzy connectedness to the seeds reaches
    ``threshold`` (in (0, 1]), after the edge/corner post-check of connected_threshold; same
    geometry as ``volume``. Seeds as in connected_threshold (mm, or voxel indices with
    ``seeds_in="voxel"``); affinity parameters not given are estimated (estimate_fuzzy_affinity).
    InputError for bad seeds, NaN/inf voxels, bad parameters, and a threshold that takes in the
    whole volume."""
    try:
        threshold = float(threshold)
    except (TypeError, ValueError):
        raise InputError(f"threshold must be a number in (0, 1], got {threshold!r}") from None
    if not (0 < threshold <= 1):
        raise InputError(f"threshold must lie in (0, 1], got {threshold!r}")
    strength = fuzzy_connectivity(volume, seeds, seeds_in=seeds_in, mean=mean, sigma=sigma,
                                  homogeneity_sigma=homogeneity_sigma, side=side, floor=threshold, radius_mm=radius_mm,
                                  progress=progress)
    # {strength >= threshold} is face-connected to the seeds already; growing over it again applies
    # the post-check and keeps what a face path still joins to a seed.
    ijk = seed_voxels(volume, seeds, seeds_in)
    return connected_threshold(strength, ijk, lower=threshold, seeds_in="voxel")
