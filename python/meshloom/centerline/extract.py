"""Centerlines, radii and the branch graph from points on a vessel's wall with unit vectors pointing
into it (chapter 7.3.2, after Wischgoll et al.), in C++: meshloom/centerline/extract.hpp.

The points are image boundary points with their gradient directions, or a surface's vertices with
inward normals (meshloom.image.boundary_points gives normals from bright to dark, i.e. *out* of a
bright vessel: negate them). In short:

1. Delaunay tetrahedrization (CGAL); points whose neighbours' vectors disagree with their own are
   left out (the wall test: stray points, noise voxels); a tetrahedron is inside when each corner's
   vector points to the side of its circumcentre.
2. A face of an inside tetrahedron is a cross-section candidate when ``|n . v| <
   cross_section_threshold`` at its three corners; the corner vectors projected onto the face and
   interpolated linearly vanish at one point, a center point when it lies in the face and is an
   attracting node or focus of the face's 2x2 Jacobian (face_singularity), and when the wall points
   of its slice point at it from at least ``min_directions`` of ``sectors`` directions (noise rule).
3. Center points are linked through their tetrahedra; spurs shorter than ``spur_length`` radii go,
   gaps of up to ``gap_distance`` radii within ``gap_angle`` of a line end's direction close, each
   branch point moves to where its branches' axes meet.
4. Each branch is smoothed (local quadratic fit over ``smoothing`` radii, moves of at most
   ``max_shift`` radii) and resampled at ``spacing`` mm; the radius at each point is the mean
   distance, across the line, of the wall points of its slice that point at it.
5. The tree is rooted at the end nearest ``root``, or else at the thickest end.

``extract(volume_or_surface, ...)`` runs the whole of chapter 7.3 up to here: the wall points, their
inward vectors, the root and the open ends from an image with a seed or from a surface
(boundary_field), then this extraction, and joins each open end (an inlet or outlet of a surface,
a cut of the image border) to the tree end that reaches toward it, so that the ends' centres are the
branch ends (``extract_from_field``); an image's radii come from the blur models of
meshloom.centerline.image_radii, and a branch drawn into a saccular aneurysm is removed and the sac
reported (meshloom.centerline.sacs).
"""
from __future__ import annotations

import inspect
from dataclasses import dataclass

import numpy as np

from .._arrays import real_array
from .._core import InputError
from .._core import centerline as _centerline
from ..progress import ProgressArg, progress_callback
from ..surface.triangle_surface import TriangleSurface
from .boundary_field import BoundaryField, boundary_field, image_boundary_field, surface_boundary_field
from .image_radii import image_radii
from .sacs import find_sacs
from .tree import CenterlineTree

__all__ = ["extract", "extract_from_field", "extract_from_points", "face_singularity", "FaceSingularity", "OPTIONS"]

# The options of extract_from_points, passed to C++ by name (None keeps the C++ default): name ->
# meaning, unit and default as meshloom/centerline/extract.hpp has them.
OPTIONS = {
    "cross_section_threshold": "largest |n_face . v| at a face's corners (cosine; 0.3)",
    "min_isotropy": "least 2 det J / |J|^2 of the face field's Jacobian (0.3)",
    "max_vector_angle": "a wall point supports a center point when its vector points at it this closely (degrees; 35)",
    "sectors": "angular sectors of the noise rule (8)",
    "min_directions": "sectors that must hold a supporting wall point (3)",
    "slice_thickness": "half-thickness of a slice (mm; 0: 0.75 x the median point spacing)",
    "gap_distance": "line ends join lines within this many local radii (3)",
    "gap_angle": "... within this angle of the end's direction (degrees; 45)",
    "spur_length": "shorter spurs go, closer branch points merge (local radii; 1.5)",
    "smoothing": "width of the smoothing kernel along the line (local radii; 0.5; 0: none)",
    "max_shift": "largest move of a point by the smoothing (local radii; 0.25)",
    "spacing": "spacing of the output points (mm; 0: the median point spacing)",
}


def extract_from_points(points, inward, *, root=None, progress: ProgressArg = None, **options) -> CenterlineTree:
    """The centerline tree of the vessel whose wall carries ``points`` (n, 3) mm with unit ``inward``
    vectors (n, 3). ``root``: 3 coordinates (mm) of the tree's start (a seed), or None for the
    thickest end. ``options``: any of OPTIONS (see the module documentation). ``progress``: None (a
    bar for large inputs on a terminal), True, False or a callable (fraction, stage).

    ``tree.info`` holds ``diagnostics`` (counts per stage: tetrahedra kept, candidate faces, center
    points, gaps closed, spurs removed, ...), ``seconds`` per stage and the ``options`` given.
    InputError for malformed input (shapes, NaN, fewer than 20 points, vectors not of unit length,
    an unknown option, a root far outside the points); MeshingError when no centerline is found."""
    p = real_array(points, "points", ndim=2, last=(3,))
    v = real_array(inward, "inward vectors", ndim=2, last=(3,))
    if len(p) != len(v):
        raise InputError(f"{len(p)} points but {len(v)} inward vectors")
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise InputError(f"unknown option(s) {', '.join(unknown)}; known: {', '.join(OPTIONS)}")
    if root is not None:
        root = real_array(root, "root").reshape(-1)
        if root.size != 3:
            raise InputError(f"root must be 3 coordinates (mm), got {root.size} numbers")
    given = {k: val for k, val in options.items() if val is not None}
    with progress_callback(progress, len(p)) as callback:
        tree, diagnostics = _centerline.extract_centerlines(p, v, root=root, progress=callback, **given)
    seconds = diagnostics.pop("seconds")
    info = {"method": "vector field on a Delaunay tetrahedrization (chapter 7.3.2)", "diagnostics": diagnostics,
            "seconds": seconds, "options": dict(given, root=None if root is None else root.tolist())}
    return CenterlineTree(tree["points"], tree["radius"], tree["branches"], tree["parent"], info=info)


@dataclass(frozen=True)
class FaceSingularity:
    """The zero of a face's linear field: ``type`` 'degenerate' (no isolated zero), 'saddle', 'node',
    'focus' (a spiral) or 'centre'; ``attracting`` (trace < 0: the vectors converge on it);
    ``inside`` the face; ``position`` (3,) mm; ``barycentric`` (3,); ``eigenvalues`` (2,) complex, of
    the 2x2 Jacobian (1/mm); ``isotropy`` 2 det J / |J|^2."""

    type: str
    attracting: bool
    inside: bool
    position: np.ndarray
    barycentric: np.ndarray
    eigenvalues: np.ndarray
    isotropy: float


def face_singularity(corners, vectors) -> FaceSingularity:
    """The zero of the linear field that takes ``vectors`` (3, 3) at a triangle's ``corners`` (3, 3)
    after projecting them onto its plane (step 2 of the method). InputError for a face of zero area."""
    c = real_array(corners, "corners", ndim=2, last=(3,))
    v = real_array(vectors, "vectors", ndim=2, last=(3,))
    f = _centerline.face_singularity(c, v)
    return FaceSingularity(f["type"], bool(f["attracting"]), bool(f["inside"]), np.array(f["position"]),
                           np.array(f["barycentric"]), np.array(f["eigenvalues"], dtype=complex), float(f["isotropy"]))


# The front-ends' keywords (boundary_field), told apart from the extraction's OPTIONS.
FIELD_OPTIONS = (set(inspect.signature(image_boundary_field).parameters)
                 | set(inspect.signature(surface_boundary_field).parameters)) - {"volume", "surface", "seeds", "progress"}
# An open end joins the tree end nearest its centre within this many of its radii.
END_REACH = 3.0


def _join_ends(tree: CenterlineTree, ends) -> tuple[CenterlineTree, list[dict]]:
    """``tree`` with each open end's centre as the end point of the tree end nearest it (within
    END_REACH of the end's radii, on the side the end faces): the centre is appended to a leaf
    branch, or put before the root branch's first point, with the end's radius. Returns the tree and
    a record per open end (joined to which end point, how far; or not joined, and why)."""
    points, radius = list(tree.points), list(tree.radius)
    branches = [list(b) for b in tree.branches]
    ends_of = {int(tree.branches[tree.root][0]): (tree.root, "start")}
    has_daughter = {int(p) for p in tree.parent if p >= 0}
    for b, run in enumerate(tree.branches):
        if b not in has_daughter:
            ends_of.setdefault(int(run[-1]), (b, "end"))
    candidates = np.array(sorted(ends_of), dtype=np.int64)
    used, records = set(), []
    for end in ends:
        gap = np.linalg.norm(tree.points[candidates] - end.centre, axis=1)
        record = {"where": end.where, "centre_mm": end.centre.tolist(), "radius_mm": float(end.radius), "joined": False}
        for k in np.argsort(gap):
            point = int(candidates[k])
            if gap[k] > END_REACH * end.radius:
                record["why"] = f"no tree end within {END_REACH:g} radii ({gap[k]:.3g} mm to the nearest)"
                break
            # The end faces out of the vessel: the tree end must lie behind its plane, not beyond it.
            if point in used or float(np.dot(end.centre - tree.points[point], end.normal)) < -0.5 * end.radius:
                continue
            used.add(point)
            branch, side = ends_of[point]
            points.append(end.centre.astype(np.float64))
            radius.append(float(end.radius))
            new = len(points) - 1
            if side == "end":
                branches[branch].append(new)
            else:
                branches[branch].insert(0, new)
            record.update(joined=True, tree_end=point, gap_mm=float(gap[k]))
            break
        else:
            record.setdefault("why", "every tree end near it is joined to another end")
        records.append(record)
    joined = CenterlineTree(np.array(points), np.array(radius), branches, tree.parent.copy(), info=dict(tree.info))
    return joined, records


def extract_from_field(field: BoundaryField, *, progress: ProgressArg = None, **options) -> CenterlineTree:
    """The centerline tree of a boundary field (meshloom.centerline.boundary_field): extract_from_points
    on its points and inward vectors from its root; an image's radii from the blur models of
    meshloom.centerline.image_radii (``tree.info["radius_model"]``); then each open end's centre joined to the tree
    end that reaches toward it (``tree.info["ends"]`` says which were joined, and why not); last,
    the saccular aneurysms: a branch drawn into a sac removed, each sac reported
    (meshloom.centerline.sacs, ``tree.info["sacs"]``).
    ``tree.info["boundary_field"]`` is the field's report."""
    if not isinstance(field, BoundaryField):
        raise InputError(f"field must be a meshloom.centerline.BoundaryField, got {type(field).__name__}")
    tree = extract_from_points(field.points, field.inward, root=field.root, progress=progress, **options)
    blur = field.info.get("blur_mm")
    if field.source == "image" and blur:
        radius, model = image_radii(tree.points, tree.radius, blur, field.image, field.info.get("filter_sigma_mm"),
                                    field.info.get("background"))
        tree = CenterlineTree(tree.points, radius, tree.branches, tree.parent, info=dict(tree.info, radius_model=model))
    tree, records = _join_ends(tree, field.ends)
    centres = [r["centre_mm"] for r in records if r["joined"]]
    tree, sacs = find_sacs(tree, field.points, centres, blur if field.source == "image" else None)
    tree.info.update(ends=records, boundary_field=field.report(), sacs=sacs)
    return tree


def extract(source, seeds=None, *, progress: ProgressArg = None, **options) -> CenterlineTree:
    """The centerline tree of a vessel from a meshloom.image.Volume (``seeds``: the seed point(s) in
    the vessel, mm, or voxel indices with ``seeds_in="voxel"``) or a meshloom.surface.TriangleSurface
    (closed, or with open ends: its inlets and outlets, the largest the root; no seeds). ``options``:
    the front-end's (image_boundary_field: seeds_in, lower, upper, radius_mm, mask, sigma_mm,
    threshold; surface_boundary_field: spacing_mm, units, intersections) and the extraction's
    (OPTIONS). See extract_from_field."""
    unknown = sorted(set(options) - FIELD_OPTIONS - set(OPTIONS))
    if unknown:
        raise InputError(f"unknown option(s) {', '.join(unknown)}; the front-end takes {', '.join(sorted(FIELD_OPTIONS))}, "
                         f"the extraction {', '.join(OPTIONS)}")
    field_options = {k: v for k, v in options.items() if k in FIELD_OPTIONS}
    if isinstance(source, TriangleSurface):  # the surface's front-end is quick: no progress of its own
        field = boundary_field(source, seeds, **field_options)
    else:
        field = boundary_field(source, seeds, progress=progress, **field_options)
    return extract_from_field(field, progress=progress, **{k: v for k, v in options.items() if k in OPTIONS})
