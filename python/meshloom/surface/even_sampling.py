"""Points spread evenly over a triangle surface, about one per ``spacing`` x ``spacing`` of area.

    sample_evenly(surface, spacing_mm, seed=0) -> SurfaceSamples(points, triangle, barycentric)

OVERSAMPLING x (area / spacing^2) candidates are drawn uniformly by area (triangles chosen in
proportion to their area, uniform barycentric coordinates), then thinned on a grid of cubes of side
CUBE x ``spacing``: each cube keeps the candidate nearest its centre (a surface passes through
about 1.5 cubes of side h per h^2 of its area, so CUBE = sqrt(1.5) leaves one point per
spacing^2). The result does not depend on how the surface is triangulated (a Marching Tetrahedra
surface crowds its vertices near voxel corners), and the same seed gives the same points.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._arrays import positive_number
from .._core import InputError
from .triangle_surface import TriangleSurface, require_surface

__all__ = ["SurfaceSamples", "sample_evenly", "OVERSAMPLING", "CUBE", "MAX_SAMPLES"]

OVERSAMPLING = 8
CUBE = 1.5 ** 0.5
MAX_SAMPLES = 20_000_000  # candidates; a spacing that asks for more is refused


@dataclass
class SurfaceSamples:
    """``points`` (n, 3) mm on the surface, ``triangle`` (n,) int64 the triangle each lies in and
    ``barycentric`` (n, 3) its weights for that triangle's corners."""

    points: np.ndarray
    triangle: np.ndarray
    barycentric: np.ndarray

    def interpolate(self, surface: TriangleSurface, values: np.ndarray) -> np.ndarray:
        """Per-vertex ``values`` (N, ...) interpolated linearly to the samples."""
        corners = np.asarray(values)[surface.triangles[self.triangle]]  # (n, 3, ...)
        weights = self.barycentric.reshape(self.barycentric.shape + (1,) * (corners.ndim - 2))
        return (corners * weights).sum(axis=1)


def sample_evenly(surface: TriangleSurface, spacing_mm: float, seed: int = 0) -> SurfaceSamples:
    """About one point per ``spacing_mm`` square of the surface (see the module documentation)."""
    require_surface(surface)
    spacing = positive_number(spacing_mm, "spacing_mm (mm)")
    tri = surface.triangles
    if len(tri) == 0:
        raise InputError("the surface has no triangles to sample")
    a, b, c = (surface.points[tri[:, k]] for k in range(3))
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    total = float(area.sum())
    count = int(np.ceil(OVERSAMPLING * total / spacing ** 2))
    if count > MAX_SAMPLES:
        raise InputError(f"a spacing of {spacing:g} mm over {total:.4g} mm^2 asks for {count:,} candidate points "
                         f"(at most {MAX_SAMPLES:,}): choose a larger spacing")
    rng = np.random.default_rng(seed)
    triangle = rng.choice(len(tri), size=count, p=area / total)
    r1, r2 = np.sqrt(rng.random(count)), rng.random(count)
    bary = np.stack([1 - r1, r1 * (1 - r2), r1 * r2], axis=1)
    points = bary[:, :1] * a[triangle] + bary[:, 1:2] * b[triangle] + bary[:, 2:] * c[triangle]
    side = CUBE * spacing
    cell = np.floor((points - points.min(axis=0)) / side).astype(np.int64)
    offset = points - points.min(axis=0) - (cell + 0.5) * side
    dims = cell.max(axis=0) + 1
    key = cell[:, 0] + dims[0] * (cell[:, 1] + dims[1] * cell[:, 2])
    order = np.lexsort((np.einsum("ij,ij->i", offset, offset), key))  # by cube, nearest the centre first
    first = order[np.concatenate([[True], key[order][1:] != key[order][:-1]])]
    first.sort()
    return SurfaceSamples(points[first], triangle[first].astype(np.int64), bary[first])
