"""Image to vessel surface (chapter 7.2.2): segment from seeds, remove loops, extract the surface.

    extract_vessel_surface(volume, seeds, seeds_in="physical", lower=None, upper=None,
                           remove_loops=True, keep_rings=False, truth=None) -> VesselSurface

The surface is the Marching Tetrahedra iso-surface of the image *restricted to the segmentation*
(:func:`mask_field`): inside the mask the image is raised to at least ``iso + margin``, outside
it lowered to at most ``iso - margin``. The sign of every voxel is then the mask's, so the surface
has exactly the mask's components and genus (the mask is face-connected and free of edge/corner
contacts), while its vertices sit where the image itself crosses the threshold between a vessel
voxel and a background voxel: sub-voxel positions without giving up topological control.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .._core import InputError
from ..image.loop_removal import remove_loops as cut_loops
from ..image.marching_tetrahedra import marching_tetrahedra
from ..image.region_growing import connected_threshold, estimate_thresholds, seed_voxels
from ..image.volume import Volume
from ..progress import ProgressArg
from ..surface.triangle_surface import TriangleSurface

__all__ = ["VesselSurface", "extract_vessel_surface", "mask_field", "mask_surface"]

# Fraction of the vessel contrast kept between every voxel and the iso-value: vertices stay a few
# per cent of an edge away from voxel centres, so no triangle degenerates.
_MARGIN = 0.02


def mask_field(volume: Volume, mask: Volume, iso: float, bright: bool = True) -> np.ndarray:
    """float32 [k, j, i]: the image (negated for dark vessels) clamped above ``iso`` inside
    ``mask`` and below it outside, so {field >= iso} is exactly the mask."""
    image = np.asarray(volume.data, dtype=np.float32)
    inside = np.asarray(mask.data) != 0
    if image.shape != inside.shape:
        raise InputError(f"the mask's shape {inside.shape} differs from the image's {image.shape}")
    if not inside.any():
        raise InputError("the segmentation is empty: no surface to extract")
    field = image if bright else -image
    level = iso if bright else -iso
    contrast = float(np.median(field[inside])) - level
    margin = np.float32(max(abs(contrast), 1e-6 * max(abs(level), 1.0)) * _MARGIN)
    return np.where(inside, np.maximum(field, level + margin), np.minimum(field, level - margin))


def mask_surface(volume: Volume, mask: Volume, iso: float, bright: bool = True, *, image: Volume | None = None,
                 progress=None):
    """The surface of ``mask`` where the image crosses ``iso``: Marching Tetrahedra of mask_field
    (a bright vessel's wall where it rises through ``iso``, a dark one's where it falls), in
    ``volume``'s geometry; ``image`` (default ``volume``) the intensities used, e.g. smoothed."""
    field = mask_field(volume if image is None else image, mask, iso, bright)
    return marching_tetrahedra(volume.with_data(field), iso if bright else -iso, progress=progress)


def _is_bright(volume: Volume, mask: Volume) -> bool:
    """Whether the segmented vessel is brighter than the voxels just outside it (a band of
    thresholds says nothing about which side of it the background lies on)."""
    from scipy import ndimage

    inside = np.asarray(mask.data) != 0
    shell = ndimage.binary_dilation(inside) & ~inside
    image = np.asarray(volume.data)
    return bool(not shell.any() or np.median(image[inside]) >= np.median(image[shell]))


@dataclass
class VesselSurface:
    """A vessel surface with the segmentation it came from and what happened on the way."""

    surface: TriangleSurface
    mask: Volume
    thresholds: tuple[float, float]
    iso: float
    seeds_ijk: np.ndarray
    loops: object = None              # meshloom.image.LoopRemoval, or None when loop removal was off
    seconds: dict = field(default_factory=dict)
    truth_distance: dict | None = None  # distance of the vertices to an exact surface, when given

    def report(self) -> dict:
        """JSON-able summary: topology, size, thresholds, loops cut, timings (s), truth distances."""
        s = self.surface
        components = int(s.components().max()) + 1 if len(s.triangles) else 0
        voxel_volume = float(np.prod(self.mask.spacing))
        report = {
            "triangles": int(len(s.triangles)), "vertices": int(len(s.points)), "components": components,
            "euler_characteristic": s.euler_characteristic(), "genus": s.genus(),
            "closed_manifold": s.is_closed_manifold(), "consistently_oriented": s.is_consistently_oriented(),
            "enclosed_volume_mm3": s.volume(), "area_mm2": s.area(),
            "mask_voxels": int(np.count_nonzero(self.mask.data)),
            "mask_volume_mm3": float(np.count_nonzero(self.mask.data)) * voxel_volume,
            # Unbounded sides as null: JSON has no infinity.
            "thresholds": [float(v) if np.isfinite(v) else None for v in self.thresholds], "iso": float(self.iso),
            "seeds_ijk": self.seeds_ijk.tolist(), "seconds": dict(self.seconds),
        }
        report["loops"] = None if self.loops is None else self.loops.report()
        if self.truth_distance is not None:
            report["distance_to_truth"] = dict(self.truth_distance)
        return report

    def __str__(self) -> str:
        r = self.report()
        lines = [f"vessel surface: {r['triangles']:,} triangles, {r['vertices']:,} vertices, "
                 f"{r['components']} component(s), Euler characteristic {r['euler_characteristic']}, genus {r['genus']}",
                 f"  closed 2-manifold: {r['closed_manifold']}, consistently oriented: {r['consistently_oriented']}",
                 f"  enclosed volume {r['enclosed_volume_mm3']:.1f} mm^3 (mask {r['mask_volume_mm3']:.1f} mm^3), "
                 f"area {r['area_mm2']:.1f} mm^2",
                 f"  thresholds [{self.thresholds[0]:g}, {self.thresholds[1]:g}], iso-value {r['iso']:g}"]
        if self.loops is not None:
            lines.append("  " + str(self.loops).replace("\n", "\n  "))
        if self.truth_distance is not None:
            d = self.truth_distance
            lines.append(f"  distance to the exact surface: RMS {d['rms_mm']:.4f} mm ({d['rms_voxel']:.3f} voxel), "
                         f"max {d['max_mm']:.4f} mm")
        lines.append("  time: " + ", ".join(f"{k} {v:.2f} s" for k, v in self.seconds.items()))
        return "\n".join(lines)


def extract_vessel_surface(volume: Volume, seeds, *, seeds_in: str = "physical", lower: float | None = None,
                           upper: float | None = None, radius_mm: float = 5.0, remove_loops: bool = True,
                           keep_rings: bool = False, smoothing_mm: float | None = None, truth=None,
                           progress: ProgressArg = None) -> VesselSurface:
    """Segment the vessel grown from ``seeds`` (connected threshold; thresholds estimated around the
    seeds unless given), cut its loops so it is a tree (unless ``remove_loops`` is False;
    ``keep_rings``: True keeps every loop, points in the seeds' units keep the loops nearest them,
    see meshloom.image.remove_loops), and extract its surface
    with :func:`mask_field` + Marching Tetrahedra, from the image smoothed by a Gaussian of
    ``smoothing_mm`` (standard deviation, mm; default half the smallest voxel spacing, 0 = the
    image as it is): it lowers the noise in the vertex positions. ``truth`` (a PhantomTruth) adds
    the distance of the vertices to the exact surface to the report. InputError for bad seeds, thresholds or images.
    """
    if not isinstance(volume, Volume):
        raise InputError(f"volume must be a meshloom.image.Volume, got {type(volume).__name__}")
    smoothing_mm = 0.5 * float(np.min(volume.spacing)) if smoothing_mm is None else float(smoothing_mm)
    if not (np.isfinite(smoothing_mm) and smoothing_mm >= 0):
        raise InputError(f"smoothing_mm must be >= 0 mm, got {smoothing_mm}")
    seconds = {}
    started = time.perf_counter()
    ijk = seed_voxels(volume, seeds, seeds_in)
    if lower is None and upper is None:
        lower, upper = estimate_thresholds(volume, ijk, radius_mm, seeds_in="voxel")
    lower = float("-inf") if lower is None else float(lower)
    upper = float("inf") if upper is None else float(upper)
    mask = connected_threshold(volume, ijk, lower, upper, seeds_in="voxel", progress=progress)
    fraction = np.count_nonzero(mask.data) / mask.data.size
    if fraction > 0.4:  # vessels fill a small part of an image; this is the background
        raise InputError(f"the segmentation fills {100 * fraction:.0f} % of the volume: the seed is probably in "
                         f"the background (thresholds [{lower:g}, {upper:g}]); put it inside the vessel or give "
                         "lower/upper")
    seconds["segmentation"] = time.perf_counter() - started
    loops = None
    if remove_loops:
        started = time.perf_counter()
        if not isinstance(keep_rings, bool) and keep_rings is not None:
            keep_rings = seed_voxels(volume, keep_rings, seeds_in)  # ring points, in the seeds' units
        loops = cut_loops(mask, ijk, seeds_in="voxel", keep_rings=keep_rings, progress=progress)
        mask = loops.mask
        seconds["loop_removal"] = time.perf_counter() - started
    started = time.perf_counter()
    # A bright vessel's wall is where the image crosses its lower threshold, a dark one's its upper.
    if not (np.isfinite(lower) or np.isfinite(upper)):
        raise InputError("the thresholds are unbounded on both sides: give lower (bright vessels) or upper")
    bright = _is_bright(volume, mask) if np.isfinite(lower) and np.isfinite(upper) else bool(np.isfinite(lower))
    iso = lower if bright else upper
    image = volume
    if smoothing_mm > 0:
        from scipy import ndimage

        sigma = [smoothing_mm / s for s in volume.spacing[::-1]]  # data axes are k, j, i
        image = volume.with_data(ndimage.gaussian_filter(np.asarray(volume.data, np.float32), sigma))
    surface = mask_surface(volume, mask, iso, bright, image=image, progress=progress)
    seconds["surface"] = time.perf_counter() - started
    distance = None
    if truth is not None:
        d = np.abs(truth.signed_distance(surface.points))
        voxel = float(np.min(volume.spacing))
        rms = float(np.sqrt(np.mean(d ** 2)))
        distance = {"rms_mm": rms, "max_mm": float(d.max()), "rms_voxel": rms / voxel, "voxel_mm": voxel}
    return VesselSurface(surface, mask, (lower, upper), iso, ijk, loops, seconds, distance)
