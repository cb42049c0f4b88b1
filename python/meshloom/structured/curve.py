"""Curves in 2-D and 3-D with arc-length parametrization, and point distribution along them.

``Polyline`` and ``CubicSpline`` are the C++ classes; ``ParametricCurve`` wraps a Python callable
(sampled densely and interpolated by a spline, so arc length and distribution are computed in C++).
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from .._arrays import real_array
from .._core import InputError
from .._core import structured as _s
from .stretching import check_distribution, uniform

Curve = _s.Curve
Polyline = _s.Polyline
CubicSpline = _s.CubicSpline

__all__ = ["Curve", "Polyline", "CubicSpline", "ParametricCurve", "discretize"]


def ParametricCurve(function: Callable, t0: float = 0.0, t1: float = 1.0, *, samples: int = 4001,
                    periodic: bool = False) -> CubicSpline:
    """A curve from a Python callable ``function(t) -> (x, y[, z])`` on [t0, t1].

    The callable may take a numpy array of t (vectorized, returning shape (n, d) or (d, n)) or a
    single float. It is sampled at ``samples`` values of t and interpolated by a cubic spline whose
    error is below 1e-10 of the curve's size for smooth functions at the default sampling.
    """
    if not (np.isfinite(t0) and np.isfinite(t1) and t1 > t0):
        raise InputError(f"parametric curve needs a finite interval t0 < t1, got [{t0}, {t1}]")
    if samples < 2:
        raise InputError("parametric curve needs at least 2 samples")
    t = np.linspace(t0, t1, int(samples))
    try:
        values = np.asarray(function(t), dtype=float)
        if values.shape == (len(t),) or values.ndim != 2 or len(t) not in values.shape:
            raise ValueError
        points = values if values.shape[0] == len(t) and values.shape[1] in (2, 3) else values.T
    except (TypeError, ValueError):
        points = np.array([np.asarray(function(float(v)), dtype=float) for v in t])
    points = real_array(points, "parametric curve samples", ndim=2, last=(2, 3))
    if periodic:
        if np.linalg.norm(points[0] - points[-1]) > 1e-9 * (np.ptp(points, axis=0).max() + 1e-300):
            raise InputError("periodic parametric curve does not close: f(t0) != f(t1)")
        points = points[:-1]
    return CubicSpline(points, periodic=periodic)


def discretize(curve: Curve, n: int | None = None, distribution=None) -> np.ndarray:
    """Points along ``curve`` at arc-length fractions: ``n`` uniform ones, or a ``distribution``
    (from meshloom.structured.stretching) that must run from 0 to 1. Returns float64 (n, dim)."""
    if distribution is None:
        if n is None:
            raise InputError("discretize needs n or a distribution")
        distribution = uniform(n)
    s = check_distribution(distribution)
    if n is not None and len(s) != n:
        raise InputError(f"discretize: n = {n} but the distribution has {len(s)} positions")
    return curve.points_at(s)
