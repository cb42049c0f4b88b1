"""meshloom: structured CFD grids and image-based vascular meshes.

The algorithms are C++ (``meshloom._core``); this package gives them a numpy API, file formats,
pictures and the ``meshloom`` command. Areas: structured, airfoil, cascade, image, surface (and
centerline, volume, partition to come); io holds every file format, plot the pictures, examples
the lecture examples and phantoms, pipeline the end-to-end runs, cli the command.
"""
from __future__ import annotations

from pathlib import Path

from ._core import InputError, MeshingError

__version__ = "0.1.0"

__all__ = ["InputError", "MeshingError", "__version__", "cmake_prefix", "structured", "airfoil", "cascade", "image",
           "surface", "io"]


def cmake_prefix() -> str:
    """The folder to put on CMAKE_PREFIX_PATH so that ``find_package(meshloom CONFIG)`` finds
    the installed C++ library, headers and CMake package."""
    return str(Path(__file__).resolve().parent)


# The areas and the file formats; examples, plot, pipeline and cli are imported where they are used.
from . import airfoil, cascade, image, io, structured, surface  # noqa: E402  (they need the names above)
