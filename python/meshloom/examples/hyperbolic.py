"""Lecture-style cases of 3-D hyperbolic marching: a sphere (whole, its poles marched as a singular
axis; as a periodic latitude band; as a cube-sphere face), a projectile-like body of revolution
(sharp tangent-ogive nose, cylinder, rounded base: two poles) and a tapered, swept NACA 0012 wing
marched from a symmetry plane at its root.

Each ``*_surface`` function returns the (ni, nj, 3) surface, oriented so that r_i x r_j points
away from the body; the grid functions march it with ``hyperbolic_3d``.
"""
from __future__ import annotations

import numpy as np

from ..airfoil.section import naca
from ..structured.grid import StructuredGrid
from ..structured.hyperbolic import layer_distances
from ..structured.hyperbolic_3d import hyperbolic_3d

__all__ = ["sphere_surface", "sphere_band_surface", "cube_sphere_face_surface", "ogive_body_surface", "wing_surface",
           "sphere", "sphere_band", "cube_sphere_face", "ogive_body", "wing"]


def sphere_surface(n_lon: int = 64, n_lat: int = 33, radius: float = 1.0) -> np.ndarray:
    """The whole sphere in longitude-latitude order: i = longitude (periodic, not repeated), j =
    latitude from the south pole (j = 0, every point at (0, 0, -radius)) to the north pole."""
    surface = sphere_band_surface(n_lon, n_lat, 90.0, radius)
    surface[:, 0] = (0.0, 0.0, -radius)  # exactly one point: cos(90 deg) is 6e-17, not 0
    surface[:, -1] = (0.0, 0.0, radius)
    return surface


def sphere_band_surface(n_lon: int = 64, n_lat: int = 25, latitude: float = 60.0, radius: float = 1.0) -> np.ndarray:
    """The sphere between latitudes -latitude and +latitude (degrees): i = longitude (periodic,
    the first meridian not repeated), j = latitude south to north (east x north points out)."""
    lon = 2 * np.pi * np.arange(n_lon) / n_lon
    lat = np.radians(np.linspace(-latitude, latitude, n_lat))
    lon, lat = np.meshgrid(lon, lat, indexing="ij")
    return radius * np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)], axis=-1)


def cube_sphere_face_surface(n: int = 25, radius: float = 1.0) -> np.ndarray:
    """The face x > 0 of an equiangular cube sphere: the cube face x = 1 projected onto the sphere,
    with equal angles between grid lines (no poles, no collapsed edges)."""
    a = np.tan(np.linspace(-np.pi / 4, np.pi / 4, n))
    u, v = np.meshgrid(a, a, indexing="ij")
    p = np.stack([np.ones_like(u), u, v], axis=-1)
    return radius * p / np.linalg.norm(p, axis=-1, keepdims=True)


def ogive_body_surface(n_around: int = 48, n_along: int = 81, nose: float = 3.0, length: float = 10.0,
                       radius: float = 0.5) -> np.ndarray:
    """A body of revolution along x: a tangent-ogive nose ``nose`` long (sharp tip at x = 0), a
    cylinder of ``radius`` to x = ``length`` and a hemispherical base; i around the axis
    (periodic, not repeated), j from the nose tip (a pole) to the base's pole, the points clustered
    toward both (cosine spacing in x). r_i x r_j points out of the body."""
    x = (length + radius) * 0.5 * (1 - np.cos(np.pi * np.linspace(0.0, 1.0, n_along)))
    bulge = (radius**2 + nose**2) / (2 * radius)  # the ogive's circular-arc radius
    r = np.where(x < nose, np.sqrt(np.maximum(bulge**2 - (nose - x) ** 2, 0.0)) - (bulge - radius), radius)
    r = np.where(x > length, np.sqrt(np.maximum(radius**2 - (x - length) ** 2, 0.0)), r)
    r[0] = r[-1] = 0.0
    theta = 2 * np.pi * np.arange(n_around) / n_around
    return np.stack([np.broadcast_to(x, (n_around, n_along)), np.outer(np.cos(theta), r),
                     np.outer(np.sin(theta), r)], axis=-1)


def wing_surface(n: int = 121, nj: int = 21, span: float = 2.0, taper: float = 0.5, sweep: float = 10.0,
                 code: str = "0012") -> np.ndarray:
    """A NACA wing of root chord 1 standing on the plane z = 0: i runs around each section
    (counter-clockwise seen from +z, periodic, not repeated), j from the root (z = 0) to the tip
    (z = span); the chord falls linearly to ``taper`` at the tip and the leading edge is swept back
    by ``sweep`` degrees. The trailing edge is blunt (the standard NACA thickness, closed by its
    base): at a sharp one the surface normal turns by ~160 degrees between two points and the first
    layer's coupled step there collapses."""
    foil = naca(code, n=n, sharp_te=False)
    # Selig order (upper TE -> LE -> lower TE) then the base upward: counter-clockwise.
    section = np.vstack([foil.points, foil.base[1:-1]])
    z = np.linspace(0.0, span, nj)
    chord = 1.0 + (taper - 1.0) * z / span
    offset = z * np.tan(np.radians(sweep))
    x = offset[None, :] + chord[None, :] * section[:, 0:1]
    y = chord[None, :] * section[:, 1:2]
    return np.stack([x, y, np.broadcast_to(z, x.shape)], axis=-1)


def sphere(n_lon: int = 64, n_lat: int = 33, nk: int = 33, first_cell: float = 1e-3,
           distance: float = 1.0) -> StructuredGrid:
    """The whole sphere of ``sphere_surface`` marched outward to ``distance``: periodic in i, both
    j edges poles."""
    return hyperbolic_3d(sphere_surface(n_lon, n_lat), layer_distances(nk, first_cell, distance),
                         periodic=(True, False), edges={"j_min": "pole", "j_max": "pole"}, name="sphere")


def ogive_body(n_around: int = 48, n_along: int = 81, nk: int = 41, first_cell: float = 1e-4,
               distance: float = 5.0) -> StructuredGrid:
    """The body of ``ogive_body_surface`` marched outward to ``distance``: periodic around the axis,
    the sharp nose tip and the base's end poles."""
    return hyperbolic_3d(ogive_body_surface(n_around, n_along), layer_distances(nk, first_cell, distance),
                         periodic=(True, False), edges={"j_min": "pole", "j_max": "pole"}, name="ogive-body")


def sphere_band(n_lon: int = 64, n_lat: int = 25, nk: int = 33, first_cell: float = 1e-3,
                distance: float = 1.0) -> StructuredGrid:
    """The latitude band of ``sphere_band_surface`` marched outward to ``distance``: periodic in i,
    free edges in j."""
    return hyperbolic_3d(sphere_band_surface(n_lon, n_lat), layer_distances(nk, first_cell, distance),
                         periodic=(True, False), name="sphere-band")


def cube_sphere_face(n: int = 25, nk: int = 33, first_cell: float = 1e-3, distance: float = 1.0) -> StructuredGrid:
    """One cube-sphere face marched outward, all four edges free."""
    return hyperbolic_3d(cube_sphere_face_surface(n), layer_distances(nk, first_cell, distance),
                         name="cube-sphere-face")


def wing(n: int = 121, nj: int = 21, nk: int = 41, first_cell: float = 1e-4, distance: float = 1.0) -> StructuredGrid:
    """The tapered, swept wing of ``wing_surface`` marched outward: periodic around the sections,
    the root on the symmetry plane z = 0, the tip edge free. The first cell must stay below the
    spacing along the section at the tapered tip's base (about 6e-4 chords at n = 121)."""
    return hyperbolic_3d(wing_surface(n, nj), layer_distances(nk, first_cell, distance), periodic=(True, False),
                         edges={"j_min": "constant-z"}, name="wing")
