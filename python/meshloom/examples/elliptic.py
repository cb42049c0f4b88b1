"""The exercise domains of lecture 3.4 (cube, cylinder, sphere, 2-D and 3-D annulus), each built by
TFI from its boundary points and then smoothed by the elliptic solver.

Each function returns the smoothed StructuredGrid (``smooth=False`` returns the TFI grid it starts
from). Topologies and their singular points:

- cube: one block, boundary points clustered (tanh) and skewed differently on each face.
- cylinder: one block whose four i/j side faces are mapped onto the cylinder wall by equal angles
  (no axis singularity, no cut). Its four block edges run along the wall, where two cell faces meet
  at about 180 degrees: those cells are flat-angled but not folded.
- sphere: the ball r <= 1 as one block, the cube mapped so that its six faces lie on the sphere.
  The eight block corners lie on the sphere, where three cells meet at about 120 degrees each (the
  map's Jacobian vanishes there: the corner cells are slivers), and the twelve block edges are
  flat-angled like the cylinder's. A pole-and-longitude block would collapse whole cell edges on
  the axis instead, which the solver refuses as degenerate.
- 2-D annulus: the O-grid of ``examples.annulus`` with its branch cut periodic, plain Winslow by
  ``elliptic`` (2-D): radial lines at the harmonic r = a (b/a)^s distribution.
- 3-D annulus: a cylindrical annulus (a <= r <= b, 0 <= z <= h) with a periodic cut in theta, plain
  Winslow in 3-D, so the same log distribution in r. (A spherical shell needs six cubed-sphere blocks
  or a block with poles; a single block is the cylindrical one.)
"""
from __future__ import annotations

import numpy as np

from ..structured.elliptic import elliptic
from ..structured.elliptic_3d import elliptic_3d
from ..structured.grid import StructuredGrid
from ..structured.stretching import tanh_one_sided, uniform
from ..structured.tfi import block_faces, grid_sides, tfi, tfi3d
from .tfi import annulus

__all__ = ["elliptic_cube", "elliptic_cylinder", "elliptic_sphere", "elliptic_annulus_2d", "elliptic_annulus_3d",
           "ALL"]


def _from_faces(points: np.ndarray, name: str) -> StructuredGrid:
    """The TFI grid of the six faces of ``points`` (its interior is ignored)."""
    return tfi3d(**block_faces(points), parametrization="uniform", name=name)


def _finish(initial: StructuredGrid, smooth: bool, **options) -> StructuredGrid:
    if not smooth:
        return initial
    result = elliptic_3d(initial, **options)
    return StructuredGrid(result.grid.points, name=initial.name)


def elliptic_cube(n: int = 25, first_spacing: float = 0.01, skew: float = 0.25, smooth: bool = True) -> StructuredGrid:
    """The unit cube, its boundary points clustered toward x = 0, y = 0 and z = 0 (first spacing
    ``first_spacing``) and sheared along the faces by ``skew``; interior control keeps the clustering
    while the elliptic solve smooths the TFI interior."""
    c = tanh_one_sided(n, first_spacing)
    U, V, W = np.meshgrid(c, c, c, indexing="ij")
    x = U + skew * np.sin(np.pi * U) * (V - 0.5)
    y = V + skew * np.sin(np.pi * V) * (W - 0.5)
    z = W + skew * np.sin(np.pi * W) * (U - 0.5)
    return _finish(_from_faces(np.stack([x, y, z], axis=-1), "elliptic-cube"), smooth)


def _square_to_circle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Equal-angle map of the boundary of [-1, 1]^2 (where |a| or |b| is 1) onto the unit circle;
    interior points come out too but are not used."""
    p = np.stack([np.tan(np.pi / 4 * a), np.tan(np.pi / 4 * b)], axis=-1)
    return p / np.linalg.norm(p, axis=-1, keepdims=True).clip(1e-300)


def elliptic_cylinder(n: int = 21, nk: int = 21, radius: float = 1.0, height: float = 2.0,
                      smooth: bool = True) -> StructuredGrid:
    """The cylinder r <= ``radius``, 0 <= z <= ``height`` as one block: the side faces on the wall by
    equal angles, the end disks by 2-D TFI (kept, being boundary), the interior by 3-D TFI and then
    plain Winslow, which rounds the TFI disk's straight diagonals inside."""
    a = 2 * uniform(n) - 1
    A, B = np.meshgrid(a, a, indexing="ij")
    ring = radius * _square_to_circle(A, B)
    disk = tfi(**grid_sides(ring), parametrization="uniform").points
    z = height * uniform(nk)
    points = np.concatenate([np.repeat(disk[:, :, None, :], nk, axis=2),
                             np.broadcast_to(z[None, None, :, None], (n, n, nk, 1))], axis=-1)
    return _finish(_from_faces(points, "elliptic-cylinder"), smooth, control="none")


def elliptic_sphere(n: int = 21, radius: float = 1.0, smooth: bool = True) -> StructuredGrid:
    """The ball r <= ``radius`` as one block: the cube [-1, 1]^3 mapped by
    x' = x sqrt(1 - y^2/2 - z^2/2 + y^2 z^2/3) (and cyclically), which puts the six faces on the
    sphere; the faces are kept and plain Winslow smooths the interior. The map's Jacobian vanishes
    at the eight block corners, so the corner cells are slivers; beyond about n = 31 their corner
    Jacobians, fixed by boundary points alone, turn negative and the grid is refused as folded."""
    a = 2 * uniform(n) - 1
    x, y, z = np.meshgrid(a, a, a, indexing="ij")
    p = np.stack([x * np.sqrt(1 - y * y / 2 - z * z / 2 + y * y * z * z / 3),
                  y * np.sqrt(1 - z * z / 2 - x * x / 2 + z * z * x * x / 3),
                  z * np.sqrt(1 - x * x / 2 - y * y / 2 + x * x * y * y / 3)], axis=-1)
    return _finish(_from_faces(radius * p, "elliptic-sphere"), smooth, control="none")


def elliptic_annulus_2d(ni: int = 65, nj: int = 21, r_inner: float = 1.0, r_outer: float = 3.0,
                        smooth: bool = True) -> StructuredGrid:
    """The 2-D annulus O-grid with its branch cut solved as a periodic condition (lecture 3.4:
    smooth lines across the cut) by plain Winslow: radial spacing r = a (b/a)^s."""
    initial = annulus(ni, nj, r_inner, r_outer)
    if not smooth:
        return initial
    result = elliptic(initial, periodic_i=True, wall_control=False, interior_control=False)
    return StructuredGrid(result.grid.points, name="elliptic-annulus-2d")


def elliptic_annulus_3d(ni: int = 49, nj: int = 17, nk: int = 9, r_inner: float = 1.0, r_outer: float = 3.0,
                        height: float = 1.0, smooth: bool = True) -> StructuredGrid:
    """The cylindrical annulus r_inner <= r <= r_outer, 0 <= z <= ``height``: i around (periodic
    cut at theta = 0, clockwise so that the block is right-handed), j outward, k up. The end faces
    carry the harmonic radial distribution r = a (b/a)^s, the interior starts from the algebraic
    (linear in r) grid, and plain Winslow brings it to the log distribution everywhere, its radial
    lines smooth across the cut."""
    theta = -2 * np.pi * uniform(ni)
    s = uniform(nj)
    z = height * uniform(nk)
    T, S, Z = np.meshgrid(theta, s, z, indexing="ij")
    R = r_inner + (r_outer - r_inner) * S
    ends = r_inner * (r_outer / r_inner) ** S[:, :, [0, -1]]
    R[:, :, [0, -1]] = ends
    points = np.stack([R * np.cos(T), R * np.sin(T), Z], axis=-1)
    points[-1] = points[0]  # the cut: exactly the same points
    initial = StructuredGrid(points, name="elliptic-annulus-3d")
    return _finish(initial, smooth, periodic=(True, False, False), control="none")


ALL = {
    "elliptic-cube": elliptic_cube,
    "elliptic-cylinder": elliptic_cylinder,
    "elliptic-sphere": elliptic_sphere,
    "elliptic-annulus-2d": elliptic_annulus_2d,
    "elliptic-annulus-3d": elliptic_annulus_3d,
}
