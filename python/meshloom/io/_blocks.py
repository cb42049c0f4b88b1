"""What the grid writers of meshloom.io accept as grids, as one list of blocks. Private to meshloom.io."""
from __future__ import annotations

import numpy as np

from .._core import InputError
from ..structured.grid import StructuredGrid
from ..structured.multiblock import MultiBlockGrid


def as_blocks(grids) -> list[StructuredGrid]:
    """A StructuredGrid, a MultiBlockGrid, a points array or a sequence of grids/arrays as a
    non-empty list of StructuredGrid; InputError for anything else."""
    if isinstance(grids, MultiBlockGrid):
        return list(grids.blocks)
    if isinstance(grids, (StructuredGrid, np.ndarray)):
        grids = [grids]
    if not isinstance(grids, (list, tuple)):
        raise InputError(f"expected a StructuredGrid, a list of them or a MultiBlockGrid, got {type(grids).__name__}")
    if not grids:
        raise InputError("no grids to write")
    blocks = []
    for n, g in enumerate(grids):
        if isinstance(g, StructuredGrid):
            blocks.append(g)
        elif isinstance(g, np.ndarray):
            blocks.append(StructuredGrid(g, name=f"block{n}"))
        else:
            raise InputError(f"block {n} is a {type(g).__name__}, not a StructuredGrid")
    return blocks
