"""File formats for structured grids: Plot3D, VTK XML structured (.vts, .vtm), CGNS and SU2;
airfoil coordinate files (Selig and Lednicer .dat); volume images (``read_volume``,
``write_volume``, ``read_dicom_series``: NIfTI, NRRD, MetaImage, DICOM series, numpy, .vti); triangle
surfaces. One module per format; the private modules _vtk_xml and _blocks serve the others.

``read_grid`` / ``write_grid`` pick the format from the file extension through a small registry
(grid_formats, as meshio does); each format also has its own functions::

    write_plot3d(path, grids, ascii=True, double=True, dim=None)   read_plot3d(path, dim=None)
    write_vts(path, grid, point_data=None, cell_data=None, ascii=False)   read_vts(path)
    write_vtm(path, grids, cell_data=None, point_data=None, ascii=False)   read_vtm(path)
    write_airfoil(path, airfoil, file_format="selig")   read_airfoil(path)
    write_cgns(path, grid, boundaries=None)   read_cgns(path) -> MultiBlockGrid   cgns_boundary_names(grid)
    write_su2(path, grid, boundaries=None)    (SU2 native mesh, through meshio)

Triangle surfaces (meshloom.surface.TriangleSurface): ``write_surface(path, surface)`` /
``read_surface(path)`` for .vtp (VTK PolyData), .stl, .ply, .obj, .vtk and .vtu. Centerline trees
(meshloom.centerline.CenterlineTree): ``write_centerlines(path, tree)`` / ``read_centerlines(path)``,
.vtp polylines with the point array ``Radius`` and the cell arrays ``BranchId`` and ``ParentBranchId``.

Bad or unreadable files raise ``meshloom.InputError`` with a message naming the problem.
"""
from __future__ import annotations

from .airfoil_dat import read_airfoil, write_airfoil
from .centerlines import read_centerlines, write_centerlines
from .cgns import cgns_boundary_names, read_cgns, write_cgns
from .grid_formats import formats, read_grid, register_format, write_grid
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
    "read_centerlines", "write_centerlines",
]
