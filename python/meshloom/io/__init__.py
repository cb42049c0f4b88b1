"""File formats for structured grids: Plot3D, VTK XML structured (.vts, .vtm), CGNS and SU2;
airfoil coordinate files (Selig and Lednicer .dat); volume images (``read_volume``,
``write_volume``, ``read_dicom_series`` from meshloom.image: NIfTI, NRRD, MetaImage, DICOM, numpy, .vti).

``read_grid`` / ``write_grid`` pick the format from the file extension through a small registry
(as meshio does); each format also has its own functions::

    write_plot3d(path, grids, ascii=True, double=True, dim=None)   read_plot3d(path, dim=None)
    write_vts(path, grid, point_data=None, cell_data=None, ascii=False)   read_vts(path)
    write_vtm(path, grids, cell_data=None, point_data=None, ascii=False)   read_vtm(path)
    write_airfoil(path, airfoil, file_format="selig")   read_airfoil(path)
    write_cgns(path, grid, boundaries=None)   read_cgns(path) -> MultiBlockGrid   cgns_boundary_names(grid)
    write_su2(path, grid, boundaries=None)    (SU2 native mesh, through meshio)

Triangle surfaces (meshloom.surface.TriangleSurface): ``write_surface(path, surface)`` /
``read_surface(path)`` for .vtp (VTK PolyData), .stl, .ply, .obj, .vtk and .vtu.

Bad or unreadable files raise ``meshloom.InputError`` with a message naming the problem.
"""
from __future__ import annotations

from pathlib import Path

from .._core import InputError
from .airfoil_dat import read_airfoil, write_airfoil
from .cgns import cgns_boundary_names, read_cgns, write_cgns
from .plot3d import read_plot3d, write_plot3d
from .su2 import su2_markers, write_su2
from .surfaces import SURFACE_EXTENSIONS, read_surface, read_vtp, write_surface, write_vtp
from .volumes import VOLUME_EXTENSIONS, read_dicom_series, read_volume, volume_format, write_volume
from .vtk_structured import read_vtm, read_vts, write_vtm, write_vts

__all__ = [
    "read_grid", "write_grid", "register_format", "formats",
    "read_plot3d", "write_plot3d", "read_vts", "write_vts", "read_vtm", "write_vtm",
    "read_airfoil", "write_airfoil",
    "read_cgns", "write_cgns", "cgns_boundary_names", "write_su2", "su2_markers",
    "read_volume", "write_volume", "read_dicom_series", "volume_format", "VOLUME_EXTENSIONS",
    "read_surface", "write_surface", "read_vtp", "write_vtp", "SURFACE_EXTENSIONS",
]

# format name -> (extensions, reader returning list[StructuredGrid], writer(path, grids, **kw))
formats: dict[str, tuple[tuple[str, ...], object, object]] = {}
_extensions: dict[str, str] = {}


def register_format(name: str, extensions, reader, writer) -> None:
    """Make ``read_grid`` / ``write_grid`` handle ``extensions`` (".x", ...) with these functions.
    ``reader(path)`` returns a list of StructuredGrid; ``writer(path, grids, **kw)``."""
    extensions = tuple(e.lower() for e in extensions)
    formats[name] = (extensions, reader, writer)
    for ext in extensions:
        _extensions[ext] = name


register_format("plot3d", (".x", ".xyz", ".p3d", ".g"), read_plot3d, write_plot3d)
register_format("vts", (".vts",), lambda path: [read_vts(path)], write_vts)
register_format("vtm", (".vtm",), read_vtm, write_vtm)
register_format("cgns", (".cgns",), lambda path: read_cgns(path).blocks, write_cgns)


def _no_su2_reader(path):
    raise InputError(f"cannot read {path}: SU2 files hold unstructured meshes; use meshio.read")


register_format("su2", (".su2",), _no_su2_reader, write_su2)


def _format(path, file_format):
    if file_format is not None:
        if file_format not in formats:
            raise InputError(f"unknown file format {file_format!r} (known: {', '.join(sorted(formats))})")
        return file_format
    ext = Path(path).suffix.lower()
    if ext not in _extensions:
        known = ", ".join(sorted(_extensions))
        raise InputError(f"cannot tell the format of {path} from its extension {ext!r} (known: {known}); "
                         "pass file_format=")
    return _extensions[ext]


def read_grid(path, file_format: str | None = None, **kw) -> list:
    """The blocks in ``path`` as a list of StructuredGrid (a .vts gives a list of one)."""
    return formats[_format(path, file_format)][1](path, **kw)


def write_grid(path, grids, file_format: str | None = None, **kw) -> None:
    """Write ``grids`` (a StructuredGrid, a list of them or a MultiBlockGrid) in the format of the
    extension; ``kw`` goes to the format's writer (e.g. ascii=False for Plot3D)."""
    formats[_format(path, file_format)][2](path, grids, **kw)
