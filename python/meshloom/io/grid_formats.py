"""The registry of structured-grid formats behind ``read_grid`` / ``write_grid``: each format's
file extensions, reader (returning a list of StructuredGrid) and writer, as meshio keeps its
formats; ``register_format`` adds one."""
from __future__ import annotations

from pathlib import Path

from .._core import InputError
from .cgns import read_cgns, write_cgns
from .plot3d import read_plot3d, write_plot3d
from .su2 import write_su2
from .vtk_structured import read_vtm, read_vts, write_vtm, write_vts

__all__ = ["read_grid", "write_grid", "register_format", "formats"]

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
