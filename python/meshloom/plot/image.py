"""Pictures of images and surfaces, written as PNG files without a display.

- plot_mip: the maximum-intensity projection of a volume along one of its axes (matplotlib), with
  the outline of a segmentation's projection drawn in colour over it and the axes in mm.
- render_surface: a shaded picture of a triangle surface. The PyPI ``vtk`` wheel renders it
  offscreen through EGL when the machine has it (asked for directly: VTK's default window first
  tries an X display, which costs seconds where there is none); otherwise matplotlib draws it,
  after vertex-clustering decimation to at most ``max_triangles`` (matplotlib's 3-D polygons cost
  about 10 us each), lit by a Lambert term from a light over the viewer's shoulder.

Files are written to a temporary name beside the target and renamed, as everywhere in meshloom.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .._core import InputError
from ..image.volume import Volume
from ..surface.triangle_surface import TriangleSurface
from ._render import picture_path, render_options, render_png, render_with, saved_figure, surface_axes, vtk_polydata

__all__ = ["plot_mip", "draw_mip", "mip_figure", "render_surface"]

AXES = {"i": 0, "j": 1, "k": 2, 0: 0, 1: 1, 2: 2}  # a projection axis by name or number
OUTLINE_COLOUR = "#ff3030"
SURFACE_COLOUR = (0.85, 0.35, 0.3)


def draw_mip(ax, volume: Volume, mask=None, *, axis="k"):
    """Draw the maximum-intensity projection of ``volume`` along ``axis`` ("i", "j" or "k", or 0-2)
    on the matplotlib axes ``ax``, with the outline of ``mask``'s projection (a Volume or array of the
    same shape, nonzero = object) in colour; the axes are mm along the volume's other two index axes
    from its first voxel (the projection is taken in index space, so it is exact for any
    direction). Returns a function mapping physical points (n, 3) mm to the picture's (x, y)."""
    if not isinstance(volume, Volume):
        raise InputError(f"volume must be a meshloom.image.Volume, got {type(volume).__name__}")
    if axis not in AXES:
        raise InputError(f"axis must be 'i', 'j', 'k' or 0, 1, 2, got {axis!r}")
    a = AXES[axis]
    data = np.asarray(volume.data)
    numpy_axis = 2 - a  # data is [k, j, i]
    mip = data.max(axis=numpy_axis).astype(np.float64)
    outline = None
    if mask is not None:
        m = np.asarray(getattr(mask, "data", mask))
        if m.shape != data.shape:
            raise InputError(f"the mask's shape {m.shape} differs from the volume's {data.shape}")
        outline = (m != 0).any(axis=numpy_axis).astype(np.float64)
    # The two remaining index axes: rows are the slower one, columns the faster one.
    rows, cols = [b for b in (2, 1, 0) if b != a]
    spacing, size = np.asarray(volume.spacing), volume.size
    extent = (-0.5 * spacing[cols], (size[cols] - 0.5) * spacing[cols], (size[rows] - 0.5) * spacing[rows],
              -0.5 * spacing[rows])
    ax.imshow(mip, cmap="gray", extent=extent, interpolation="nearest", aspect="equal")
    if outline is not None and outline.any() and not outline.all():
        ys = (np.arange(size[rows])) * spacing[rows]
        xs = (np.arange(size[cols])) * spacing[cols]
        ax.contour(xs, ys, outline, levels=[0.5], colors=[OUTLINE_COLOUR], linewidths=1.0)
    names = "ijk"
    ax.set_xlabel(f"{names[cols]} (mm)")
    ax.set_ylabel(f"{names[rows]} (mm)")

    def to_picture(points) -> tuple[np.ndarray, np.ndarray]:
        ijk = volume.physical_to_index(np.asarray(points, dtype=np.float64).reshape(-1, 3))
        return ijk[:, cols] * spacing[cols], ijk[:, rows] * spacing[rows]

    return to_picture


def mip_figure(volume: Volume, *, axis="k"):
    """A matplotlib figure and axes sized for the maximum-intensity projection of ``volume`` along
    ``axis`` (6 inches high, the width following the picture's aspect)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = AXES.get(axis, 2)
    rows, cols = [b for b in (2, 1, 0) if b != a]
    spacing, size = np.asarray(volume.spacing), np.asarray(getattr(volume, "size", (1, 1, 1)))
    height = 6.0
    width = height * (size[cols] * spacing[cols]) / (size[rows] * spacing[rows])
    return plt.subplots(figsize=(min(max(width, 3.0), 16.0) + 1.0, height))


def plot_mip(volume: Volume, path, mask=None, *, axis="k", title: str | None = None, dpi: int = 120) -> Path:
    """Write the maximum-intensity projection of ``volume`` along ``axis`` ("i", "j" or "k", or 0-2)
    to the PNG ``path``, with the outline of ``mask``'s projection (a Volume or array of the same
    shape, nonzero = object) in colour (see draw_mip). Returns the path."""
    if not isinstance(volume, Volume):
        raise InputError(f"volume must be a meshloom.image.Volume, got {type(volume).__name__}")
    if axis not in AXES:
        raise InputError(f"axis must be 'i', 'j', 'k' or 0, 1, 2, got {axis!r}")
    path = picture_path(path)
    fig, ax = mip_figure(volume, axis=axis)
    with saved_figure(fig, path, dpi, bbox_inches="tight"):
        draw_mip(ax, volume, mask, axis=axis)
        ax.set_title(title or f"maximum-intensity projection along {'ijk'[AXES[axis]]}")
    return path


def _render_vtk(points, triangles, path: Path, size, azimuth, elevation, colour) -> None:
    from vtkmodules.vtkFiltersCore import vtkPolyDataNormals
    from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkRenderer

    normals = vtkPolyDataNormals()  # smooth shading; the surface is oriented outward already
    normals.SetInputData(vtk_polydata(points, triangles))
    normals.SplittingOff()  # one normal per vertex: smooth shading over the voxel steps
    normals.ConsistencyOff()
    mapper = vtkPolyDataMapper()
    mapper.SetInputConnection(normals.GetOutputPort())
    actor = vtkActor()
    actor.SetMapper(mapper)
    prop = actor.GetProperty()
    prop.SetColor(*colour)
    prop.SetSpecular(0.3)
    prop.SetSpecularPower(20)
    renderer = vtkRenderer()
    renderer.AddActor(actor)
    render_png(renderer, size, path, points.mean(axis=0), float(np.ptp(points, axis=0).max()), azimuth, elevation)


def _render_matplotlib(points, triangles, path: Path, size, azimuth, elevation, colour, max_triangles) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dpi = 100
    fig = plt.figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    with saved_figure(fig, path, dpi):
        surface_axes(fig, points, triangles, colour, azimuth, elevation, max_triangles)


def render_surface(surface: TriangleSurface, path, *, size=(800, 600), azimuth: float = -60.0,
                   elevation: float = 25.0, colour=SURFACE_COLOUR, backend: str = "auto",
                   max_triangles: int = 60_000) -> Path:
    """Write a shaded picture of ``surface`` (white background, the whole surface in view, seen from
    ``azimuth`` / ``elevation`` degrees, z up) to the PNG ``path``. ``backend``: "vtk" (offscreen
    EGL), "matplotlib", or "auto" (VTK when EGL is there, else matplotlib; a VTK failure falls back
    too). ``max_triangles``: matplotlib only, decimated beyond. Returns the path."""
    if not isinstance(surface, TriangleSurface):
        raise InputError(f"surface must be a meshloom.surface.TriangleSurface, got {type(surface).__name__}")
    if len(surface.triangles) == 0:
        raise InputError("the surface has no triangles: nothing to render")
    if not np.all(np.isfinite(surface.points)):
        raise InputError("the surface has non-finite points")
    width, height = render_options(backend, size, max_triangles)
    path = picture_path(path)
    colour = np.asarray(colour, dtype=np.float64)
    if colour.shape != (3,) or np.any(colour < 0) or np.any(colour > 1):
        raise InputError(f"colour must be (r, g, b) in [0, 1], got {colour!r}")
    # Only the used points: a decimated or cut surface may carry unused ones.
    used, triangles = np.unique(surface.triangles, return_inverse=True)
    points, triangles = surface.points[used], triangles.reshape(-1, 3)
    return render_with(backend, path,
                       lambda: _render_vtk(points, triangles, path, (width, height), azimuth, elevation, colour),
                       lambda: _render_matplotlib(points, triangles, path, (width, height), azimuth, elevation, colour,
                                                  int(max_triangles)))
