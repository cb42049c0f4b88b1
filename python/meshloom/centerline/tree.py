"""The centerline tree of a vessel (chapter 7.3), the type every centerline function takes or gives.

``points`` (n, 3) float64 center points in patient space (mm) and ``radius`` (n,) the vessel radius
at each (mm); ``branches`` one int64 array of point indices per branch, from the root side outward;
``parent`` (nb,) int64 the branch each one leaves (-1 for the root). The branches of a branch point
share its point: each daughter's first index is its parent's last, so the polylines of a bifurcation
meet at one point (trifurcations and more are allowed). The root branch starts at the tree's root
end (the seed of an image, the largest open end of a surface). C++: meshloom/centerline/tree.hpp.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._core import centerline as _centerline
from ..progress import ProgressArg
from ..surface.triangle_surface import TriangleSurface
from .reconstruct import FIT_FROM, FIT_TO, MAX_EVALUATIONS, Bifurcation, SegmentTable
from .reconstruct import bifurcations as _bifurcations, reconstruct as _reconstruct, segments as _segments

__all__ = ["BranchPoint", "CenterlineTree", "RADIUS", "BRANCH_ID", "PARENT_BRANCH_ID"]

# The array names of a tree in VTK (to_vtk, meshloom.io.write_centerlines): the contract with
# ParaView and VMTK scripts.
RADIUS, BRANCH_ID, PARENT_BRANCH_ID = "Radius", "BranchId", "ParentBranchId"


@dataclass(frozen=True)
class BranchPoint:
    """Where branches meet: the point index, the branch arriving there and the branches leaving."""

    point: int
    parent: int
    daughters: tuple[int, ...]


@dataclass
class CenterlineTree:
    """Center points with radii and the branches between ends and branch points (see the module
    documentation). InputError naming the problem for a malformed tree: shapes, non-finite values,
    radii <= 0, a branch of fewer than 2 points or with indices out of range, not exactly one root,
    a daughter that does not start at its parent's last point, a point shared elsewhere than at a
    branch point. ``info`` carries what made the tree (parameters, timings, notes)."""

    points: np.ndarray
    radius: np.ndarray
    branches: list[np.ndarray]
    parent: np.ndarray
    info: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        # Checked as given (a fractional index is an error, not truncated), then stored as float64 / int64.
        bps, ends = _centerline.validate_tree(self.points, self.radius, self.branches, self.parent)
        self.points = np.ascontiguousarray(self.points, dtype=np.float64)
        self.radius = np.ascontiguousarray(self.radius, dtype=np.float64)
        self.branches = [np.ascontiguousarray(b, dtype=np.int64) for b in self.branches]
        self.parent = np.ascontiguousarray(self.parent, dtype=np.int64)
        self._branch_points = tuple(BranchPoint(int(p), int(b), tuple(int(d) for d in ds)) for p, b, ds in bps)
        self._end_points = np.asarray(ends, dtype=np.int64)

    @property
    def branch_points(self) -> tuple[BranchPoint, ...]:
        """The branch points, ordered by the arriving branch."""
        return self._branch_points

    @property
    def end_points(self) -> np.ndarray:
        """int64 point indices of the ends: the root's start first, then each leaf branch's last point."""
        return self._end_points

    @property
    def root(self) -> int:
        """The index of the root branch."""
        return int(np.flatnonzero(self.parent < 0)[0])

    def branch_lines(self) -> list[np.ndarray]:
        """Each branch's points, float64 (m, 3), in branch order."""
        return [self.points[b] for b in self.branches]

    def branch_radii(self) -> list[np.ndarray]:
        """Each branch's radii, float64 (m,), in branch order."""
        return [self.radius[b] for b in self.branches]

    def segments(self) -> SegmentTable:
        """The segment table: per branch its length, tortuosity, radii, volume and lateral area
        (meshloom.centerline.reconstruct.segments)."""
        return _segments(self)

    def bifurcations(self, fit_from: float = FIT_FROM, fit_to: float = FIT_TO) -> list[Bifurcation]:
        """Per branch point the fitted directions and the angles between them, degrees
        (meshloom.centerline.reconstruct.bifurcations)."""
        return _bifurcations(self, fit_from, fit_to)

    def reconstruct(self, resolution: float | None = None, *, ends: str = "flat",
                    max_evaluations: float = MAX_EVALUATIONS, progress: ProgressArg = None) -> TriangleSurface:
        """The tree's truncated cones as one closed, 2-manifold, outward surface, mm
        (meshloom.centerline.reconstruct.reconstruct)."""
        return _reconstruct(self, resolution, ends=ends, max_evaluations=max_evaluations, progress=progress)

    def to_vtk(self):
        """The tree as a vtkPolyData (needs the vtk package): one polyline per branch, the polylines
        of a branch point sharing it, point array ``Radius`` (mm), cell arrays ``BranchId`` and
        ``ParentBranchId`` (-1 for the root), as meshloom.io.write_centerlines writes it."""
        try:
            from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
            from vtkmodules.vtkCommonCore import vtkPoints
            from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
        except ImportError as exc:
            raise ImportError("CenterlineTree.to_vtk needs the vtk package (pip install vtk); "
                              "meshloom.io.write_centerlines writes the .vtp without it") from exc
        points = vtkPoints()
        points.SetData(numpy_to_vtk(self.points, deep=True))
        lines = vtkCellArray()
        offsets = np.concatenate([[0], np.cumsum([len(b) for b in self.branches])]).astype(np.int64)
        lines.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True),
                      numpy_to_vtkIdTypeArray(np.concatenate(self.branches).astype(np.int64), deep=True))
        poly = vtkPolyData()
        poly.SetPoints(points)
        poly.SetLines(lines)
        for data, name, values in ((poly.GetPointData(), RADIUS, self.radius),
                                   (poly.GetCellData(), BRANCH_ID, np.arange(len(self.branches), dtype=np.int32)),
                                   (poly.GetCellData(), PARENT_BRANCH_ID, self.parent.astype(np.int32))):
            array = numpy_to_vtk(np.ascontiguousarray(values), deep=True)
            array.SetName(name)
            data.AddArray(array)
        poly.GetPointData().SetActiveScalars(RADIUS)
        return poly

    def __repr__(self) -> str:
        return (f"CenterlineTree({len(self.points)} points, {len(self.branches)} branches, "
                f"{len(self.branch_points)} branch points, {len(self.end_points)} ends)")
