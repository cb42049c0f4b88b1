"""The cases of lecture 3.3 (successive layers) and its exercise, built as a user would build them.

``CASES`` maps a name to a function returning the grid (meshloom.pipeline.case_figures draws them);
``EXAMPLES`` are the same under the names of ``meshloom example``.
"""
from __future__ import annotations

import numpy as np

from .._core import InputError
from ..structured.grid import StructuredGrid
from ..structured.successive_layers import successive_layers

__all__ = ["ellipse_curve", "naca0012_curve", "ellipse", "corner_exterior", "cavity_corner", "naca0012",
           "normal_distance_oscillation", "closed_copy", "CASES", "EXAMPLES"]


def ellipse_curve(n: int = 80, a: float = 1.0, b: float = 0.1) -> np.ndarray:
    """n points of the ellipse x^2/a^2 + y^2/b^2 = 1, clockwise (exterior on the left) from (a, 0),
    uniform in the angle parameter (so clustered at the two ends)."""
    t = -2 * np.pi * np.arange(n) / n
    return np.stack([a * np.cos(t), b * np.sin(t)], axis=1)


def naca0012_curve(n: int = 121) -> np.ndarray:
    """NACA 0012 (closed trailing edge, chord 1), clockwise from the trailing edge along the lower
    surface; (n + 1) // 2 stations per surface, 2 ((n + 1) // 2 - 1) points (the first not repeated),
    clustered at the leading edge only (points packed at the sharp trailing edge make the layers
    fold there)."""
    half = (n + 1) // 2
    x = 1 - np.cos(np.linspace(1, 0, half) * np.pi / 2)  # 1 -> 0
    y = 0.6 * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)
    y[0] = 0.0
    lower = np.stack([x, -y], axis=1)
    upper = np.stack([x[::-1], y[::-1]], axis=1)[1:-1]
    return np.vstack([lower, upper])


def ellipse(epsilon: float = 0.25, damping: int = 5, n: int = 80) -> StructuredGrid:
    """Figs. 3.3.4 and 3.3.5: the ellipse of axes 2 and 0.2, Delta = 0.1, N = 10, s = -5."""
    return successive_layers(ellipse_curve(n), 0.1, 10, -5.0, epsilon=epsilon, damping=damping, closed=True,
                             name=f"ellipse-eps{epsilon:g}-damping{damping}")


def _corner_curve(leg: float = 2.0, m: int = 21) -> np.ndarray:
    """An L-shaped wall: along the x-axis from (leg, 0) to the origin, then up the y-axis. The grid
    lies on the left of this order, outside the quadrant x, y > 0; run backwards it lies inside."""
    s = np.linspace(0, leg, m)
    return np.vstack([np.stack([s[::-1], 0 * s], 1), np.stack([0 * s[1:], s[1:]], 1)])


def corner_exterior() -> StructuredGrid:
    """Fig. 3.3.6: the grid outside a 90-degree corner, Delta = 1, N = 20, s = -1, epsilon = 0.5."""
    return successive_layers(_corner_curve(), 1.0, 20, -1.0, epsilon=0.5, name="corner-exterior")


def cavity_corner(corner_angle: float = 30.0) -> StructuredGrid:
    """Fig. 3.3.7: the grid inside the 90-degree corner of a cavity (the same wall run the other
    way, so the grid lies inside), with h_i varied linearly near the corner. The lecture gives no
    numbers; Delta = 0.15, N = 20, s = -1, epsilon = 0.5 on walls of 2 x 20 edges."""
    return successive_layers(_corner_curve()[::-1], 0.15, 20, -1.0, epsilon=0.5, corner_angle=corner_angle,
                             name="cavity-corner")


def naca0012(n: int = 121, L: float = 0.5, N: int = 30, s: float = 4.0) -> StructuredGrid:
    """The exercise of lecture 3.3: an O-type grid around NACA 0012 (s > 0 clusters layers at the wall)."""
    return successive_layers(naca0012_curve(n), L, N, s, epsilon=0.25, closed=True, name="naca0012")


def normal_distance_oscillation(grid: StructuredGrid, x_range: tuple[float, float] | None = None) -> np.ndarray:
    """Per layer j = 1..N: the largest |t[i-1] - 2 t[i] + t[i+1]| / mean(t) along the layer, t being
    the lengths of the grid lines from layer j - 1 to j (closed grids wrap around). ``x_range``
    limits the largest to the lines whose wall point has x in it: on the ellipse the ends, where the
    wall turns fast, vary t smoothly but by far more than a zigzag on the flanks."""
    p = grid.points
    t = np.linalg.norm(p[:, 1:] - p[:, :-1], axis=-1)
    x = p[:, 0, 0]
    if grid.metadata.get("closed"):
        if np.array_equal(p[0], p[-1]):
            t, x = t[:-1], x[:-1]
        second = np.roll(t, 1, 0) - 2 * t + np.roll(t, -1, 0)
    else:
        second, x = t[:-2] - 2 * t[1:-1] + t[2:], x[1:-1]
    if x_range is None:
        inside = np.ones(len(x), bool)
    else:
        try:
            lo, hi = (float(v) for v in x_range)
        except (TypeError, ValueError):
            raise InputError(f"x_range must be two numbers (xmin, xmax), got {x_range!r}") from None
        inside = (x >= lo) & (x <= hi)
        if not inside.any():
            raise InputError(f"x_range {x_range!r} holds no wall point (x from {x.min():.3g} to {x.max():.3g})")
    return np.abs(second[inside]).max(axis=0) / t.mean(axis=0)


CASES = {
    "ellipse-eps0.25-undamped": lambda: ellipse(0.25, 0),
    "ellipse-eps0.25": lambda: ellipse(0.25, 5),
    "ellipse-eps0": lambda: ellipse(0.0, 5),
    "ellipse-eps1": lambda: ellipse(1.0, 5),
    "corner-exterior": corner_exterior,
    "cavity-corner": cavity_corner,
    "naca0012": naca0012,
}


def closed_copy(grid: StructuredGrid) -> StructuredGrid:
    """Closed grids drawn with the seam line repeated, so the last cells show."""
    if not grid.metadata.get("closed") or np.array_equal(grid.points[0], grid.points[-1]):
        return grid
    return StructuredGrid(np.concatenate([grid.points, grid.points[:1]]), name=grid.name, metadata=grid.metadata)


def _seamed(build):
    return lambda: closed_copy(build())


# The CLI's and job files' names (``meshloom example layers-ellipse-eps0.25``): closed grids with
# their seam line repeated, as O-grids are written.
EXAMPLES = {f"layers-{name}": _seamed(build) for name, build in CASES.items()}


