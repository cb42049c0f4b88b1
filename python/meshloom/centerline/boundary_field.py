"""The vector field on the vessel boundary (chapter 7.3.1): boundary points with unit vectors
pointing into the vessel, the root and the open ends, from an image or from a triangle surface.

    image_boundary_field(volume, seeds, seeds_in="physical", lower=None, upper=None, radius_mm=5.0,
                         mask=None, sigma_mm=None, threshold=None) -> BoundaryField
    surface_boundary_field(surface, spacing_mm=None, units="mm", intersections=True) -> BoundaryField
    boundary_field(volume_or_surface, seeds=None, **options) -> BoundaryField   (either of the two)

A BoundaryField holds what the centerline extraction takes (meshloom.centerline.extract):
``points`` (n, 3) mm, ``inward`` (n, 3) unit vectors into the vessel, ``root`` (3,) mm (the seed;
the largest open end's centre; None for a closed surface) and ``ends`` (meshloom.surface.OpenEnd:
centre, normal out of the vessel, radius, area, ``rim`` indices into ``points``).

From an image (the seed's chapter: the gradient directions at the sub-voxel boundary points):

1. segmentation as ``meshloom surface`` does it: connected threshold from the seeds (mm or voxels),
   the thresholds estimated around the seeds unless given (or a mask of your own). Loops are not
   cut: the mask only says which boundary points are the vessel's, and cutting a loop takes voxels
   out of the vessel where two walls touch, changing no point within a voxel of a wall;
2. meshloom.image.boundary_points on the image cropped to the segmentation (plus the filter's
   reach), kept where their voxel lies within a voxel of the mask's boundary (a voxel with both
   vessel and background in its 3 x 3 x 3 neighbourhood): clutter, other vessels and noise are
   dropped. As the band keeps the noise away, the gradient threshold is WALL_THRESHOLD_FRACTION of
   boundary_points' default (a quarter of the strongest walls' magnitude): the walls of vessels 2-3
   voxels across, dimmed by partial volume, count. The points are the magnitude peaks, without the
   curvature correction: ``info["blur_mm"]``, the median profile width (scanner and filter), lets
   the radii be corrected by the exact blur model of a cylinder instead
   (meshloom.image.cylinder_radius_from_peak), which holds for vessels down to the blur's width,
   where the first-order shift overshoots (the ends' radii here; the centerlines' in
   meshloom.centerline.image_radii, which also reads the intensity of ``image``);
3. inward: boundary_points' normals point from bright to dark, out of a bright vessel. The mask
   decides: the vessel is bright when, for most points, the mask (interpolated) is higher a voxel
   behind the normal than a voxel ahead of it; a point whose vector then points out of the mask
   (the wall of a neighbouring structure in the band) is dropped;
4. the ends: each cross-section of the mask on a face of the image (2-D components of the border
   layer, at least END_MIN_VOXELS voxels). Its axis is the line through the centroids of the
   vessel's voxels in the layers within END_DEPTH radii of the border (a tree's vessels may bend
   within two radii; the gradient vectors there are not used: within two filter widths of the
   border the filter sees the image continued by its border layer, which bends an oblique vessel's
   vectors). The end's centre is where the axis meets the border layer, its normal the axis
   direction out of the image, its radius the mean distance from the axis of the boundary points
   in those layers (or the cross-section's area times the cosine of the axis' tilt, as a disc,
   when too few). A cross-section the axis runs along (|axis . face normal| < END_MIN_COSINE) is
   a vessel grazing the border, not an end.

From a surface: the vertices with inward vertex normals (area-weighted triangle normals of the
surface oriented outward by meshloom.surface.orient_outward, negated), optionally resampled
evenly (sample_evenly, normals interpolated); the open ends (meshloom.surface.open_ends), the
largest the root; the surface checked first (meshloom.surface.check_surface). Of a surface in
several pieces only the largest (by area) is the vessel: a tree has one root. A capped surface
(patch ids, as ``meshloom cap`` writes them: 0 the wall, the caps above) loses its caps first, so
that each cap's rim is an open end.

Bad input is an InputError naming the problem: the seed outside the image; no vessel at the seed
(its voxel outside the thresholds, a region that fills more than BACKGROUND_FRACTION of the image,
or one whose wall shows almost no edge in the image: fewer than MIN_EDGE_COVERAGE boundary points
per voxel face of its surface, as a region grown through background noise); an empty or
single-voxel segmentation; a vessel nowhere 3 voxels across (no ball centred at a voxel of the
mask and free of boundary points has a radius of THIN_RADIUS voxels). For surfaces: the checks of
check_surface (degenerate triangles, non-manifold edges and vertices, wrong units,
self-intersections) and of open_ends (holes that are not clean ends).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .._arrays import positive_number
from .._core import InputError
from ..image.boundary_points import (boundary_points, curvature_corrected, cylinder_radius_from_peak, default_threshold,
                                     image_gradient)
from ..image.region_growing import connected_threshold, estimate_thresholds, seed_voxels
from ..image.volume import Volume
from ..progress import ProgressArg
from ..surface.checks import UNITS, check_surface
from ..surface.even_sampling import sample_evenly
from ..surface.open_ends import OpenEnd, boundary_loops, open_ends
from ..surface.orientation import orient_outward
from ..surface.triangle_surface import TriangleSurface, require_surface

__all__ = ["WALL_THRESHOLD_FRACTION", "BoundaryField", "boundary_field", "image_boundary_field", "surface_boundary_field",
           "BACKGROUND_FRACTION", "END_MIN_VOXELS", "END_MIN_COSINE", "END_DEPTH", "THIN_RADIUS", "MIN_EDGE_COVERAGE"]

# Of boundary_points' default gradient threshold (half the strongest walls'): a quarter of the strongest
# walls lies 2x above the 99th percentile of the gradient of 10 % noise (the tree phantom's), and the
# band keeps the rest of the image's noise away.
WALL_THRESHOLD_FRACTION = 0.5
BACKGROUND_FRACTION = 0.4  # a segmentation this large is the background (as pipeline.vessel_surface)
END_MIN_VOXELS = 7         # a cross-section of a 3-voxel vessel: pi 1.5^2
END_MIN_COSINE = 0.3       # the axis at most ~73 degrees from the border's normal
END_DEPTH = 1.0            # the ends are fitted over this many radii from the border
THIN_RADIUS = 1.2          # voxels: the widest inscribed ball of a vessel about 3 voxels across or more
MIN_EDGE_COVERAGE = 0.1    # boundary points per voxel face of the segmentation's surface: 0.45-0.8 on
                           # vessels, 0.001-0.003 on a region of background noise


@dataclass
class BoundaryField:
    """Boundary points, inward unit vectors, the root and the open ends of a vessel (see the
    module documentation). ``source`` "image" or "surface"; ``mask`` the segmentation and
    ``image`` the volume itself (images: the centerlines' radii read its intensity); ``info`` what
    was done (thresholds, counts, blur, seconds, ...)."""

    points: np.ndarray
    inward: np.ndarray
    root: np.ndarray | None
    ends: list = field(default_factory=list)
    source: str = "image"
    mask: Volume | None = None
    info: dict = field(default_factory=dict)
    image: Volume | None = None

    def __len__(self) -> int:
        return len(self.points)

    def report(self) -> dict:
        """JSON-able summary: counts, root, ends, info."""
        root = None if self.root is None else self.root.tolist()
        return {"source": self.source, "points": len(self), "root_mm": root, "ends": [e.as_dict() for e in self.ends],
                **self.info}


def _at(point) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in point) + ")"


# ------------------------------------------------------------------------------------ from an image

def _check_seeds(volume: Volume, seeds, seeds_in: str) -> np.ndarray:
    ijk = seed_voxels(volume, seeds, seeds_in)
    outside = np.any((ijk < 0) | (ijk >= np.asarray(volume.size)), axis=1)
    if outside.any():
        n = int(np.flatnonzero(outside)[0])
        given = np.asarray(seeds, dtype=np.float64).reshape(-1, 3)[n]
        lo, hi = volume.bounds
        unit = "mm" if seeds_in == "physical" else "voxel indices"
        raise InputError(f"the seed {_at(given)} {unit} (voxel {tuple(ijk[n].tolist())}) lies outside the image of "
                         f"{' x '.join(map(str, volume.size))} voxels, which spans {_at(lo)} to {_at(hi)} mm")
    return ijk


def _segment(volume: Volume, ijk: np.ndarray, lower, upper, radius_mm: float, progress) -> tuple[np.ndarray, tuple]:
    if lower is None and upper is None:
        lower, upper = estimate_thresholds(volume, ijk, radius_mm, seeds_in="voxel")
    lower = float("-inf") if lower is None else float(lower)
    upper = float("inf") if upper is None else float(upper)
    data = np.asarray(volume.data)
    values = data[ijk[:, 2], ijk[:, 1], ijk[:, 0]].astype(np.float64)
    off = np.flatnonzero((values < lower) | (values > upper))
    if len(off):
        n = int(off[0])
        raise InputError(f"no vessel at the seed: voxel {tuple(ijk[n].tolist())} holds {values[n]:g}, outside the "
                         f"thresholds [{lower:g}, {upper:g}]; put the seed inside the vessel or give lower/upper")
    mask = connected_threshold(volume, ijk, lower, upper, seeds_in="voxel", progress=progress)
    inside = np.asarray(mask.data) != 0
    fraction = np.count_nonzero(inside) / inside.size
    if fraction > BACKGROUND_FRACTION:
        raise InputError(f"no vessel at the seed: the region grown from it fills {100 * fraction:.0f} % of the image "
                         f"(thresholds [{lower:g}, {upper:g}]), the background rather than a vessel; put the seed "
                         "inside the vessel or give lower/upper")
    return inside, (lower, upper)


def _given_mask(volume: Volume, mask, ijk: np.ndarray) -> np.ndarray:
    from scipy import ndimage

    data = np.asarray(getattr(mask, "data", mask))
    if data.shape != volume.data.shape:
        raise InputError(f"the mask's shape {data.shape} differs from the image's {volume.data.shape} ([k, j, i])")
    if data.dtype.kind not in "biuf":
        raise InputError(f"the mask must hold numbers or booleans, got dtype {data.dtype}")
    inside = data != 0
    if not inside.any():
        raise InputError("the segmentation (the mask given) is empty: no vessel")
    at_seed = inside[ijk[:, 2], ijk[:, 1], ijk[:, 0]]
    if not at_seed.all():
        n = int(np.flatnonzero(~at_seed)[0])
        raise InputError(f"no vessel at the seed: the mask is 0 at voxel {tuple(ijk[n].tolist())}")
    labels, _ = ndimage.label(inside)  # face-connected components; those holding a seed are the vessel
    return np.isin(labels, np.unique(labels[ijk[:, 2], ijk[:, 1], ijk[:, 0]]))


def _check_size(inside: np.ndarray, thresholds) -> None:
    """InputError for a single-voxel segmentation."""
    if np.count_nonzero(inside) == 1:
        where = " (the mask given)" if thresholds is None else f" (thresholds [{thresholds[0]:g}, {thresholds[1]:g}])"
        raise InputError(f"the segmentation is a single voxel{where}: no vessel around the seed; put the seed inside "
                         "a vessel" + ("" if thresholds is None else " or widen the thresholds"))


def _check_thickness(volume: Volume, inside: np.ndarray, points: np.ndarray) -> None:
    """InputError when the vessel is nowhere about 3 voxels across: no ball centred at a voxel of
    the mask ``inside`` (of ``volume``) and free of boundary points has a radius of THIN_RADIUS
    voxels (the finest spacing). Measured on tubes: 1.0 for 2 voxels across, 1.26-1.35 for 3 (a
    voxel centre is rarely on the axis), 1.64-1.7 for 4."""
    from scipy import ndimage
    from scipy.spatial import cKDTree

    candidates = np.argwhere(ndimage.binary_erosion(inside))  # the deepest voxels, where there are any
    if len(candidates) == 0:
        candidates = np.argwhere(inside)
    candidates = candidates[::max(1, len(candidates) // 200_000)]
    voxel = float(min(volume.spacing))
    radius = float(cKDTree(points).query(volume.index_to_physical(candidates[:, ::-1].astype(float)))[0].max())
    if radius < THIN_RADIUS * voxel:
        raise InputError(f"the segmented vessel is nowhere 3 voxels across: its widest inscribed ball has a radius of "
                         f"{radius / voxel:.2f} voxels ({radius:.3g} mm; {THIN_RADIUS:g} voxels or more needed, 1.3 "
                         "for a 3-voxel vessel); the boundary vector field needs wider cross-sections: use an image "
                         "with finer voxels")


def _crop_box(inside: np.ndarray, margin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) voxel index ranges (i, j, k) of the mask's bounding box grown by ``margin``."""
    nz = [np.flatnonzero(inside.any(axis=axes)) for axes in ((0, 1), (0, 2), (1, 2))]  # i, j, k
    lo = np.array([n[0] for n in nz]) - margin
    hi = np.array([n[-1] for n in nz]) + 1 + margin
    return np.maximum(lo, 0), np.minimum(hi, np.asarray(inside.shape[::-1]))


def _interpolate(field: np.ndarray, index: np.ndarray) -> np.ndarray:
    """Trilinear values of ``field`` [k, j, i] at continuous indices (n, 3) (i, j, k)."""
    from scipy.ndimage import map_coordinates

    return map_coordinates(field, index[:, ::-1].T, order=1, mode="nearest")


def _image_ends(volume: Volume, inside: np.ndarray, points: np.ndarray) -> tuple[list, list]:
    """(ends, skipped) where the mask meets the faces of the image (see the module documentation)."""
    ends, skipped = [], []
    for axis in range(3):
        for side in (0, 1):
            _face_ends(volume, inside, points, axis, side, ends, skipped)
    ends.sort(key=lambda e: e.radius, reverse=True)
    return ends, skipped


def _layer_points(volume: Volume, axis: int, layer: int, rc: np.ndarray) -> np.ndarray:
    """Physical points (n, 3) of the voxels ``rc`` (rows, columns: the numpy axes left when
    ``axis``'s is taken away) of the image layer ``layer`` across ``axis``."""
    others = [a for a in range(3) if a != axis]
    ijk = np.zeros((len(rc), 3))
    ijk[:, axis] = layer
    ijk[:, others[1]], ijk[:, others[0]] = rc[:, 0], rc[:, 1]
    return volume.index_to_physical(ijk)


def _face_ends(volume: Volume, inside: np.ndarray, points: np.ndarray, axis: int, side: int, ends: list,
               skipped: list) -> None:
    """Append the ends on one face of the image (``axis`` 0, 1, 2 for i, j, k; ``side`` 0 at index
    0, 1 at the last) to ``ends``, and what was passed over, with why, to ``skipped``."""
    from scipy import ndimage

    spacing = np.asarray(volume.spacing)
    step = float(spacing[axis])
    layer_index = 0 if side == 0 else int(volume.size[axis]) - 1
    labels, count = ndimage.label(np.take(inside, layer_index, axis=2 - axis))  # numpy axes are k, j, i
    if count == 0:
        return
    outward = volume.direction[:, axis] * (1.0 if side else -1.0)
    pixel = float(np.prod(np.delete(spacing, axis)))
    name = f"image border {'ijk'[axis]} = {layer_index}"
    # the layers within END_DEPTH of the largest cross-section's radius, the border's first
    largest = float(np.sqrt(np.bincount(labels.ravel())[1:].max() * pixel / np.pi))
    depth_layers = min(int(volume.size[axis]), int(np.ceil(max(2 * step, END_DEPTH * largest) / step)) + 1)
    taken = np.arange(depth_layers) if side == 0 else layer_index - np.arange(depth_layers)
    slab_labels, _ = ndimage.label(np.moveaxis(np.take(inside, taken, axis=2 - axis), 2 - axis, 0))
    for label in range(1, count + 1):
        rc = np.argwhere(labels == label)
        pixels = _layer_points(volume, axis, layer_index, rc)
        where = f"{name} at {_at(pixels.mean(axis=0))} mm"
        if len(rc) < END_MIN_VOXELS:
            skipped.append(f"{where}: {len(rc)} voxel(s), too small for a cross-section")
            continue
        own = np.bincount(slab_labels[0][rc[:, 0], rc[:, 1]]).argmax()  # its vessel in the layers behind
        centroids = [_layer_points(volume, axis, taken[n], np.argwhere(slab_labels[n] == own)).mean(axis=0)
                     for n in range(depth_layers) if np.any(slab_labels[n] == own)]
        end = _fit_end(pixels, pixel, outward, step, np.asarray(centroids), points)
        if isinstance(end, str):
            skipped.append(f"{where}: {end}")
            continue
        end.where = name
        ends.append(end)


def _fit_end(pixels: np.ndarray, pixel_area: float, outward: np.ndarray, step: float, centroids: np.ndarray,
             points: np.ndarray):
    """The OpenEnd of one cross-section (its voxel centres ``pixels`` on the border layer, the
    centroids of the vessel's voxels in the layers behind it, within END_DEPTH radii), or a string
    saying why it is none."""
    plane = pixels[0] @ outward
    centre = pixels.mean(axis=0)
    d = outward
    if len(centroids) >= 3:  # the line through the layers' centroids, pointing out of the image
        d = np.linalg.svd(centroids - centroids.mean(axis=0), full_matrices=False)[2][0]
        if d @ outward < 0:
            d = -d
        if d @ outward < END_MIN_COSINE:
            return f"the vessel runs along the border (axis {np.degrees(np.arccos(min(d @ outward, 1))):.0f} " \
                   "degrees from its normal), no cross-section"
        on_axis = centroids.mean(axis=0)
        centre = on_axis + (plane - on_axis @ outward) / (d @ outward) * d
    radius = float(np.sqrt(len(pixels) * pixel_area * (d @ outward) / np.pi))  # the area across the axis
    depth = plane - points @ outward
    rel = points - centre
    off_axis = np.linalg.norm(rel - np.outer(rel @ d, d), axis=1)
    reach = max(2 * step, END_DEPTH * radius)
    near = np.flatnonzero((depth >= -0.5 * step) & (depth <= reach) & (off_axis >= 0.5 * radius) &
                          (off_axis <= 1.5 * radius + step))
    if len(near) >= 8:
        radius = float(off_axis[near].mean())
    rim = near[depth[near] <= step]
    return OpenEnd(centre, d, radius, float(np.pi * radius ** 2), rim.astype(np.int64))


def image_boundary_field(volume: Volume, seeds, *, seeds_in: str = "physical", lower: float | None = None,
                         upper: float | None = None, radius_mm: float = 5.0, mask=None, sigma_mm: float | None = None,
                         threshold: float | None = None, progress: ProgressArg = None) -> BoundaryField:
    """The boundary field of the vessel grown from ``seeds`` in ``volume`` (see the module
    documentation). ``seeds``: a point (3,) or points (n, 3) in mm (``seeds_in="physical"``) or
    voxel indices (``"voxel"``), the first the root; ``lower``/``upper``/``radius_mm``: the
    segmentation's thresholds (estimated in a ball of ``radius_mm`` around the seeds when both are
    None), or ``mask``: a segmentation of your own (a Volume or array [k, j, i], non-zero = vessel;
    its components holding a seed are used); ``sigma_mm``, ``threshold``: boundary_points'."""
    from scipy import ndimage

    if not isinstance(volume, Volume):
        raise InputError(f"volume must be a meshloom.image.Volume, got {type(volume).__name__}")
    seconds, started = {}, time.perf_counter()
    ijk = _check_seeds(volume, seeds, seeds_in)
    if mask is None:
        inside, thresholds = _segment(volume, ijk, lower, upper, radius_mm, progress)
    else:
        inside, thresholds = _given_mask(volume, mask, ijk), None
    spacing = np.asarray(volume.spacing)
    sigma = float(max(volume.spacing)) if sigma_mm is None else positive_number(sigma_mm, "sigma_mm (mm)")
    margin = np.ceil(4 * sigma / spacing).astype(np.int64) + 2  # the derivative filter's reach, and the band
    lo, hi = _crop_box(inside, margin)
    box = tuple(slice(int(lo[a]), int(hi[a])) for a in (2, 1, 0))
    _check_size(inside[box], thresholds)
    seconds["segmentation"] = time.perf_counter() - started

    started = time.perf_counter()
    crop = Volume(np.asarray(volume.data)[box], volume.spacing, volume.index_to_physical(lo.astype(float)),
                  volume.direction)
    gradient = image_gradient(crop, sigma)
    if threshold is None:  # the band below keeps noise and clutter away: fainter walls may count
        threshold = WALL_THRESHOLD_FRACTION * default_threshold(*gradient)
    found = boundary_points(crop, sigma, threshold, correct_curvature=False, gradient=gradient, progress=progress)
    seconds["boundary_points"] = time.perf_counter() - started

    started = time.perf_counter()
    vessel = inside[box]
    cube = np.ones((3, 3, 3), bool)
    band = ndimage.binary_dilation(vessel, cube) & ndimage.binary_dilation(~vessel, cube)
    index = crop.physical_to_index(found.points)
    voxel = np.rint(index).astype(np.int64)
    within = np.all((voxel >= 0) & (voxel < np.asarray(crop.size)), axis=1)
    keep = np.flatnonzero(within)
    keep = keep[band[voxel[keep, 2], voxel[keep, 1], voxel[keep, 0]]]
    wall = sum(int(np.count_nonzero(np.diff(vessel, axis=a))) for a in range(3))  # voxel faces of its surface
    if len(keep) < MIN_EDGE_COVERAGE * wall:
        grown = "the mask given" if thresholds is None else "the region grown from the seed"
        raise InputError(f"no vessel at the seed: the wall of {grown} shows almost no edge in the image "
                         f"({len(keep)} boundary points on the {wall} voxel faces of its surface, "
                         f"{100 * len(keep) / max(wall, 1):.1f} %, a vessel has {100 * MIN_EDGE_COVERAGE:.0f} % or "
                         "more): it is background or noise; put the seed inside the vessel"
                         + ("" if thresholds is None else " or give lower/upper"))
    points, normals, corrected = found.points[keep], found.normals[keep], curvature_corrected(found)[keep]
    field = vessel.astype(np.float32)
    reach = float(spacing.max())
    ahead = _interpolate(field, crop.physical_to_index(points + reach * normals))
    behind = _interpolate(field, crop.physical_to_index(points - reach * normals))
    bright = bool(np.count_nonzero(behind > ahead) >= np.count_nonzero(ahead > behind))
    inward = -normals if bright else normals
    towards = (behind > ahead) if bright else (ahead > behind)
    points, inward = points[towards], inward[towards]
    if len(points) == 0:
        raise InputError("no boundary point's gradient points across the segmented vessel's wall")
    # The peaks of thin vessels crowd towards one blur from the axis, whatever their width; the
    # corrected points keep the widths apart (THIN_RADIUS was measured on them).
    _check_thickness(crop, vessel, corrected[towards])
    blur = float(np.median(found.width[keep]))
    ends, skipped = _image_ends(volume, inside, points)
    for end in ends:  # their radii are peak radii too: the vessel's, as the centerlines' are
        end.radius = float(cylinder_radius_from_peak(end.radius, blur))
        end.area = float(np.pi * end.radius ** 2)
    seconds["field"] = time.perf_counter() - started
    root = volume.index_to_physical(ijk[0].astype(float))
    if seeds_in == "physical":
        root = np.asarray(seeds, dtype=np.float64).reshape(-1, 3)[0].copy()
    info = {"thresholds": None if thresholds is None else [float(v) if np.isfinite(v) else None for v in thresholds],
            "bright_vessel": bright, "mask_voxels": int(np.count_nonzero(inside)), "image_points": len(found),
            "band_points": len(keep), "dropped_pointing_out": int(len(keep) - len(points)),
            "gradient_threshold": float(threshold), "blur_mm": blur, "filter_sigma_mm": sigma,
            "background": float(np.median(np.asarray(volume.data)[::4, ::4, ::4])),
            "border_contacts_skipped": len(skipped), "border_contacts_skipped_first": skipped[:5],
            "seconds": seconds}
    return BoundaryField(points, inward, root, ends, "image", volume.with_data(inside.astype(np.uint8)), info, volume)


# ----------------------------------------------------------------------------------- from a surface

def _largest_piece(surface: TriangleSurface) -> tuple[TriangleSurface, int]:
    """(the connected piece of largest area, how many smaller pieces were left out)."""
    component = surface.components()
    count = int(component.max()) + 1
    if count == 1:
        return surface, 0
    a, b, c = (surface.points[surface.triangles[:, k]] for k in range(3))
    area = np.bincount(component, np.linalg.norm(np.cross(b - a, c - a), axis=1), minlength=count)
    used, triangles = np.unique(surface.triangles[component == np.argmax(area)], return_inverse=True)
    return TriangleSurface(surface.points[used], triangles.reshape(-1, 3)), count - 1


def surface_boundary_field(surface: TriangleSurface, *, spacing_mm: float | None = None, units: str = "mm",
                           intersections: bool = True, seed: int = 0) -> BoundaryField:
    """The boundary field of a vessel ``surface`` (see the module documentation): its vertices
    with inward normals (of the wall only, patch 0, when the surface has patch ids: its caps are
    taken off and become open ends), or, with ``spacing_mm``, about one point per ``spacing_mm`` square spread
    evenly (the rim vertices of the open ends always kept); ``units`` the unit of its coordinates
    ("mm", "cm", "m", "um": scaled to mm); ``intersections`` False skips the self-intersection
    test; ``seed`` the resampling's random seed."""
    require_surface(surface)
    if units not in UNITS:
        raise InputError(f"unknown units {units!r} (one of {', '.join(UNITS)})")
    seconds, started = {}, time.perf_counter()
    wall = surface.triangles if surface.patch is None else surface.triangles[surface.patch == 0]
    caps = len(surface.triangles) - len(wall)  # a capped surface: its caps are the open ends
    used, triangles = np.unique(wall, return_inverse=True)  # drop vertices of no triangle
    points = surface.points[used] * UNITS[units] if len(used) else surface.points[:0]
    clean = TriangleSurface(points, triangles.reshape(-1, 3))
    check_surface(clean, intersections=intersections)
    seconds["checks"] = time.perf_counter() - started

    started = time.perf_counter()
    oriented = orient_outward(clean)
    shape, dropped = _largest_piece(oriented.surface)
    loops = boundary_loops(shape)
    ends = open_ends(shape, loops)
    inward = -shape.vertex_normals()
    if spacing_mm is None:
        out_points, out_inward = shape.points, inward
    else:
        samples = sample_evenly(shape, spacing_mm, seed)
        sampled = samples.interpolate(shape, inward)
        sampled /= np.maximum(np.linalg.norm(sampled, axis=1, keepdims=True), 1e-300)
        rims = np.concatenate([e.rim for e in ends]) if ends else np.zeros(0, np.int64)
        out_points = np.vstack([shape.points[rims], samples.points])
        out_inward = np.vstack([inward[rims], sampled])
        start = 0
        for end in ends:
            end.rim = np.arange(start, start + len(end.rim), dtype=np.int64)
            start += len(end.rim)
    seconds["field"] = time.perf_counter() - started
    root = ends[0].centre.copy() if ends else None
    info = {"units": units, "vertices": len(shape.points), "triangles": len(shape.triangles),
            "components": oriented.components, "components_dropped": dropped, "triangles_flipped": oriented.flipped,
            "cap_triangles_removed": caps,
            "closed": not ends, "spacing_mm": spacing_mm, "seconds": seconds}
    return BoundaryField(np.ascontiguousarray(out_points), np.ascontiguousarray(out_inward), root, ends, "surface",
                         None, info)


def boundary_field(source, seeds=None, **options) -> BoundaryField:
    """image_boundary_field(source, seeds, **options) for a Volume, surface_boundary_field(source,
    **options) for a TriangleSurface (which takes no seeds: its largest open end is the root)."""
    if isinstance(source, Volume):
        if seeds is None:
            raise InputError("an image needs a seed point inside the vessel")
        return image_boundary_field(source, seeds, **options)
    if isinstance(source, TriangleSurface):
        if seeds is not None:
            raise InputError("a surface takes no seed: its largest open end is the root")
        return surface_boundary_field(source, **options)
    raise InputError(f"expected a meshloom.image.Volume or a meshloom.surface.TriangleSurface, got "
                     f"{type(source).__name__}")
