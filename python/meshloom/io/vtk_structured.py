"""VTK XML structured grids: one block as .vts (vtkStructuredGrid), several as .vtm
(vtkMultiBlockDataSet) referencing one .vts per block in a folder beside it.

VTK numbers points with i running fastest and always stores 3 coordinates, so a block is written
as ``grid.as_3d()`` (planar grids get z = 0, two-index grids nk = 1) in Fortran order, with
WholeExtent "0 ni-1 0 nj-1 0 nk-1".

Reading gives back the grid we wrote: an index direction with a single point is dropped, so a
two-index grid (ni, nj, 1) comes back as (ni, nj, 3); a planar grid carries the field-data marker
``meshloom_planar`` and comes back as (ni, nj, 2). Files without the marker (from ParaView, say)
keep their 3 coordinates. Point and cell data come back in ``grid.metadata["point_data"]`` and
``grid.metadata["cell_data"]``, shaped like the points / cells (plus a trailing axis for
multi-component arrays).

The reader takes ASCII, inline base64 and appended (raw or base64) data, UInt32 or UInt64
headers, either byte order and zlib- or lzma-compressed arrays. The writer writes ASCII or inline
base64 with a UInt64 header, uncompressed.
"""
from __future__ import annotations

import re
from pathlib import Path, PurePosixPath
from xml.etree import ElementTree as ET

import numpy as np

from .._core import InputError
from ..files import read_bytes
from ..structured.grid import StructuredGrid
from ._blocks import as_blocks
from ._vtk_xml import NUMPY_TYPES, ArrayReader, data_array, parse_vtk_xml, read_extent, write_xml

__all__ = ["read_vtm", "read_vts", "write_vtm", "write_vts"]

_PLANAR = "meshloom_planar"


# --------------------------------------------------------------------------------------- writing

def write_vts(path, grid, point_data: dict | None = None, cell_data: dict | None = None,
              ascii: bool = False) -> None:
    """Write one block as a VTK XML StructuredGrid file.

    ``point_data`` / ``cell_data`` map names to arrays shaped like the grid's points
    (ni, nj[, nk]) or cells (ni-1, nj-1[, nk-1]), with an optional trailing axis of components
    (e.g. quality fields). ``ascii`` writes text, otherwise inline base64 binary.
    """
    blocks = as_blocks(grid)
    if len(blocks) != 1:
        raise InputError(f"a .vts file holds one block, got {len(blocks)}; use write_vtm")
    grid = blocks[0]
    points = grid.as_3d()
    ni, nj, nk = points.shape[:3]
    extent = f"0 {ni - 1} 0 {nj - 1} 0 {nk - 1}"
    root = ET.Element("VTKFile", type="StructuredGrid", version="1.0", byte_order="LittleEndian",
                      header_type="UInt64")
    dataset = ET.SubElement(root, "StructuredGrid", WholeExtent=extent)
    if not grid.is_volume and grid.dim == 2:
        field = ET.SubElement(dataset, "FieldData")
        data_array(field, _PLANAR, np.array([1], dtype=np.int32), ascii, NumberOfTuples="1")
    piece = ET.SubElement(dataset, "Piece", Extent=extent)
    cell_shape = tuple(n - 1 for n in grid.index_shape)
    for tag, arrays, shape, what in (("PointData", point_data, grid.index_shape, "point"),
                                     ("CellData", cell_data, cell_shape, "cell")):
        section = ET.SubElement(piece, tag)
        for name, array in (arrays or {}).items():
            data_array(section, str(name), _vtk_order(array, shape, f"{what} data '{name}' of grid '{grid.name}'"),
                        ascii)
    data_array(ET.SubElement(piece, "Points"), "Points", _vtk_order(points, (ni, nj, nk), "points"), ascii)
    write_xml(path, root)


def _vtk_order(array, shape: tuple[int, ...], what: str) -> np.ndarray:
    """An array indexed [i, j(, k)(, component)] as VTK's (tuples, components), i fastest."""
    try:
        array = np.asarray(array)
    except Exception as exc:
        raise InputError(f"{what} is not an array: {exc}") from None
    if array.dtype == bool:
        array = array.astype(np.uint8)
    if array.dtype.newbyteorder("<") not in NUMPY_TYPES:
        raise InputError(f"{what} must hold numbers of a VTK type (int8 to uint64, float32, float64), "
                         f"got dtype {array.dtype}")
    k = len(shape)
    if array.shape[:k] != tuple(shape) or array.ndim > k + 1:
        dims = ", ".join(str(n) for n in shape)
        raise InputError(f"{what} must have shape ({dims}) or ({dims}, ncomp), got {array.shape}")
    components = array.shape[k] if array.ndim == k + 1 else 1
    if components < 1:
        raise InputError(f"{what} has no components (shape {array.shape})")
    flat = np.transpose(array.reshape(tuple(shape) + (components,)), tuple(range(k - 1, -1, -1)) + (k,))
    return np.ascontiguousarray(flat.reshape(-1, components), dtype=array.dtype.newbyteorder("<"))


def write_vtm(path, grids, cell_data=None, point_data=None, ascii: bool = False) -> None:
    """Write blocks as a .vtm file plus one .vts per block in the folder named after it
    (``case.vtm`` -> ``case/<block name>.vts``).

    ``cell_data`` / ``point_data`` are either one dict per block (as for write_vts; None for a
    block without) or one dict mapping a name to a list holding an array per block.
    """
    blocks = as_blocks(grids)
    path = Path(path)
    cells, points = _per_block(cell_data, len(blocks), "cell_data"), _per_block(point_data, len(blocks), "point_data")
    folder = path.parent / path.stem
    if folder == path:
        raise InputError(f"cannot write {path}: the name needs an extension (.vtm) to name the block folder")
    try:
        folder.mkdir(exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create folder {folder} for the blocks of {path}: {exc.strerror or exc}") from None
    root = ET.Element("VTKFile", type="vtkMultiBlockDataSet", version="1.0", byte_order="LittleEndian",
                      header_type="UInt64")
    multiblock = ET.SubElement(root, "vtkMultiBlockDataSet")
    used = set()
    for n, block in enumerate(blocks):
        stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", block.name).strip("._") or "block"
        if stem.lower() in used:
            stem = f"{stem}_{n}"
        used.add(stem.lower())
        write_vts(folder / f"{stem}.vts", block, point_data=points[n], cell_data=cells[n], ascii=ascii)
        ET.SubElement(multiblock, "DataSet", index=str(n), name=block.name,
                      file=str(PurePosixPath(folder.name) / f"{stem}.vts"))
    write_xml(path, root)


def _per_block(data, nblocks: int, what: str) -> list:
    if data is None:
        return [None] * nblocks
    if isinstance(data, dict):
        out = [{} for _ in range(nblocks)]
        for name, arrays in data.items():
            if not isinstance(arrays, (list, tuple)) or len(arrays) != nblocks:
                raise InputError(f"{what}['{name}'] must be a list of {nblocks} arrays, one per block")
            for n, array in enumerate(arrays):
                out[n][name] = array
        return out
    if isinstance(data, (list, tuple)) and len(data) == nblocks and all(d is None or isinstance(d, dict) for d in data):
        return list(data)
    raise InputError(f"{what} must be a list of {nblocks} dicts (one per block) or a dict of per-block lists")


# --------------------------------------------------------------------------------------- reading

def read_vts(path) -> StructuredGrid:
    """The block (one Piece) of a .vts file, named after the file; see the module notes for the
    shape of the points and where point and cell data go."""
    return _read_vts(path, Path(path).stem)


def read_vtm(path) -> list[StructuredGrid]:
    """The blocks of a .vtm file, in document order, named as in the file."""
    path = Path(path)
    root = parse_vtk_xml(read_bytes(path, "VTK multi-block"), path)[0]
    if root.get("type") != "vtkMultiBlockDataSet":
        raise InputError(f"{path}: not a VTK multi-block file (type={root.get('type')!r})")
    grids = []
    for n, dataset in enumerate(root.iter("DataSet")):
        file = dataset.get("file")
        if not file:
            continue  # an empty block
        if not file.lower().endswith(".vts"):
            raise InputError(f"{path}: block {n} is {file}; only .vts (structured) blocks are supported")
        grids.append(_read_vts(path.parent / file, dataset.get("name") or Path(file).stem))
    if not grids:
        raise InputError(f"{path}: the multi-block file references no blocks")
    return grids


def _read_vts(path, name: str) -> StructuredGrid:
    root, appended = parse_vtk_xml(read_bytes(path, "VTK structured grid"), path)
    if root.get("type") != "StructuredGrid":
        raise InputError(f"{path}: not a VTK StructuredGrid file (type={root.get('type')!r})")
    reader = ArrayReader(root, appended, path)
    dataset = root.find("StructuredGrid")
    pieces = [] if dataset is None else dataset.findall("Piece")
    if len(pieces) != 1:
        raise InputError(f"{path}: expected one Piece, found {len(pieces)}")
    piece = pieces[0]
    extent = read_extent(piece.get("Extent") or dataset.get("WholeExtent"), path)
    shape = tuple(extent[2 * a + 1] - extent[2 * a] + 1 for a in range(3))
    points_array = piece.find("Points/DataArray")
    if points_array is None:
        raise InputError(f"{path}: the Piece has no Points")
    points = _from_vtk_order(reader.read(points_array, int(np.prod(shape))), shape)
    if points.shape[-1] != 3:
        raise InputError(f"{path}: Points must have 3 components, got {points.shape[-1]}")
    planar = dataset.find(f"FieldData/DataArray[@Name='{_PLANAR}']") is not None
    cell_shape = tuple(max(n - 1, 1) for n in shape)
    if sum(n > 1 for n in shape) < 2:
        raise InputError(f"{path}: the grid has {' x '.join(map(str, shape))} points; "
                         "a structured grid needs at least 2 points in two index directions")
    squeeze = tuple(a for a in range(3) if shape[a] == 1)
    data = {}
    for tag, fshape in (("PointData", shape), ("CellData", cell_shape)):
        data[tag] = {}
        for element in piece.findall(f"{tag}/DataArray"):
            values = _from_vtk_order(reader.read(element, int(np.prod(fshape))), fshape)
            values = values.squeeze(axis=squeeze) if squeeze else values
            label = element.get("Name", f"array{len(data[tag])}")
            data[tag][label] = values[..., 0] if values.shape[-1] == 1 else values
    points = points.squeeze(axis=squeeze) if squeeze else points
    if planar and points.ndim == 3:
        points = points[..., :2]
    metadata = {"point_data": data["PointData"], "cell_data": data["CellData"]}
    try:
        return StructuredGrid(points.astype(np.float64), name=name, metadata=metadata)
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


def _from_vtk_order(values: np.ndarray, shape: tuple[int, int, int]) -> np.ndarray:
    """VTK's (tuples, components), i fastest, as [i, j, k, component]."""
    ni, nj, nk = shape
    return values.reshape(nk, nj, ni, -1).transpose(2, 1, 0, 3)


