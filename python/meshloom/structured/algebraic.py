"""Algebraic mapping of a region bounded by analytic curves (lecture 3.2, Fig. 3.2.1).

Sides AB, BC, CD, DA are the zero sets of f1..f4. The map
    eta = f1 / (f1 - f3),    xi = f4 / (f4 - f2)
sends AB to eta = 0, CD to eta = 1, DA to xi = 0 and BC to xi = 1. The grid is the set of
physical points where (xi, eta) takes the computational values; they are found by Newton's
method on the user's functions, which therefore live on the Python side (vectorized numpy).
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from .._arrays import real_array
from .._core import InputError, MeshingError
from .grid import StructuredGrid
from .stretching import check_distribution, uniform

__all__ = ["algebraic_map"]

Func = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _params(value) -> np.ndarray:
    return uniform(value) if np.isscalar(value) else check_distribution(value)


def algebraic_map(f1: Func, f2: Func, f3: Func, f4: Func, corners, xi, eta, *, tol: float = 1e-12,
                  max_iter: int = 50, name: str = "algebraic") -> StructuredGrid:
    """Grid of the algebraic map of the region bounded by f1 = 0 (AB, bottom), f2 = 0 (BC, right),
    f3 = 0 (CD, top), f4 = 0 (DA, left).

    corners: (4, 2) array A, B, C, D (counter-clockwise from the bottom-left) used to start Newton
    from the bilinear interpolation. xi, eta: point counts or distributions. Each f takes arrays
    x, y and returns an array. Raises MeshingError where Newton does not converge.
    """
    c = real_array(corners, "corners", ndim=2, last=(2,))
    if c.shape[0] != 4:
        raise InputError(f"corners must be 4 points A, B, C, D, got {c.shape[0]}")
    u, v = np.meshgrid(_params(xi), _params(eta), indexing="ij")
    target = np.stack([u, v], axis=-1)
    # Start from the bilinear (4-node) map of the corners.
    x = ((1 - u) * (1 - v))[..., None] * c[0] + (u * (1 - v))[..., None] * c[1] + \
        (u * v)[..., None] * c[2] + ((1 - u) * v)[..., None] * c[3]

    def mapped(p: np.ndarray) -> np.ndarray:
        # 0/0 at the corners and overflow far outside the region are expected; masked below.
        with np.errstate(all="ignore"):
            X, Y = p[..., 0], p[..., 1]
            a1, a2, a3, a4 = (np.asarray(f(X, Y), dtype=float) for f in (f1, f2, f3, f4))
            return np.stack([a4 / (a4 - a2), a1 / (a1 - a3)], axis=-1)

    scale = float(np.ptp(c, axis=0).max())
    step = 1e-7 * scale
    for _ in range(max_iter):
        r = mapped(x) - target
        r = np.where(np.isfinite(r), r, 0.0)
        if np.max(np.abs(r)) < tol:
            break
        with np.errstate(all="ignore"):
            jx = (mapped(x + [step, 0.0]) - mapped(x - [step, 0.0])) / (2 * step)
            jy = (mapped(x + [0.0, step]) - mapped(x - [0.0, step])) / (2 * step)
            det = jx[..., 0] * jy[..., 1] - jy[..., 0] * jx[..., 1]
        ok = np.isfinite(det) & (np.abs(det) > 1e-300)
        det = np.where(ok, det, 1.0)
        with np.errstate(all="ignore"):
            dx = np.where(ok, (jy[..., 1] * r[..., 0] - jy[..., 0] * r[..., 1]) / det, 0.0)
            dy = np.where(ok, (-jx[..., 1] * r[..., 0] + jx[..., 0] * r[..., 1]) / det, 0.0)
        x = x - np.stack([dx, dy], axis=-1)
    residual = np.abs(mapped(x) - target)
    residual = np.where(np.isfinite(residual), residual, 0.0)  # 0/0 at the corners is exact
    if residual.max() > 1e3 * tol:
        i, j = np.unravel_index(np.argmax(residual.max(axis=-1)), residual.shape[:2])
        raise MeshingError(f"algebraic map: Newton did not converge at grid point ({i}, {j}), "
                           f"residual {residual.max():.3g}; check that f1..f4 bound the region")
    return StructuredGrid(x, name=name)


