"""One-dimensional point distributions (stretching / clustering functions).

Each returns the normalized positions s_0 = 0 < ... < s_{n-1} = 1 along a length, except
``exponential``, which returns the physical distances of eq. 3.3.1. Spacings are in the units of
``length``. Infeasible combinations raise InputError naming them.
"""
from __future__ import annotations

import numpy as np

from .._arrays import real_array
from .._core import structured as _s

__all__ = ["uniform", "exponential", "geometric", "geometric_ratio", "tanh_one_sided", "tanh_two_sided",
           "ramped_tanh", "distribution", "check_distribution"]


def uniform(n: int) -> np.ndarray:
    """n equally spaced positions."""
    return _s.uniform(int(n))


def exponential(L: float, N: int, s: float) -> np.ndarray:
    """Eq. 3.3.1: delta_i = L (1 - exp(s i/N)) / (1 - exp(s)), i = 0..N (N + 1 distances from 0 to L).
    s > 0 clusters toward i = 0, s < 0 toward i = N, s = 0 is uniform."""
    return _s.exponential(float(L), int(N), float(s))


def geometric(n: int, first_spacing: float, length: float = 1.0) -> np.ndarray:
    """n positions whose spacings grow by a constant ratio from ``first_spacing``."""
    return _s.geometric(int(n), float(first_spacing), float(length))


def geometric_ratio(n: int, first_spacing: float, length: float = 1.0) -> float:
    """The growth ratio used by ``geometric`` for these arguments."""
    return _s.geometric_ratio(int(n), float(first_spacing), float(length))


def tanh_one_sided(n: int, first_spacing: float, length: float = 1.0) -> np.ndarray:
    """Vinokur's one-sided tanh distribution; the first spacing is met exactly."""
    return _s.tanh_one_sided(int(n), float(first_spacing), float(length))


def tanh_two_sided(n: int, first_spacing: float, last_spacing: float, length: float = 1.0) -> np.ndarray:
    """Vinokur's two-sided tanh distribution; both end spacings are met exactly."""
    return _s.tanh_two_sided(int(n), float(first_spacing), float(last_spacing), float(length))


def ramped_tanh(n: int, first_spacing: float, growth: float, blend_spacing: float, last_spacing: float,
                length: float = 1.0) -> np.ndarray:
    """``tanh_two_sided`` behind a geometric ramp: from 0 the spacings grow from ``first_spacing`` by
    a constant ratio r <= ``growth`` (> 1) over the fewest cells that reach ``blend_spacing``, then
    the two-sided tanh runs from ``blend_spacing`` to ``last_spacing`` (spacings in the units of
    ``length``). No two neighbouring spacings differ by a ratio above ``growth``: InputError when
    the ramp leaves fewer than 3 points for the tanh, or a tanh that would grow faster."""
    return _s.ramped_tanh(int(n), float(first_spacing), float(growth), float(blend_spacing), float(last_spacing),
                          float(length))


def check_distribution(positions) -> np.ndarray:
    """``positions`` as float64 after checking it is finite, strictly increasing, from 0 to 1."""
    s = real_array(positions, "distribution", ndim=1)
    _s.validate_distribution(s)
    return s


def distribution(n: int, kind: str = "uniform", *, length: float = 1.0, first: float | None = None,
                 last: float | None = None, s: float | None = None) -> np.ndarray:
    """A named distribution (the form job files and the CLI use).

    kind: "uniform"; "exponential" (needs ``s``); "geometric" (``first``); "tanh" (``first``, and
    ``last`` for two-sided); "tanh-end" (``last`` only: clustered at the end).
    """
    from .._core import InputError

    n = int(n)
    if kind == "uniform":
        return uniform(n)
    if kind == "exponential":
        if s is None:
            raise InputError("exponential distribution needs s")
        return exponential(1.0, n - 1, s)
    if kind == "geometric":
        if first is None:
            raise InputError("geometric distribution needs first (the first spacing)")
        return geometric(n, first, length)
    if kind == "tanh":
        if first is None:
            raise InputError("tanh distribution needs first (and optionally last) spacing")
        return tanh_one_sided(n, first, length) if last is None else tanh_two_sided(n, first, last, length)
    if kind == "tanh-end":
        if last is None:
            raise InputError("tanh-end distribution needs last (the last spacing)")
        return 1.0 - tanh_one_sided(n, last, length)[::-1]
    raise InputError(f"unknown distribution kind '{kind}' (uniform, exponential, geometric, tanh, tanh-end)")
