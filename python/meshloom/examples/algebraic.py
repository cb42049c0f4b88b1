"""The algebraic map of lecture 3.1 (Fig. 3.1.1): the pseudo-rectangular region, built as a user
would build it with meshloom.structured.algebraic_map."""
from __future__ import annotations

import numpy as np

from ..structured.algebraic import algebraic_map
from ..structured.grid import StructuredGrid

__all__ = ["pseudo_rectangular"]


def pseudo_rectangular(ni: int = 21, nj: int = 21) -> StructuredGrid:
    """The pseudo-rectangular region of lecture 3.1 (Fig. 3.1.1): 0 <= x <= 0.5 between y = 0 and
    y = sqrt(1 - x^2), mapped by xi = x / 0.5, eta = y / sqrt(1 - x^2)."""
    return algebraic_map(
        lambda x, y: y,                        # AB: y = 0
        lambda x, y: x - 0.5,                  # BC: x = 0.5
        lambda x, y: y - np.sqrt(np.clip(1 - x * x, 0, None)),  # CD: the circle
        lambda x, y: x,                        # DA: x = 0
        [[0, 0], [0.5, 0], [0.5, np.sqrt(0.75)], [0, 1]], ni, nj, name="pseudo-rectangular")
