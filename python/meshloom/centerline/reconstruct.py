"""Morphometry and geometric reconstruction of a centerline tree (chapter 7.3.3), in mm.

Every branch is a chain of conic frusta, one per pair of consecutive points, with the points' radii.

- ``segments``: one row per branch: length, tortuosity (length / end-to-end distance), mean
  (length-weighted) / min / max radius, volume and lateral area of its frusta, exactly.
- ``bifurcations``: per branch point, the direction of the parent and of each daughter fitted
  (least squares, along the branch as a continuous curve) between ``fit_from`` and ``fit_to``
  radii from the branch point, the angles between every pair of daughters and of each daughter to
  the parent's continued direction (degrees). A branch shorter than ``fit_to`` radii (length L) is
  fitted over the same share of its length, ``[fit_from L / fit_to, L]``, and marked ``shortened``.
- ``reconstruct``: the union of the frusta and of a ball at every inner point and branch point
  as one closed, 2-manifold, outward ``TriangleSurface`` (meshloom.surface): the union's signed
  distance on a lattice (spacing ``resolution``, by default the smallest radius / 4) contoured by
  Marching Tetrahedra, block by block over the tree only. Flat ends (the end discs) or round ones.

The functions take a ``CenterlineTree`` (or anything with its ``points``,
``radius``, ``branches`` and ``parent``); the tree has them as methods too. C++:
meshloom/centerline/reconstruct.hpp.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from typing import Iterator

import numpy as np

from .._core import InputError
from .._core import centerline as _centerline
from ..files import atomic_write
from ..progress import ProgressArg, progress_callback
from ..surface.triangle_surface import TriangleSurface

__all__ = ["MAX_EVALUATIONS", "Bifurcation", "BranchDirection", "SegmentTable", "bifurcations", "reconstruct",
           "segments"]

# The default bound on the reconstruction's work (ReconstructOptions::max_evaluations in C++).
MAX_EVALUATIONS = 5e8

# The table's columns, in order, with their units.
COLUMNS = {"branch": "", "parent": "", "first_point": "", "last_point": "", "points": "", "length": "mm",
           "chord": "mm", "tortuosity": "", "mean_radius": "mm", "min_radius": "mm", "max_radius": "mm",
           "volume": "mm^3", "lateral_area": "mm^2"}


def _arrays(tree):
    return tree.points, tree.radius, tree.branches, tree.parent


class SegmentTable:
    """The segment table: one row per branch, in branch order, with the columns of ``COLUMNS``
    (int64 ``branch``, ``parent`` (-1 for the root), ``first_point``, ``last_point``, ``points``;
    float64 ``length``, ``chord`` mm, ``tortuosity`` (inf for a branch whose ends coincide),
    ``mean_radius``, ``min_radius``, ``max_radius`` mm, ``volume`` mm^3, ``lateral_area`` mm^2).
    ``table["length"]`` is a column, ``table.rows()`` the rows as dicts."""

    def __init__(self, columns: dict[str, np.ndarray]):
        self.columns = {name: np.asarray(columns[name]) for name in COLUMNS}

    def __len__(self) -> int:
        return len(self.columns["branch"])

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def rows(self) -> list[dict]:
        """The rows as dicts of Python numbers, column order."""
        return list(self)

    def __iter__(self) -> Iterator[dict]:
        for r in range(len(self)):
            yield {name: values[r].item() for name, values in self.columns.items()}

    def to_csv(self, path) -> None:
        """Writes the table as CSV (a header row of the column names, then one row per branch),
        to a temporary name beside ``path`` renamed when complete."""
        with atomic_write(path, binary=False) as fh:
            writer = csv.writer(fh, lineterminator="\n")
            writer.writerow(COLUMNS)
            for row in self:
                writer.writerow([repr(v) if isinstance(v, float) else v for v in row.values()])

    def __repr__(self) -> str:
        return f"SegmentTable({len(self)} segments)"


def segments(tree) -> SegmentTable:
    """The segment table of ``tree`` (see ``SegmentTable``). InputError for a malformed tree."""
    return SegmentTable(_centerline.segment_table(*_arrays(tree)))


@dataclass(frozen=True, eq=False)  # (eq=False: numpy fields do not compare to one bool)
class BranchDirection:
    """A branch's direction at a branch point: ``direction`` (3,) unit vector along the flow (the
    parent's arriving, a daughter's leaving; zeros for a branch of length 0), fitted over
    ``fit_begin`` .. ``fit_end`` mm from the branch point; ``shortened`` when the branch was shorter
    than the window asked for; ``radius`` the mean radius over the window, mm."""

    branch: int
    direction: np.ndarray
    fit_begin: float
    fit_end: float
    shortened: bool
    radius: float


@dataclass(frozen=True, eq=False)
class Bifurcation:
    """A branch point (two daughters or more): its ``point`` index, ``position`` (3,) mm, ``radius``
    there (mm), the fit window asked for (``fit_from``, ``fit_to`` mm), the ``parent``'s and the
    ``daughters``' directions, ``parent_angles`` (degrees, per daughter, to the parent's continued
    direction: 0 straight on) and ``daughter_angles`` ((i, j, degrees) for every pair of daughters
    i < j, positions in ``daughters``)."""

    point: int
    position: np.ndarray
    radius: float
    fit_from: float
    fit_to: float
    parent: BranchDirection
    daughters: tuple[BranchDirection, ...]
    parent_angles: tuple[float, ...]
    daughter_angles: tuple[tuple[int, int, float], ...]

    def angle(self, i: int = 0, j: int = 1) -> float:
        """The angle between daughters i and j (positions in ``daughters``), degrees."""
        i, j = sorted((i, j))
        for first, second, value in self.daughter_angles:
            if (first, second) == (i, j):
                return value
        raise InputError(f"no daughters {i} and {j} at branch point {self.point} ({len(self.daughters)} daughters)")


def _direction(d: dict) -> BranchDirection:
    return BranchDirection(int(d["branch"]), np.asarray(d["direction"]), float(d["fit_begin"]), float(d["fit_end"]),
                           bool(d["shortened"]), float(d["radius"]))


def bifurcations(tree, fit_from: float = 1.0, fit_to: float = 3.0) -> list[Bifurcation]:
    """The branch points of ``tree`` with their directions and angles, in the tree's branch-point
    order. ``fit_from`` and ``fit_to``: the fit window in radii at the branch point (the defaults
    leave out the junction, where a centerline bends toward the branch point). InputError for a
    malformed tree, ``fit_from < 0`` or ``fit_to <= fit_from``."""
    found = _centerline.branch_point_angles(*_arrays(tree), float(fit_from), float(fit_to))
    return [Bifurcation(int(b["point"]), np.asarray(b["position"]), float(b["radius"]), float(b["fit_from"]),
                        float(b["fit_to"]), _direction(b["parent"]), tuple(_direction(d) for d in b["daughters"]),
                        tuple(float(a) for a in b["parent_angles"]),
                        tuple((int(i), int(j), float(a)) for i, j, a in b["daughter_angles"])) for b in found]


def _lattice_samples(tree, resolution: float | None) -> int:
    """About how many lattice samples the reconstruction evaluates, for the progress bar's
    threshold: each piece's length by its width, over the cell volume (0 for a malformed tree,
    whose problem the C++ call names)."""
    try:
        radius = np.asarray(tree.radius, dtype=float)
        points = np.asarray(tree.points, dtype=float)
        h = resolution or radius.min() / 4
        if not h > 0:
            return 0
        total = 0.0
        for run in tree.branches:
            run = np.asarray(run, dtype=np.int64)
            lengths = np.linalg.norm(np.diff(points[run], axis=0), axis=1)
            width = 2 * np.maximum(radius[run][:-1], radius[run][1:]) + 4 * h
            total += float(np.sum((lengths + width) * width**2)) / h**3
    except (IndexError, TypeError, ValueError):
        return 0
    return int(min(total, 2**62)) if np.isfinite(total) else 0


def reconstruct(tree, resolution: float | None = None, *, ends: str = "flat",
                max_evaluations: float = MAX_EVALUATIONS, progress: ProgressArg = None) -> TriangleSurface:
    """The tree's frusta and balls as one closed, 2-manifold, outward triangle surface (mm).

    ``resolution``: the lattice spacing, mm (None: the smallest radius / 4, where the thinnest
    vessel's volume comes out about 1.5 % small, falling as the square of the spacing); at most
    the smallest radius. ``ends``: ``"flat"`` (the end discs) or ``"round"`` (half-balls).
    ``max_evaluations`` bounds the work (lattice samples in the primitives' bounding boxes,
    summed): a tree that needs more is an InputError before any work. The enclosed volume and the
    area are ``surface.volume()`` and ``surface.area()``.
    """
    if resolution is not None and not (resolution > 0):
        raise InputError(f"resolution must be positive (mm) or None, got {resolution}")
    if ends not in ("flat", "round"):
        raise InputError(f"ends must be 'flat' or 'round', got {ends!r}")
    with progress_callback(progress, _lattice_samples(tree, resolution)) as callback:
        out = _centerline.reconstruct_tree(*_arrays(tree), float(resolution or 0.0), ends == "round",
                                           float(max_evaluations), callback)
    return TriangleSurface(out["points"], out["triangles"])
