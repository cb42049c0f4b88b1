"""Centerline files: a CenterlineTree as VTK XML PolyData (.vtp), one polyline per branch.

    write_centerlines(path, tree, point_data=None, cell_data=None)   read_centerlines(path) -> CenterlineTree

The names are the contract between meshloom's steps (and ParaView, VMTK scripts): point array
``Radius`` (mm), cell array ``BranchId`` (the branch's index), and ``ParentBranchId`` (-1 for the
root). The polylines of a branch point share its point: a daughter's first point id is its
parent's last. Reading takes files that carry no ``ParentBranchId`` too: each branch's parent is
then the branch that ends where it starts (exactly one branch may start at no other's end: the
root), and a radius array named ``MaximumInscribedSphereRadius`` (VMTK's) serves when there is no
``Radius``.
"""
from __future__ import annotations

from xml.etree import ElementTree as ET

import numpy as np

from .._core import InputError
from ..centerline.tree import BRANCH_ID, PARENT_BRANCH_ID, RADIUS, CenterlineTree
from ._vtk_xml import checked_arrays, data_array, polydata_element, read_attributes, read_polydata_piece, write_xml

__all__ = ["write_centerlines", "read_centerlines", "RADIUS", "BRANCH_ID", "PARENT_BRANCH_ID"]

_VMTK_RADIUS = "MaximumInscribedSphereRadius"


def write_centerlines(path, tree: CenterlineTree, point_data: dict | None = None, cell_data: dict | None = None,
                      ascii: bool = False) -> None:
    """Write ``tree`` as VTK XML PolyData lines (inline base64 binary unless ``ascii``), with
    ``Radius``, ``BranchId`` and ``ParentBranchId`` and any further point data (one value per
    tree point) or cell data (one per branch)."""
    if not isinstance(tree, CenterlineTree):
        raise InputError(f"tree must be a meshloom.centerline.CenterlineTree, got {type(tree).__name__}")
    points = checked_arrays(point_data, len(tree.points), "point")
    cells = checked_arrays(cell_data, len(tree.branches), "cell")
    for name in (RADIUS, BRANCH_ID, PARENT_BRANCH_ID):
        if name in points or name in cells:
            raise InputError(f"'{name}' is written from the tree itself; give the extra array another name")
    points = {RADIUS: tree.radius.astype("<f8"), **points}
    cells = {BRANCH_ID: np.arange(len(tree.branches), dtype="<i4"), PARENT_BRANCH_ID: tree.parent.astype("<i4"),
             **cells}
    root, piece = polydata_element(tree.points, {"Lines": len(tree.branches)}, points, cells, ascii)
    lines = ET.SubElement(piece, "Lines")
    data_array(lines, "connectivity", np.concatenate(tree.branches).astype("<i8"), ascii)
    data_array(lines, "offsets", np.cumsum([len(b) for b in tree.branches]).astype("<i8"), ascii)
    write_xml(path, root)


def read_centerlines(path) -> CenterlineTree:
    """The CenterlineTree of a .vtp file of polylines (see the module documentation): InputError
    naming the problem for a file that is not PolyData lines, lacks a radius array, or whose lines
    do not form one tree. The other point and cell arrays go to ``tree.info["point_data"]`` and
    ``tree.info["cell_data"]``."""
    piece, reader = read_polydata_piece(path)
    try:
        npoints, nlines = int(piece.get("NumberOfPoints", "0")), int(piece.get("NumberOfLines", "0"))
    except ValueError:
        raise InputError(f"{path}: bad NumberOfPoints or NumberOfLines") from None
    if nlines <= 0 or npoints <= 0:
        raise InputError(f"{path}: the file holds no polylines; a centerline file has one per branch")
    points_element = piece.find("Points/DataArray")
    conn = piece.find("Lines/DataArray[@Name='connectivity']")
    offsets = piece.find("Lines/DataArray[@Name='offsets']")
    if points_element is None or conn is None or offsets is None:
        raise InputError(f"{path}: the Piece needs Points and Lines (connectivity, offsets)")
    points = reader.read(points_element, npoints).astype(np.float64)
    ends = reader.read(offsets, nlines).ravel().astype(np.int64)
    if np.any(np.diff(np.concatenate([[0], ends])) <= 0):
        raise InputError(f"{path}: the line offsets must increase")
    ids = reader.read(conn, int(ends[-1])).ravel().astype(np.int64)
    branches = np.split(ids, ends[:-1])
    point_data, cell_data = read_attributes(piece, reader, npoints, nlines)
    radius = point_data.pop(RADIUS, None)
    if radius is None:
        radius = point_data.pop(_VMTK_RADIUS, None)
    if radius is None:
        raise InputError(f"{path}: no point array '{RADIUS}' (or '{_VMTK_RADIUS}') with the vessel radius")
    cell_data.pop(BRANCH_ID, None)
    parent = cell_data.pop(PARENT_BRANCH_ID, None)
    parent = _parents_from_ends(branches, path) if parent is None else np.asarray(parent, dtype=np.int64)
    try:
        return CenterlineTree(points, np.asarray(radius, dtype=np.float64), branches, parent,
                              info={"point_data": point_data, "cell_data": cell_data})
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


def _parents_from_ends(branches: list[np.ndarray], path) -> np.ndarray:
    """Each branch's parent: the branch ending at its first point (-1 when none ends there)."""
    last = {}
    for n, run in enumerate(branches):
        if len(run) and int(run[-1]) in last:
            raise InputError(f"{path}: branches {last[int(run[-1])]} and {n} end at the same point; "
                             f"without '{PARENT_BRANCH_ID}' a branch point must end one branch only")
        if len(run):
            last[int(run[-1])] = n
    return np.array([last.get(int(run[0]), -1) if len(run) else -1 for run in branches], dtype=np.int64)
