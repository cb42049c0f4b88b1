"""The blade of a cascade: its section from what the user gives (an Airfoil, a NACA designation or
an airfoil coordinate file) and whether it overlaps the next blade, one pitch up (a polyline test
that the O and C passages also make for the block around the blade).
"""
from __future__ import annotations

import os

import numpy as np

from .._core import InputError
from ..airfoil.section import Airfoil, naca
from ..io.airfoil_dat import read_airfoil

__all__ = ["blade_section", "segments_cross", "check_blades_apart"]

_NACA_POINTS = 1001  # a NACA code is sampled finely: the grid redistributes it again


def blade_section(blade) -> Airfoil:
    """``blade`` as a section: an Airfoil as it is, a NACA designation ("0012", "NACA 6412": sharp
    TE, sampled finely) or an airfoil coordinate file (meshloom.io.airfoil_dat.read_airfoil)."""
    if isinstance(blade, Airfoil):
        return blade
    if isinstance(blade, str) and blade.strip().upper().removeprefix("NACA").strip().isdigit():
        return naca(blade.strip().upper().removeprefix("NACA").strip(), n=_NACA_POINTS)
    if isinstance(blade, (str, os.PathLike)):
        return read_airfoil(blade)
    raise InputError(f"blade must be an Airfoil, a NACA designation such as '0012' or a coordinate file, got {blade!r}")


def segments_cross(a: np.ndarray, b: np.ndarray) -> bool:
    """True if any segment of polyline a crosses or touches a segment of polyline b."""
    p, r = a[:-1, None, :], (a[1:] - a[:-1])[:, None, :]
    q, s = b[None, :-1, :], (b[1:] - b[:-1])[None, :, :]
    cross = lambda u, v: u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]  # noqa: E731
    den = cross(r, s)
    qp = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        t, u = cross(qp, s) / den, cross(qp, r) / den
    return bool(np.any((den != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)))


def _tangential_thickness(contour: np.ndarray) -> float:
    """Largest extent in y of the closed contour along vertical lines (the pitch below which
    neighbouring blades touch, for sections that every vertical line cuts once)."""
    closed = np.vstack([contour, contour[:1]])
    xs = np.linspace(closed[:, 0].min(), closed[:, 0].max(), 801)[1:-1]
    x0, x1, y0, y1 = closed[:-1, 0], closed[1:, 0], closed[:-1, 1], closed[1:, 1]
    best = 0.0
    for x in xs:
        hit = (x0 - x) * (x1 - x) <= 0
        hit &= x0 != x1
        if np.count_nonzero(hit) >= 2:
            y = y0[hit] + (x - x0[hit]) * (y1[hit] - y0[hit]) / (x1[hit] - x0[hit])
            best = max(best, float(y.max() - y.min()))
    return best


def check_blades_apart(placed: np.ndarray, base: np.ndarray | None, s: float, chord: float, pitch: float,
                       gamma: float) -> None:
    """InputError if blade 0 (``placed``, Selig order, and a blunt TE's ``base``, lower TE -> upper
    TE) and blade 1, ``s`` grid units up, overlap; ``pitch`` (chords) and ``gamma`` (stagger) name them."""
    contour = placed[:-1] if base is None else np.vstack([placed, base[1:-1]])
    if segments_cross(np.vstack([contour, contour[:1]]), np.vstack([contour, contour[:1]]) + [0.0, s]):
        thick = _tangential_thickness(contour) / chord
        raise InputError(f"pitch {pitch:g} chords is too small: neighbouring blades overlap (the blade's "
                         f"tangential thickness is {thick:.4g} chords at stagger {gamma:g} deg)")
