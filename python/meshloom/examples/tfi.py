"""The transfinite-interpolation examples of lecture 3.2 (exercises 1 and 2 and the annulus),
built as a user would build them; each function returns a StructuredGrid."""
from __future__ import annotations

import numpy as np

from ..structured.curve import ParametricCurve, discretize
from ..structured.grid import StructuredGrid
from ..structured.stretching import tanh_one_sided, uniform
from ..structured.tfi import tfi, tfi3d

__all__ = ["two_ellipses", "triangle", "annulus", "curved_box"]


def _ellipse_arc(a: float, b: float, start: np.ndarray, end: np.ndarray, n: int) -> np.ndarray:
    """n points equally spaced in arc length on x^2/a^2 + y^2/b^2 = 1, counter-clockwise from
    ``start`` to ``end``."""
    t0 = np.arctan2(start[1] / b, start[0] / a)
    t1 = np.arctan2(end[1] / b, end[0] / a)
    if t1 <= t0:
        t1 += 2 * np.pi
    curve = ParametricCurve(lambda t: np.stack([a * np.cos(t), b * np.sin(t)], axis=-1), t0, t1)
    points = discretize(curve, n)
    points[0], points[-1] = start, end
    return points


def two_ellipses(ni: int = 41, nj: int = 41) -> StructuredGrid:
    """Exercise 1 of lecture 3.2: the region bounded by the ellipses x^2/4 + y^2/9 = 1 and
    x^2/9 + y^2/4 = 1 (the part inside both). Its four corners are where the ellipses cross,
    (+-6/sqrt(13), +-6/sqrt(13)); bottom and top are arcs of the second ellipse, left and right of
    the first."""
    c = 6 / np.sqrt(13)
    p00, p10, p11, p01 = np.array([-c, -c]), np.array([c, -c]), np.array([c, c]), np.array([-c, c])
    bottom = _ellipse_arc(3, 2, p00, p10, ni)
    right = _ellipse_arc(2, 3, p10, p11, nj)
    top = _ellipse_arc(3, 2, p11, p01, ni)
    left = _ellipse_arc(2, 3, p01, p00, nj)
    return tfi(bottom, right, top, left, name="two-ellipses")


def triangle(ni: int = 31, nj: int = 31, vertices=((0.0, 0.0), (1.0, 0.0), (0.4, 0.8))) -> StructuredGrid:
    """Exercise 2 of lecture 3.2: a triangle by TFI with the top side collapsed to the apex.
    Cells next to the apex are triangles in shape (one zero-length edge) but none is folded."""
    a, b, c = (np.asarray(v, dtype=float) for v in vertices)
    s_i, s_j = uniform(ni)[:, None], uniform(nj)[:, None]
    bottom = a + s_i * (b - a)
    right = b + s_j * (c - b)
    top = np.repeat(c[None, :], ni, axis=0)
    left = c + s_j * (a - c)
    return tfi(bottom, right, top, left, name="triangle")


def annulus(ni: int = 65, nj: int = 21, r_inner: float = 1.0, r_outer: float = 3.0,
            first_spacing: float | None = None) -> StructuredGrid:
    """An O-grid of the annulus r_inner <= r <= r_outer with a branch cut along +x: the bottom is
    the inner circle (run clockwise so that the domain lies on its left), the top the outer circle.
    ``first_spacing`` clusters the radial lines at the inner wall and makes them leave it
    orthogonally (Hermite blending)."""
    theta = 2 * np.pi * uniform(ni)
    radial = uniform(nj) if first_spacing is None else tanh_one_sided(nj, first_spacing, r_outer - r_inner)
    r = r_inner + (r_outer - r_inner) * radial
    bottom = r_inner * np.stack([np.cos(-theta), np.sin(-theta)], axis=-1)
    bottom[-1] = bottom[0]
    top = r_outer * np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    top[-1] = top[0]
    right = np.stack([r, np.zeros(nj)], axis=-1)
    left = right[::-1].copy()
    orthogonal = None if first_spacing is None else {"bottom": first_spacing}
    return tfi(bottom, right, top, left, orthogonal=orthogonal, name="annulus")


def curved_box(ni: int = 21, nj: int = 17, nk: int = 13, bulge: float = 0.15) -> StructuredGrid:
    """A 3-D box [0,2] x [0,1] x [0,1] whose six faces bulge outward (a sine bump of height
    ``bulge`` on each face), filled by 3-D TFI from the faces alone."""
    u, v, w = uniform(ni), uniform(nj), uniform(nk)

    def point(U, V, W):
        U, V, W = np.broadcast_arrays(U, V, W)
        bump = lambda a, b: bulge * np.sin(np.pi * a) * np.sin(np.pi * b)  # noqa: E731
        x = 2 * U + (2 * U - 1) * bump(V, W) * 2
        y = V + (2 * V - 1) * bump(U, W)
        z = W + (2 * W - 1) * bump(U, V)
        return np.stack([x, y, z], axis=-1)

    faces = dict(
        imin=point(0, v[:, None], w[None, :]), imax=point(1, v[:, None], w[None, :]),
        jmin=point(u[:, None], 0, w[None, :]), jmax=point(u[:, None], 1, w[None, :]),
        kmin=point(u[:, None], v[None, :], 0), kmax=point(u[:, None], v[None, :], 1))
    return tfi3d(**faces, name="curved-box")
