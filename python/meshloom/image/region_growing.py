"""Segmentation under topological control (chapter 7.2.2): connected-threshold region growing.

The object grows from the seeds through voxel faces only (6-connectivity) over the voxels with
``lower <= value <= upper``. A post-check then removes every contact by an edge or a corner that
the Marching Tetrahedra split would join although no face path through the same voxel square or
cube does, so the 6-connected components of the mask are the components of its surface (one
surface component each, plus one per enclosed cavity). Only components holding a seed are kept.
"""
from __future__ import annotations

import numpy as np

from .._core import InputError
from .._core import image as _image
from ..progress import ProgressArg, progress_callback
from .volume import Volume

__all__ = ["connected_threshold", "estimate_thresholds", "remove_diagonal_contacts", "seed_voxels"]


def seed_voxels(volume: Volume, seeds, seeds_in: str = "physical") -> np.ndarray:
    """int64 (n, 3) voxel indices (i, j, k) of ``seeds``: points (3,) or (n, 3) in mm (``"physical"``,
    rounded to the nearest voxel centre) or voxel indices (``"voxel"``). Indices are not range-checked
    here; the growing reports seeds outside the volume."""
    seeds = np.asarray(seeds, dtype=np.float64)
    if seeds.ndim == 1:
        seeds = seeds[None, :]
    if seeds.ndim != 2 or seeds.shape[1] != 3 or len(seeds) == 0:
        raise InputError(f"seeds must be one point (3,) or points (n, 3), got shape {seeds.shape}")
    if not np.all(np.isfinite(seeds)):
        raise InputError("seeds must be finite")
    if seeds_in == "physical":
        seeds = volume.physical_to_index(seeds)
    elif seeds_in == "voxel":
        if np.any(seeds != np.round(seeds)):
            raise InputError("voxel seeds must be whole indices (i, j, k)")
    else:
        raise InputError(f"seeds_in must be 'physical' (mm) or 'voxel', got {seeds_in!r}")
    return np.rint(seeds).astype(np.int64)


def otsu_threshold(values: np.ndarray) -> float:
    """The threshold that maximises the between-class variance of ``values`` (256-bin histogram)."""
    counts, edges = np.histogram(values, bins=256)
    centres = (edges[:-1] + edges[1:]) / 2
    weight = np.cumsum(counts).astype(np.float64)
    mass = np.cumsum(counts * centres)
    total_w, total_m = weight[-1], mass[-1]
    below, above = weight[:-1], total_w - weight[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        between = below * above * (mass[:-1] / below - (total_m - mass[:-1]) / above) ** 2
    between[~np.isfinite(between)] = -1
    return float(edges[1:-1][int(np.argmax(between))])


def seed_ball_values(volume: Volume, ijk: np.ndarray, radius_mm: float, instead: str) -> np.ndarray:
    """float64 values of the voxels within ``radius_mm`` mm of any seed (voxel indices (n, 3)),
    pooled. InputError for a bad radius, a seed outside the volume, non-finite voxels, or a uniform
    neighbourhood (the message ends with what to do ``instead``)."""
    if not (np.isfinite(radius_mm) and radius_mm > 0):
        raise InputError(f"radius_mm must be positive, got {radius_mm}")
    data = np.asarray(volume.data)
    size = np.asarray(volume.size)
    if np.any(ijk < 0) or np.any(ijk >= size):
        raise InputError(f"a seed lies outside the volume of {' x '.join(map(str, volume.size))} voxels")
    spacing = np.asarray(volume.spacing, dtype=np.float64)
    reach = np.ceil(radius_mm / spacing).astype(int)
    pooled = []
    for s in ijk:
        lo, hi = np.maximum(s - reach, 0), np.minimum(s + reach + 1, size)
        block = data[lo[2]:hi[2], lo[1]:hi[1], lo[0]:hi[0]]
        k, j, i = np.meshgrid(*[(np.arange(lo[a], hi[a]) - s[a]) * spacing[a] for a in (2, 1, 0)], indexing="ij")
        pooled.append(block[i * i + j * j + k * k <= radius_mm ** 2].astype(np.float64))
    values = np.concatenate(pooled)
    if not np.all(np.isfinite(values)):
        raise InputError("the neighbourhood of the seeds has non-finite voxels")
    if values.max() == values.min():
        raise InputError(f"the image is uniform ({values.min():g}) within {radius_mm:g} mm of the seeds: "
                         f"enlarge radius_mm or {instead}")
    return values


def estimate_thresholds(volume: Volume, seeds, radius_mm: float = 5.0, *,
                        seeds_in: str = "physical") -> tuple[float, float]:
    """(lower, upper) for :func:`connected_threshold`, estimated from the image around the seeds.

    The voxels within ``radius_mm`` (mm, physical distance) of every seed are pooled; the ball should
    be larger than the vessel so that it holds both vessel and background. Otsu's method splits that
    neighbourhood's histogram into background and vessel at the value that maximises the variance
    between the two classes; the threshold is then put half-way between the two class means, which
    for partial-volume voxels is the 50 % iso-level of the vessel/background contrast (Otsu's own
    split drifts toward the smaller class when, as usual, the ball holds far more background). The
    seeds' side of the split is the object: bright seeds give ``(threshold, +inf)``, dark seeds
    ``(-inf, threshold)``. InputError when the neighbourhood is uniform (no boundary
    inside the ball: enlarge ``radius_mm`` or give the thresholds) or the seeds straddle the split.
    """
    ijk = seed_voxels(volume, seeds, seeds_in)
    data = np.asarray(volume.data)
    values = seed_ball_values(volume, ijk, radius_mm, "give lower/upper")
    split = otsu_threshold(values)
    threshold = float((values[values <= split].mean() + values[values > split].mean()) / 2)
    seed_values = data[ijk[:, 2], ijk[:, 1], ijk[:, 0]].astype(np.float64)
    if np.all(seed_values > threshold):
        return threshold, float("inf")
    if np.all(seed_values <= threshold):
        return float("-inf"), threshold
    raise InputError(f"the seeds' values {seed_values.tolist()} lie on both sides of the estimated threshold "
                     f"{threshold:g}: give lower/upper")


def connected_threshold(volume: Volume, seeds, lower: float | None = None, upper: float | None = None, *,
                        seeds_in: str = "physical", radius_mm: float = 5.0,
                        progress: ProgressArg = None) -> Volume:
    """The uint8 mask (1 = object) of the voxels with ``lower <= value <= upper`` that face paths
    inside that range join to a seed, after the edge/corner post-check; same geometry as ``volume``.

    ``seeds``: one point (3,) or points (n, 3), in mm (``seeds_in="physical"``, rounded to the
    nearest voxel) or voxel indices (i, j, k) (``seeds_in="voxel"``). When both thresholds are None
    they come from :func:`estimate_thresholds` (ball of ``radius_mm`` mm); one None means unbounded
    on that side. float32 and uint8 images are read in place, other dtypes as float64 (a copy).
    InputError for a seed outside the volume, a seed value outside the thresholds (the segmentation
    would be empty), thresholds that select every voxel, NaN/inf voxels and empty volumes.
    """
    if not isinstance(volume, Volume):
        raise InputError(f"volume must be a meshloom.image.Volume, got {type(volume).__name__}")
    data = np.asarray(volume.data)
    if data.size == 0:
        raise InputError(f"the volume is empty (shape {data.shape})")
    if data.dtype.kind not in "biuf":
        raise InputError(f"the volume must hold numbers, got dtype {data.dtype}")
    if data.dtype == np.bool_:
        data = data.view(np.uint8)
    ijk = seed_voxels(volume, seeds, seeds_in)
    if lower is None and upper is None:
        lower, upper = estimate_thresholds(volume, ijk, radius_mm, seeds_in="voxel")
    lower = float("-inf") if lower is None else float(lower)
    upper = float("inf") if upper is None else float(upper)
    with progress_callback(progress, data.size) as callback:
        mask = _image.connected_threshold(np.ascontiguousarray(data), [float(v) for v in volume.spacing], ijk,
                                          lower, upper, callback)
    return volume.with_data(mask)


def remove_diagonal_contacts(mask, keep=None) -> tuple[np.ndarray, int]:
    """The post-check alone: (uint8 mask [k, j, i], voxels changed) for a 0/1 array (or a Volume's
    data). Object voxels that touch only by an edge or corner joined by the Marching Tetrahedra
    split lose the one with fewer face neighbours; ``keep`` (int64 (n, 3) voxel indices i, j, k) are
    never removed (two kept voxels get the square or cube between them filled instead)."""
    data = np.asarray(getattr(mask, "data", mask))
    if data.ndim != 3:
        raise InputError(f"the mask must be 3-D, got shape {data.shape}")
    if data.dtype.kind not in "biuf":
        raise InputError(f"the mask must hold numbers or booleans, got dtype {data.dtype}")
    keep = np.zeros((0, 3), np.int64) if keep is None else np.asarray(keep, dtype=np.int64).reshape(-1, 3)
    out, changed = _image.remove_diagonal_contacts(np.ascontiguousarray(data != 0, dtype=np.uint8), keep)
    return out, int(changed)
