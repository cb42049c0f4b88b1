"""The structured grid type of the Python API."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._arrays import real_array
from .._core import InputError


@dataclass
class StructuredGrid:
    """One block of a structured grid.

    ``points`` is float64 of shape (ni, nj, 2) (planar), (ni, nj, 3) (surface) or (ni, nj, nk, 3)
    (volume), indexed ``points[i, j]`` / ``points[i, j, k]``.
    """

    points: np.ndarray
    name: str = "block"
    metadata: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        points = real_array(self.points, f"grid '{self.name}' points")
        if points.ndim == 3 and points.shape[2] in (2, 3) or points.ndim == 4 and points.shape[3] == 3:
            if min(points.shape[:-1]) < 2:
                raise InputError(f"grid '{self.name}' needs at least 2 points in every index direction, got {points.shape[:-1]}")
            self.points = points
        else:
            raise InputError(
                f"grid '{self.name}' points must have shape (ni, nj, 2|3) or (ni, nj, nk, 3), got {points.shape}")

    @property
    def index_shape(self) -> tuple[int, ...]:
        """(ni, nj) or (ni, nj, nk)."""
        return tuple(self.points.shape[:-1])

    @property
    def is_volume(self) -> bool:
        """True for a grid with three index directions."""
        return self.points.ndim == 4

    @property
    def dim(self) -> int:
        """Coordinates per point (2 or 3)."""
        return int(self.points.shape[-1])

    @property
    def num_points(self) -> int:
        return int(np.prod(self.index_shape))

    def as_3d(self) -> np.ndarray:
        """Points as (ni, nj, nk, 3): planar grids get z = 0, two-index grids nk = 1 (Plot3D, VTK)."""
        p = self.points
        if not self.is_volume:
            if p.shape[-1] == 2:
                p = np.concatenate([p, np.zeros(p.shape[:-1] + (1,))], axis=-1)
            p = p[:, :, None, :]
        return p

    def __repr__(self) -> str:
        shape = " x ".join(str(n) for n in self.index_shape)
        return f"StructuredGrid(name={self.name!r}, {shape} points, dim={self.dim})"
