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
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._arrays import real_array
from .._core import InputError
from .._core import centerline as _centerline
from ..progress import ProgressArg, progress_callback
from .tree import CenterlineTree

__all__ = ["extract_from_points", "face_singularity", "FaceSingularity", "OPTIONS"]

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
