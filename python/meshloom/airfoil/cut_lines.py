"""Lines that H-type blocks are built from, shared by the airfoil H-grid and the cascade passages:
straight stretched lines that extend a surface (ahead of a leading edge, behind a trailing edge),
the lines that cut a block at a blade's edges (cubics leaving and meeting the boundaries along the
bisectors of their corners), and where a section's nose and tail pieces end."""
from __future__ import annotations

import math

import numpy as np

from ..structured.stretching import tanh_one_sided

__all__ = ["bisector", "edge_line", "stretched_line", "nose_points", "nose_pair"]


def bisector(t_in: np.ndarray, t_out: np.ndarray, left: bool) -> np.ndarray:
    """Unit direction halving the corner a boundary makes between the directions t_in and t_out,
    on its left (the domain above a j = 0 line) or its right (below a j = nj - 1 line)."""
    turn = math.atan2(t_in[0] * t_out[1] - t_in[1] * t_out[0], float(np.dot(t_in, t_out)))
    half = 0.5 * (math.pi - turn) if left else -0.5 * (math.pi + turn)
    c, s = math.cos(half), math.sin(half)
    d = t_out / np.linalg.norm(t_out)
    return np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]])


def edge_line(bottom: np.ndarray, top: np.ndarray, i: int, fractions: np.ndarray, pull: float = 1.0,
               ends: tuple[int, int] | None = None) -> np.ndarray:
    """Points at arc-length ``fractions`` on a cubic from bottom[i] to top[i] that leaves and meets
    the two boundaries along the bisectors of their corners at i (the normals where there is no
    corner); ``pull`` scales the end tangents (in units of the distance between the ends).
    ``ends``: the indices whose bisectors give the directions at the bottom and top (default i)."""
    a, b = bottom[i], top[i]
    ia, ib = (i, i) if ends is None else ends
    da = bisector(bottom[ia] - bottom[ia - 1], bottom[ia + 1] - bottom[ia], left=True)
    db = -bisector(top[ib] - top[ib - 1], top[ib + 1] - top[ib], left=False)  # arriving at b
    length = pull * float(np.linalg.norm(b - a))
    t = np.linspace(0.0, 1.0, 4001)[:, None]
    h00, h10, h01, h11 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2
    curve = h00 * a + h10 * length * da + h01 * b + h11 * length * db
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))])
    arc /= arc[-1]
    out = np.stack([np.interp(fractions, arc, curve[:, k]) for k in range(2)], axis=-1)
    out[0], out[-1] = a, b  # the corners bit for bit
    return out


def stretched_line(start: np.ndarray, angle: float, length_x: float, first: float, n: int) -> np.ndarray:
    """n points from ``start`` along the direction ``angle`` (deg) until x has changed by
    ``length_x`` (negative: upstream), the first spacing ``first`` at ``start``."""
    direction = np.array([math.cos(math.radians(angle)), math.sin(math.radians(angle))]) * math.copysign(1, length_x)
    length = abs(length_x) / math.cos(math.radians(angle))
    s = tanh_one_sided(n, min(first, 0.5 * length / (n - 1)), length) * length
    return start + s[:, None] * direction


def nose_points(upper: np.ndarray, lower: np.ndarray, nose: float) -> int:
    """Surface points from the LE to where both surfaces are ``nose`` chords (arc length) away."""
    return max(nose_pair(upper, lower, nose))


def nose_pair(upper: np.ndarray, lower: np.ndarray, nose: float) -> tuple[int, int]:
    """Points of each surface from the LE to ``nose`` chords (arc length; the chord is upper's end
    to end distance) away from it."""
    arc = lambda c: np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(c, axis=0), axis=1))])  # noqa: E731
    chord = float(np.linalg.norm(upper[-1] - upper[0]))
    return tuple(min(max(int(np.searchsorted(arc(c), nose * chord)), 2), len(c) - 3) for c in (upper, lower))
