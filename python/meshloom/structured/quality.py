"""Structured grid quality: per-cell Jacobians, corner angles, aspect and stretching ratios, and
their summary, for planar (ni, nj, 2), surface (ni, nj, 3) and volume (ni, nj, nk, 3) grids.

Per-cell fields (float64 arrays of shape (ni-1, nj-1) or (ni-1, nj-1, nk-1)):

- ``jacobian``: determinant of the bilinear (trilinear) map at the cell centre, in physical
  units: the cell's signed area (volume). A cell is *folded* when it is <= 0.
- ``min_corner_jacobian``: the smallest Jacobian at the cell's corners. Zero at a collapsed edge
  (e.g. the apex of a TFI triangle), which is legitimate and not counted as folded.
- ``skewness``: equiangle skewness over the corner angles (0 perfect, 1 degenerate).
- ``max_angle_deviation_deg``: largest |90 - angle| at the corners, in degrees.
- ``aspect_ratio``: longest over shortest mean edge length of the index directions (>= 1).
- ``stretch_i``, ``stretch_j`` (``stretch_k``): size ratio to the next cell along that index
  direction as max(r, 1/r) (>= 1; 1 for the last cell).

Surface grids have no orientation of their own: their Jacobians are the cell's area, negative
when the cell faces against its 3 x 3 neighbourhood. The exact definitions are in the C++ header
``meshloom/structured/quality.hpp``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Union

import numpy as np

from .._core import InputError
from .._core import structured as _s
from ..progress import ProgressArg, progress_callback
from .grid import StructuredGrid
from .multiblock import MultiBlockGrid

__all__ = ["GridQuality", "MultiBlockQuality", "grid_quality", "multiblock_quality", "max_growth_along_i", "wall_offsets",
           "cut_kink"]


def _metric_table(fields: dict) -> list[str]:
    """Aligned rows "metric  min  mean  max" for a summary's ``fields`` entry."""
    header = ("metric", "min", "mean", "max")
    rows = [(name, *(f"{stats[k]:.6g}" for k in ("min", "mean", "max"))) for name, stats in fields.items()]
    width = [max(len(r[c]) for r in [header, *rows]) for c in range(4)]

    def line(r: tuple) -> str:
        return "  ".join([r[0].ljust(width[0])] + [r[c].rjust(width[c]) for c in range(1, 4)]).rstrip()

    return [line(header), line(tuple("-" * w for w in width)), *(line(r) for r in rows)]


def _counts(summary: dict) -> list[str]:
    return [f"folded cells (jacobian <= 0): {summary['folded']}",
            f"cells with a corner jacobian <= 0: {summary['nonpositive_corner_jacobians']}"]


@dataclass
class GridQuality:
    """Quality of one block.

    ``fields`` maps each field name to a float64 array of shape (ni-1, nj-1[, nk-1]);
    ``summary`` is JSON-serializable: ``cells``, ``folded``, ``nonpositive_corner_jacobians``
    (ints) and ``fields``: name -> {"min", "mean", "max"} (floats; ``inf`` where a cell is
    degenerate, which ``json.dumps`` writes as ``Infinity``). ``folded`` counts cells with
    jacobian <= 0.
    """

    fields: dict[str, np.ndarray]
    summary: dict
    folded: int
    name: str = "block"

    @property
    def shape(self) -> tuple[int, ...]:
        """Cells per index direction."""
        return tuple(next(iter(self.fields.values())).shape)

    @property
    def cells(self) -> int:
        return int(self.summary["cells"])

    def format_table(self) -> str:
        """A text table for a terminal: one row per metric with its min, mean and max."""
        shape = " x ".join(str(n) for n in self.shape)
        lines = [f"quality of '{self.name}': {shape} cells ({self.cells})", *_counts(self.summary), ""]
        return "\n".join(lines + _metric_table(self.summary["fields"]))


@dataclass
class MultiBlockQuality:
    """Quality of several blocks: each block's GridQuality plus the summary over all cells (same
    layout as GridQuality.summary, with ``blocks``: each block's name and summary)."""

    blocks: list[GridQuality]
    summary: dict
    folded: int

    def format_table(self) -> str:
        """The table over all blocks, then one line per block."""
        s = self.summary
        lines = [f"quality of {len(self.blocks)} blocks: {s['cells']} cells", *_counts(s), ""]
        lines += _metric_table(s["fields"])
        header = ("block", "cells", "folded", "min jacobian", "max skewness", "max aspect")
        rows = [(b.name, str(b.cells), str(b.folded), f"{b.summary['fields']['jacobian']['min']:.6g}",
                 f"{b.summary['fields']['skewness']['max']:.6g}", f"{b.summary['fields']['aspect_ratio']['max']:.6g}")
                for b in self.blocks]
        width = [max(len(r[c]) for r in [header, *rows]) for c in range(len(header))]
        lines.append("")
        for r in [header, tuple("-" * w for w in width), *rows]:
            lines.append("  ".join([r[0].ljust(width[0])] + [r[c].rjust(width[c]) for c in range(1, len(r))]).rstrip())
        return "\n".join(lines)


def grid_quality(grid: Union[StructuredGrid, np.ndarray], *, progress: ProgressArg = None) -> GridQuality:
    """Per-cell quality fields of one block and their summary (see the module documentation).

    ``grid`` is a StructuredGrid, or a points array that makes one. InputError for a wrong shape,
    fewer than 2 points in an index direction, or NaN/inf coordinates.
    """
    if not isinstance(grid, StructuredGrid):
        grid = StructuredGrid(grid)
    with progress_callback(progress, grid.num_points) as callback:
        result = _s.grid_quality(grid.points, callback)
    summary = result["summary"]
    return GridQuality(fields=dict(result["fields"]), summary=summary, folded=int(summary["folded"]), name=grid.name)


def _combine(summaries: list[dict]) -> dict:
    """Summary over all cells of several blocks: min of mins, max of maxes, cell-weighted means."""
    fields: dict[str, dict] = {}
    weights: dict[str, int] = {}
    for s in summaries:
        for name, stats in s["fields"].items():
            entry = fields.setdefault(name, {"min": math.inf, "mean": 0.0, "max": -math.inf})
            entry["min"] = min(entry["min"], float(stats["min"]))
            entry["max"] = max(entry["max"], float(stats["max"]))
            entry["mean"] += float(stats["mean"]) * s["cells"]
            weights[name] = weights.get(name, 0) + s["cells"]
    for name, entry in fields.items():
        entry["mean"] /= weights[name]
    return {
        "cells": sum(int(s["cells"]) for s in summaries),
        "folded": sum(int(s["folded"]) for s in summaries),
        "nonpositive_corner_jacobians": sum(int(s["nonpositive_corner_jacobians"]) for s in summaries),
        "fields": fields,
    }


def multiblock_quality(blocks: Union[MultiBlockGrid, Iterable[StructuredGrid]], *,
                       progress: ProgressArg = None) -> MultiBlockQuality:
    """Quality of every block of a MultiBlockGrid (or a list of StructuredGrid) and the summary
    over all their cells. Fields present in some blocks only (``stretch_k`` when 2-D and 3-D blocks
    are mixed) are summarized over the blocks that have them."""
    grids = list(blocks.blocks if isinstance(blocks, MultiBlockGrid) else blocks)
    if not grids:
        raise InputError("multiblock_quality needs at least one block")
    qualities = [grid_quality(g, progress=progress) for g in grids]
    summary = _combine([q.summary for q in qualities])
    summary["blocks"] = [{"name": q.name, **q.summary} for q in qualities]
    return MultiBlockQuality(blocks=qualities, summary=summary, folded=summary["folded"])


def max_growth_along_i(blocks: Iterable[StructuredGrid]) -> float:
    """The largest ratio of consecutive spacings along the i-lines of 2-D ``blocks``, either way
    (clustering shrinks them), minus 1; 0 for blocks of fewer than three i-lines."""
    worst = 0.0
    for b in blocks:
        along = np.linalg.norm(np.diff(b.points, axis=0), axis=-1)
        if len(along) > 1:
            worst = max(worst, float((np.maximum(along[1:] / along[:-1], along[:-1] / along[1:]) - 1).max()))
    return worst


def cut_kink(points: np.ndarray) -> tuple[float, float]:
    """An O-grid's (columns 0 and ni - 1 the same points, the branch cut) largest turning angle
    (deg) of its i-lines where they cross the cut, and their median turn elsewhere, over the
    interior j-lines: lecture 3.4's kink of a Dirichlet cut is the first well above the second."""
    core = np.asarray(points, dtype=float)[:-1]
    before, after = core - np.roll(core, 1, axis=0), np.roll(core, -1, axis=0) - core
    cross = before[..., 0] * after[..., 1] - before[..., 1] * after[..., 0]
    turn = np.degrees(np.abs(np.arctan2(cross, np.einsum("ijk,ijk->ij", before, after))))[:, 1:-1]
    return float(turn[0].max()), float(np.median(turn[1:]))


def wall_offsets(wall: np.ndarray, first: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per point of a wall line ``wall`` and the grid line next to it ``first`` (both float64 (n, 2),
    point for point): the deviation from 90 degrees of the grid line leaving the wall, in degrees,
    and the first cell's height, the distance of the point on ``first`` from the wall's tangent
    (central differences along ``wall``, one-sided at its ends) through the wall point."""
    tangent = np.gradient(wall, axis=0)
    off = first - wall
    cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
    angle = np.degrees(np.arctan2(np.abs(np.einsum("ij,ij->i", tangent, off)), np.abs(cross)))
    return angle, np.abs(cross) / np.linalg.norm(tangent, axis=1)
