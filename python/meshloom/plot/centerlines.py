"""Pictures of centerline trees, written as PNG files without a display.

- plot_centerlines_mip: the maximum-intensity projection of the image (see plot.image.draw_mip)
  with the centerlines drawn over it, coloured by the vessel radius (mm, with a colour bar), the
  branch points marked and each saccular aneurysm the extraction found (``tree.info["sacs"]``)
  circled.
- render_centerlines: the vessel surface, translucent, with the centerlines inside it coloured by
  radius, a sphere at each branch point and a wire sphere around each sac (VTK offscreen through
  EGL when the wheel has it, matplotlib otherwise, as render_surface).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .._core import InputError
from ..centerline.tree import CenterlineTree
from ..image.volume import Volume
from ..surface.triangle_surface import TriangleSurface
from ._render import (picture_path, render_options, render_png, render_with, saved_figure, surface_axes, view_direction,
                      vtk_polydata)
from .image import AXES, SURFACE_COLOUR, draw_mip, mip_figure

__all__ = ["plot_centerlines_mip", "render_centerlines", "RADIUS_COLOURS"]

RADIUS_COLOURS = "viridis"  # the colour map of the radius, thin (dark) to wide (yellow)
BRANCH_POINT_COLOUR = "#ff3030"
SAC_COLOUR = "#19d3ff"  # cyan: no radius of the viridis scale has it


def _sacs(tree: CenterlineTree) -> list[tuple[np.ndarray, float]]:
    """(centre, radius) of each saccular aneurysm the extraction reported (meshloom.centerline.sacs)."""
    found = (tree.info.get("sacs") or {}).get("sacs", [])
    return [(np.asarray(s["centre_mm"], dtype=np.float64), float(s["radius_mm"])) for s in found]


def _check_tree(tree) -> CenterlineTree:
    if not isinstance(tree, CenterlineTree):
        raise InputError(f"tree must be a meshloom.centerline.CenterlineTree, got {type(tree).__name__}")
    return tree


def _segments(tree: CenterlineTree) -> tuple[np.ndarray, np.ndarray]:
    """(pieces (m, 2, 3), radius at each piece's middle (m,)) of every branch's polyline."""
    pieces, radius = [], []
    for run in tree.branches:
        p, r = tree.points[run], tree.radius[run]
        pieces.append(np.stack([p[:-1], p[1:]], axis=1))
        radius.append(0.5 * (r[:-1] + r[1:]))
    return np.concatenate(pieces), np.concatenate(radius)


def plot_centerlines_mip(volume: Volume, tree: CenterlineTree, path, mask=None, *, axis="k",
                         title: str | None = None, dpi: int = 120) -> Path:
    """Write the maximum-intensity projection of ``volume`` along ``axis`` with ``tree``'s
    centerlines over it, coloured by radius (mm, colour bar), its branch points marked and, given
    ``mask``, the outline of the segmentation. Returns the path."""
    from matplotlib.collections import LineCollection

    tree = _check_tree(tree)
    path = picture_path(path)
    fig, ax = mip_figure(volume, axis=axis)
    with saved_figure(fig, path, dpi, bbox_inches="tight"):
        to_picture = draw_mip(ax, volume, mask, axis=axis)
        pieces, radius = _segments(tree)
        x, y = to_picture(pieces.reshape(-1, 3))
        lines = LineCollection(np.stack([x, y], axis=-1).reshape(-1, 2, 2), cmap=RADIUS_COLOURS, linewidths=2.0)
        lines.set_array(radius)
        ax.add_collection(lines)
        fig.colorbar(lines, ax=ax, label="radius (mm)", shrink=0.8)
        if tree.branch_points:
            bx, by = to_picture(tree.points[[bp.point for bp in tree.branch_points]])
            ax.scatter(bx, by, s=30, facecolors="none", edgecolors=BRANCH_POINT_COLOUR, linewidths=1.5, zorder=3,
                       label="branch points")
        for n, (centre, radius) in enumerate(_sacs(tree)):
            from matplotlib.patches import Circle

            (cx,), (cy,) = to_picture(centre[None])
            # the picture's axes are mm, so the sac's radius draws as it is
            ax.add_patch(Circle((cx, cy), radius, fill=False, edgecolor=SAC_COLOUR, linewidth=1.5, linestyle="--",
                                zorder=3, label="saccular aneurysm" if n == 0 else None))
        if tree.branch_points or _sacs(tree):
            ax.legend(loc="lower right", fontsize=8)
        ax.set_title(title or f"centerlines over the maximum-intensity projection along {'ijk'[AXES[axis]]}")
    return path


def _render_vtk(surface: TriangleSurface, tree: CenterlineTree, path: Path, size, azimuth, elevation,
                opacity: float) -> None:
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkFiltersCore import vtkPolyDataNormals, vtkTubeFilter
    from vtkmodules.vtkFiltersSources import vtkSphereSource
    from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkRenderer

    renderer = vtkRenderer()
    normals = vtkPolyDataNormals()
    normals.SetInputData(vtk_polydata(surface.points, surface.triangles))
    normals.SplittingOff()
    normals.ConsistencyOff()
    wall = vtkActor()
    wall.SetMapper(vtkPolyDataMapper())
    wall.GetMapper().SetInputConnection(normals.GetOutputPort())
    wall.GetProperty().SetColor(*SURFACE_COLOUR)
    wall.GetProperty().SetOpacity(opacity)
    renderer.AddActor(wall)
    lines = vtk_polydata(tree.points, lines=tree.branches)
    radius = numpy_to_vtk(np.ascontiguousarray(tree.radius), deep=True)
    radius.SetName("Radius")
    lines.GetPointData().SetScalars(radius)
    tube = vtkTubeFilter()  # thin tubes: lines of one pixel vanish on a large picture
    tube.SetInputData(lines)
    tube.SetRadius(0.12 * float(np.median(tree.radius)))
    tube.SetNumberOfSides(8)
    axis_mapper = vtkPolyDataMapper()
    axis_mapper.SetInputConnection(tube.GetOutputPort())
    axis_mapper.SetScalarRange(float(tree.radius.min()), float(tree.radius.max()))
    axis_mapper.SetScalarModeToUsePointData()
    axes = vtkActor()
    axes.SetMapper(axis_mapper)
    renderer.AddActor(axes)
    for bp in tree.branch_points:
        sphere = vtkSphereSource()
        sphere.SetCenter(*tree.points[bp.point])
        sphere.SetRadius(0.35 * float(tree.radius[bp.point]))
        marker = vtkActor()
        marker.SetMapper(vtkPolyDataMapper())
        marker.GetMapper().SetInputConnection(sphere.GetOutputPort())
        marker.GetProperty().SetColor(1.0, 0.19, 0.19)
        renderer.AddActor(marker)
    for centre, radius in _sacs(tree):
        sphere = vtkSphereSource()
        sphere.SetCenter(*centre)
        sphere.SetRadius(radius)
        sphere.SetThetaResolution(24)
        sphere.SetPhiResolution(12)
        sac = vtkActor()
        sac.SetMapper(vtkPolyDataMapper())
        sac.GetMapper().SetInputConnection(sphere.GetOutputPort())
        sac.GetProperty().SetRepresentationToWireframe()
        sac.GetProperty().SetColor(0.1, 0.83, 1.0)
        renderer.AddActor(sac)
    points = surface.points
    render_png(renderer, size, path, points.mean(axis=0), float(np.ptp(points, axis=0).max()), azimuth, elevation)


def _render_matplotlib(surface: TriangleSurface, tree: CenterlineTree, path: Path, size, azimuth, elevation,
                       opacity: float, max_triangles: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    dpi = 100
    fig = plt.figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    with saved_figure(fig, path, dpi):
        ax = surface_axes(fig, surface.points, surface.triangles, SURFACE_COLOUR, azimuth, elevation, max_triangles,
                          two_sided=True, opacity=opacity)
        pieces, radius = _segments(tree)
        lines = Line3DCollection(pieces, cmap=RADIUS_COLOURS, linewidths=2.0)
        lines.set_array(radius)
        ax.add_collection3d(lines)
        if tree.branch_points:
            b = tree.points[[bp.point for bp in tree.branch_points]]
            ax.scatter(b[:, 0], b[:, 1], b[:, 2], s=40, color=BRANCH_POINT_COLOUR, depthshade=False)
        across = np.linalg.svd(view_direction(azimuth, elevation)[None])[2][1:]  # two directions across the view
        turn = np.linspace(0, 2 * np.pi, 73)
        for centre, sac_radius in _sacs(tree):  # a ring of the sac's radius around its centre, across the view
            ring = centre + sac_radius * (np.cos(turn)[:, None] * across[0] + np.sin(turn)[:, None] * across[1])
            ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], color=SAC_COLOUR, linewidth=1.5, linestyle="--")
        fig.colorbar(lines, ax=ax, label="radius (mm)", shrink=0.6)


def render_centerlines(surface: TriangleSurface, tree: CenterlineTree, path, *, size=(800, 600),
                       azimuth: float = -60.0, elevation: float = 25.0, opacity: float = 0.3,
                       backend: str = "auto", max_triangles: int = 60_000) -> Path:
    """Write a picture of ``surface`` (translucent, ``opacity`` 0-1) with ``tree``'s centerlines
    inside it coloured by radius, a marker at each branch point and a wire sphere around each sac
    the extraction reported (``tree.info["sacs"]``), seen from ``azimuth`` /
    ``elevation`` degrees (z up), to the PNG ``path``. ``backend``: "vtk", "matplotlib" or "auto"
    (as render_surface). Returns the path."""
    if not isinstance(surface, TriangleSurface) or len(surface.triangles) == 0:
        raise InputError("surface must be a meshloom.surface.TriangleSurface with triangles")
    tree = _check_tree(tree)
    width, height = render_options(backend, size, max_triangles)
    if not 0 < float(opacity) <= 1:
        raise InputError(f"opacity must lie in (0, 1], got {opacity!r}")
    path = picture_path(path)
    return render_with(backend, path,
                       lambda: _render_vtk(surface, tree, path, (width, height), azimuth, elevation, float(opacity)),
                       lambda: _render_matplotlib(surface, tree, path, (width, height), azimuth, elevation,
                                                  float(opacity), int(max_triangles)))
