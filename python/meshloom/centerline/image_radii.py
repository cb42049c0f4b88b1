"""The radii of an image's centerlines, from two models of a solid cylinder blurred by a Gaussian of
the image's blur (scanner and derivative filter together, ``blur``: the boundary points' median
profile width).

- Wall peaks. The extraction's radius at a point is the distance of its slice's wall points, the
  gradient magnitude peaks, from the line; the peak of a blurred cylinder of radius R lies where
  meshloom.image.cylinder_radius_from_peak inverts it. Exact for wide vessels, where it adds
  blur^2 / (2 R); for vessels under about 1.5 blurs the map is flat (the peak never comes nearer
  than one blur to the axis), so a small error of the peak becomes a large error of the radius.
- Centre intensity. The image smoothed by the derivative filter, at the center point, is
  B + (V - B) (1 - exp(-R^2 / (2 blur^2))) on such a cylinder (B the background, V the vessel's
  plateau): well conditioned where the peaks are not. V comes from the same relation at the center
  points of vessels wider than WIDE_BLURS blurs, whose radii the peaks give well (the median over
  them), B is the image's median; without a wide vessel (fewer than MIN_WIDE_POINTS such points)
  the model is not used.

The radius is the peak model's above PEAK_FROM + 1 blurs, the centre model's below PEAK_FROM
blurs, blended linearly in between; never under RADIUS_FLOOR blurs (a vessel thinner than the
image resolves). On the tree phantom (0.3 x 0.3 x 0.4 mm, blur 0.51 mm) this takes the radius
error of vessels 2.7-4 voxels across from +13 % (peaks alone) to +2 %.
"""
from __future__ import annotations

import numpy as np

from ..image.boundary_points import cylinder_radius_from_peak
from ..image.volume import Volume

__all__ = ["MIN_WIDE_POINTS", "PEAK_FROM", "RADIUS_FLOOR", "WIDE_BLURS", "centre_intensity", "image_radii"]

PEAK_FROM = 1.5        # blurs: below, the centre model; above PEAK_FROM + 1, the peak model
WIDE_BLURS = 2.5       # vessels this many blurs in radius tell the plateau (their centres within 5 % of it)
MIN_WIDE_POINTS = 5
RADIUS_FLOOR = 0.25    # blurs


def centre_intensity(volume: Volume, points, sigma_mm: float) -> np.ndarray:
    """The image smoothed by a Gaussian of ``sigma_mm`` mm at ``points`` (n, 3) mm: each point's
    Gaussian-weighted mean of the voxels within 3 sigma (exact at any position, no interpolation
    of the smoothed image)."""
    data = np.asarray(volume.data)
    spacing = np.asarray(volume.spacing, dtype=np.float64)
    reach = np.ceil(3 * sigma_mm / spacing).astype(np.int64)
    offsets = np.stack(np.meshgrid(*[np.arange(-r, r + 1) for r in reach], indexing="ij"), axis=-1).reshape(-1, 3)
    index = volume.physical_to_index(np.asarray(points, dtype=np.float64)).reshape(-1, 3)
    size = np.asarray(volume.size)
    out = np.empty(len(index))
    chunk = max(1, 2_000_000 // len(offsets))  # points at a time: (chunk, offsets) arrays of ~16 MB
    for start in range(0, len(index), chunk):
        x = index[start:start + chunk]
        near = np.rint(x).astype(np.int64)[:, None, :] + offsets[None]  # (c, m, 3) voxel indices
        d = (near - x[:, None, :]) * spacing  # their offsets in mm along the index axes
        w = np.exp(-0.5 * np.sum(d * d, axis=2) / sigma_mm ** 2)
        near = np.clip(near, 0, size - 1)  # the border continued, as the filter does
        values = data[near[..., 2], near[..., 1], near[..., 0]]
        out[start:start + chunk] = np.sum(w * values, axis=1) / np.sum(w, axis=1)
    return out


def image_radii(points, peak_radius, blur: float, volume: Volume | None = None, sigma_mm: float | None = None,
                background: float | None = None) -> tuple[np.ndarray, dict]:
    """(radius (n,) mm, what was done) for center ``points`` (n, 3) mm whose wall peaks lie
    ``peak_radius`` (n,) mm from the line, in an image of ``blur`` mm (see the module
    documentation). ``volume``, ``sigma_mm`` (the derivative filter's width) and ``background``
    (the image's median) enable the centre model; without them only the peak model is used."""
    peak_model = cylinder_radius_from_peak(np.asarray(peak_radius, dtype=np.float64), blur)
    info = {"blur_mm": blur, "model": "solid cylinder blurred by a Gaussian", "centre_model": False}
    radius = peak_model
    if volume is not None and sigma_mm and background is not None:
        wide = peak_model > WIDE_BLURS * blur
        if np.count_nonzero(wide) >= MIN_WIDE_POINTS:
            at = centre_intensity(volume, points, sigma_mm)
            reached = -np.expm1(-peak_model[wide] ** 2 / (2 * blur ** 2))  # the share of the plateau there
            plateau = float(background + np.median((at[wide] - background) / reached))
            share = np.clip((at - background) / (plateau - background), 0.0, 1.0 - 1e-9)
            centre_model = blur * np.sqrt(-2.0 * np.log1p(-share))
            weight = np.clip(peak_model / blur - PEAK_FROM, 0.0, 1.0)
            radius = weight * peak_model + (1 - weight) * centre_model
            info.update(centre_model=True, plateau=plateau, background=float(background),
                        centre_points=int(np.count_nonzero(weight < 1)))
        else:
            info["why_not_centre_model"] = (f"fewer than {MIN_WIDE_POINTS} center points of vessels wider than "
                                            f"{WIDE_BLURS:g} blurs: the vessel's plateau intensity is not known")
    floor = RADIUS_FLOOR * blur
    info["floored"] = int(np.count_nonzero(radius < floor))
    return np.maximum(radius, floor), info
