"""Cases for 3-D elliptic wall control (``elliptic_3d(..., walls=...)``): initial grids whose lines
leave a wall far from its normal, and a before/after measure of the wall's first cells.

- ``twisted_shell``: a patch |x|, |y| <= z of the spherical shell 1 <= r <= 3 (an equal-angle
  cube-sphere face), radii clustered to the inner sphere, the directions sheared and twisted about
  the patch axis by an amount that vanishes on both spheres: lines leave r = 1 ~50 degrees off
  its normal. Wall: ``kmin``.
- ``sheared_annulus``: the cylindrical annulus 1 <= r <= 3, 0 <= z <= 1 (i around, periodic; j out,
  clustered to r = 1; k up), its radial lines swept around by a shear that vanishes on both
  cylinders. Wall: ``jmin``; ``periodic=(True, False, False)``.
- ``perturbed_bump``: a grid marched by ``hyperbolic_3d`` off a bumped plate (orthogonal at the
  wall by construction), its lines then leaned by a shear proportional to the distance from the
  wall (~45 degrees at the top of the bump). Wall: ``kmin``.

Cases for sliding faces (``elliptic_3d(..., sliding=...)``), in ``SLIDING_CASES``:

- ``sheared_box``: the unit cube, its interior sheared along y by an amount that vanishes on every
  face, so all faces stay planar while the i-lines meet x = 0 and x = 1 up to atan(shear) off normal.
- ``sheared_sector``: a quarter of the annulus 1 <= r <= 3, 0 <= z <= 1 (not periodic), its points
  swept around by a shear that vanishes on all six faces (the radial planes, both cylinders, both
  ends), so the i-lines leave the radial planes i = 0 and i = ni - 1 obliquely. Wall: ``jmin``.
- the sheared annulus with ``jmax`` (the cylinder r = 3) sliding: a curved sliding face.
- the perturbed bump with its four side faces sliding.

``first_cells`` measures what wall control holds: per interior point of a wall face, the angle of
its first cell's edge off the face's discrete normal and the first-cell height along it.
``line_turns`` measures kinks: per point the largest turn of a grid line through it (how far
``wall_control="hold"`` smooths the field beyond its held layers).
``SECTIONS`` and ``SLIDING_SECTIONS`` name, per case, the section through its wall-normal lines
that meshloom.pipeline.case_figures draws before and after the solves.
"""
from __future__ import annotations

import math

import numpy as np

from .._core import InputError
from ..structured.hyperbolic import layer_distances
from ..structured.hyperbolic_3d import hyperbolic_3d
from ..structured.stretching import tanh_one_sided

__all__ = ["twisted_shell", "sheared_annulus", "perturbed_bump", "first_cells", "solved_points", "line_turns",
           "CASES", "SECTIONS", "sheared_box", "sheared_sector", "SLIDING_CASES", "SLIDING_SECTIONS"]


def twisted_shell(n: int = 17, nk: int = 17, first_cell: float = 0.02, twist: float = 0.6,
                  shear: float = 0.3) -> np.ndarray:
    """(n, n, nk, 3) points of the twisted spherical-shell patch; its first radial spacing is
    ``first_cell``."""
    a = np.linspace(-1, 1, n)
    s = tanh_one_sided(nk, first_cell / 2)  # r = 1 + 2 s
    A, B, S = np.meshgrid(a, a, s, indexing="ij")
    h = 4 * S * (1 - S)  # zero on both spheres
    x, y = np.tan(np.pi / 4 * (A + shear * h * (1 - A * A))), np.tan(np.pi / 4 * B)
    t = twist * h
    x, y = x * np.cos(t) - y * np.sin(t), x * np.sin(t) + y * np.cos(t)
    d = np.stack([x, y, np.ones_like(x)], axis=-1)
    return (1 + 2 * S)[..., None] * d / np.linalg.norm(d, axis=-1, keepdims=True)


def sheared_annulus(ni: int = 33, nj: int = 17, nk: int = 9, first_cell: float = 0.02,
                    shear: float = 0.4, first_z: float = 0.0) -> np.ndarray:
    """(ni, nj, nk, 3) points of the sheared annulus, clockwise in i so that the block is
    right-handed; the first and last i-planes are the same points (its periodic cut). z is uniform,
    or clustered to z = 0 with a first spacing ``first_z`` if that is > 0."""
    if not (math.isfinite(first_z) and 0 <= first_z < 1):
        raise InputError(f"first_z must be in [0, 1) (0: uniform in z), got {first_z!r}")
    z = tanh_one_sided(nk, first_z) if first_z > 0 else np.linspace(0, 1, nk)
    u, s = np.linspace(0, 1, ni), tanh_one_sided(nj, first_cell / 2)
    U, S, Z = np.meshgrid(u, s, z, indexing="ij")
    T = -2 * np.pi * U + shear * 4 * S * (1 - S) * (1 + 0.5 * np.sin(np.pi * Z))
    R = 1 + 2 * S
    p = np.stack([R * np.cos(T), R * np.sin(T), Z], axis=-1)
    p[-1] = p[0]
    return p


def perturbed_bump(n: int = 21, nk: int = 21, first_cell: float = 4e-3, shear: float = 1.0) -> np.ndarray:
    """(n, n, nk, 3) points marched 0.5 off the plate z = 0.15 exp(-|(x, y) - 0.5|^2 / 0.03) on the unit
    square (edges held on their symmetry planes), then leaned along (1, 0.5, 0) by ``shear`` times
    the distance from the wall, fading to zero at the outer face and at the side faces."""
    a = np.linspace(0, 1, n)
    X, Y = np.meshgrid(a, a, indexing="ij")
    surface = np.stack([X, Y, 0.15 * np.exp(-((X - 0.5) ** 2 + (Y - 0.5) ** 2) / 0.03)], axis=-1)
    edges = {"i_min": "constant-x", "i_max": "constant-x", "j_min": "constant-y", "j_max": "constant-y"}
    p = hyperbolic_3d(surface, layer_distances(nk, first_cell, 0.5), edges=edges).points.copy()
    distance = np.linalg.norm(p - p[:, :, :1], axis=-1)
    lean = shear * (np.sin(np.pi * X) * np.sin(np.pi * Y))[..., None] * (1 - np.linspace(0, 1, nk)) * distance
    p[..., 0] += lean
    p[..., 1] += 0.5 * lean
    return p


_FACES = {"imin": (0, 0), "imax": (0, -1), "jmin": (1, 0), "jmax": (1, -1), "kmin": (2, 0), "kmax": (2, -1)}


def first_cells(points, face: str = "kmin", periodic=(False, False, False)) -> dict:
    """Angles (degrees) of the first cells' edges off the discrete normal of wall ``face`` and their
    heights along it, at the face's interior points (all around a periodic direction): a dict of
    ``angle_deg`` and ``height``, 2-D arrays over the face."""
    p = np.asarray(points, float)
    d, index = _FACES[face]
    step = 1 if index == 0 else -2
    wall, first = np.take(p, index, axis=d), np.take(p, step, axis=d)
    tangents = []
    for axis, e in enumerate(a for a in range(3) if a != d):
        if periodic[e]:
            core = wall[(slice(None),) * axis + (slice(0, -1),)]
            t = np.roll(core, -1, axis=axis) - np.roll(core, 1, axis=axis)
            t = np.concatenate([t, t[(slice(None),) * axis + (slice(0, 1),)]], axis=axis)
        else:
            t = np.zeros_like(wall)
            inner = (slice(None),) * axis + (slice(1, -1),)
            t[inner] = (np.roll(wall, -1, axis=axis) - np.roll(wall, 1, axis=axis))[inner]
        tangents.append(t)
    normal = np.cross(tangents[0], tangents[1])
    edge = first - wall
    keep = tuple(slice(0, -1) if periodic[e] else slice(1, -1) for e in range(3) if e != d)
    normal, edge = normal[keep], edge[keep]
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True) * np.sign((normal * edge).sum(-1, keepdims=True))
    height = (normal * edge).sum(-1)
    angle = np.degrees(np.arccos(np.clip(height / np.linalg.norm(edge, axis=-1), -1, 1)))
    return {"angle_deg": angle, "height": height}


def solved_points(shape, face: str, layers: int = 1, periodic=(False, False, False)) -> np.ndarray:
    """(ni, nj, nk) bool mask of the points a solve with ``face`` held ``layers`` deep moves: off
    the boundary faces (a periodic cut's copy left out) and beyond the held layers."""
    axis, side = _FACES[face]
    mask = np.zeros(tuple(shape[:3]), bool)
    keep = [slice(0, -1) if periodic[a] else slice(1, -1) for a in range(3)]
    keep[axis] = slice(layers + 1, -1) if side == 0 else slice(1, -(layers + 1))
    mask[tuple(keep)] = True
    return mask


def line_turns(points, periodic=(False, False, False)) -> np.ndarray:
    """(ni, nj, nk) float64: per point the largest angle (degrees) between the two edges of a grid
    line through it, over the three index directions. A line's end points have no turn along it
    (0 there); along a periodic direction (planes 0 and n - 1 the same points) the cut is a point of
    the line like any other."""
    p = np.asarray(points, float)
    turns = np.zeros(p.shape[:3])
    for axis in range(3):
        if periodic[axis]:
            core = np.take(p, range(p.shape[axis] - 1), axis=axis)
            before, after = np.roll(core, 1, axis=axis), np.roll(core, -1, axis=axis)
        else:
            core = np.take(p, range(1, p.shape[axis] - 1), axis=axis)
            before = np.take(p, range(p.shape[axis] - 2), axis=axis)
            after = np.take(p, range(2, p.shape[axis]), axis=axis)
        a, b = core - before, after - core
        cosine = (a * b).sum(-1) / (np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1))
        angle = np.degrees(np.arccos(np.clip(cosine, -1, 1)))
        if periodic[axis]:
            angle = np.concatenate([angle, np.take(angle, [0], axis=axis)], axis=axis)
        else:
            end = np.zeros_like(np.take(angle, [0], axis=axis))
            angle = np.concatenate([end, angle, end], axis=axis)
        turns = np.maximum(turns, angle)
    return turns


# name: (initial grid builder, wall face, periodic flags, requested first cell)
CASES = {
    "twisted-shell": (twisted_shell, "kmin", (False, False, False), 0.025),
    "sheared-annulus": (sheared_annulus, "jmin", (True, False, False), 0.03),
    "perturbed-bump": (perturbed_bump, "kmin", (False, False, False), 5e-3),
}


# name: (section through the wall-normal lines as (grid -> (rows, cols, 3) points), projected axes)
SECTIONS = {
    "twisted-shell": (lambda p: p[:, p.shape[1] // 2], (0, 2)),
    "sheared-annulus": (lambda p: p[: (p.shape[0] - 1) // 4 + 1, :, p.shape[2] // 2], (0, 1)),
    "perturbed-bump": (lambda p: p[:, p.shape[1] // 2], (0, 2)),
}


def sheared_box(n: int = 13, shear: float = 0.8) -> np.ndarray:
    """(n, n, n, 3) points of the unit cube with y moved by shear x (1 - x) 16 y (1 - y) z (1 - z):
    every face stays planar, the i-lines leave x = 0 and x = 1 up to atan(shear) off normal."""
    a = np.linspace(0, 1, n)
    X, Y, Z = np.meshgrid(a, a, a, indexing="ij")
    return np.stack([X, Y + shear * X * (1 - X) * 16 * Y * (1 - Y) * Z * (1 - Z), Z], axis=-1)


def sheared_sector(ni: int = 17, nj: int = 17, nk: int = 9, first_cell: float = 0.02, shear: float = 0.15,
                   angle: float = np.pi / 2) -> np.ndarray:
    """(ni, nj, nk, 3) points of the annulus sector 1 <= r <= 3, -angle <= theta <= 0, 0 <= z <= 1
    (clockwise in i: right-handed), radii clustered to r = 1; the angles are swept by a shear that
    vanishes on every face, so the radial planes i = 0, ni - 1 are met obliquely."""
    u, s, z = np.linspace(0, 1, ni), tanh_one_sided(nj, first_cell / 2), np.linspace(0, 1, nk)
    U, S, Z = np.meshgrid(u, s, z, indexing="ij")
    T = -angle * U + shear * 16 * S * (1 - S) * U * (1 - U) * (1 + 0.5 * np.sin(np.pi * Z))
    R = 1 + 2 * S
    return np.stack([R * np.cos(T), R * np.sin(T), Z], axis=-1)


# name: (initial grid builder, walls, sliding faces, periodic flags, requested first cell)
SLIDING_CASES = {
    "sheared-box": (sheared_box, (), ("imin", "imax"), (False, False, False), 0.0),
    "sheared-sector": (sheared_sector, ("jmin",), ("imin", "imax"), (False, False, False), 0.03),
    "annulus-outer": (sheared_annulus, ("jmin",), ("jmax",), (True, False, False), 0.03),
    "perturbed-bump": (perturbed_bump, ("kmin",), ("imin", "imax", "jmin", "jmax"), (False, False, False), 5e-3),
}


# name: (section through lines that meet a sliding face as (grid -> (rows, cols, 3) points), projected axes)
SLIDING_SECTIONS = {
    "sheared-box": (lambda p: p[:, :, p.shape[2] // 2], (0, 1)),
    "sheared-sector": (lambda p: p[:, :, p.shape[2] // 2], (0, 1)),
    "annulus-outer": (lambda p: p[: (p.shape[0] - 1) // 4 + 1, :, p.shape[2] // 2], (0, 1)),
    "perturbed-bump": (lambda p: p[:, p.shape[1] // 2], (0, 2)),
}


