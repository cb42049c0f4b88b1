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

import os
import secrets
from pathlib import Path

import numpy as np

from .._core import InputError
from ..image.volume import Volume
from ..surface.triangle_surface import TriangleSurface

__all__ = ["plot_mip", "render_surface"]

_AXES = {"i": 0, "j": 1, "k": 2, 0: 0, 1: 1, 2: 2}
OUTLINE_COLOUR = "#ff3030"
SURFACE_COLOUR = (0.85, 0.35, 0.3)


def _target(path) -> Path:
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise InputError(f"pictures are written as PNG: the path must end in .png, got {str(path)!r}")
    if not path.parent.is_dir():
        raise InputError(f"the folder {str(path.parent)!r} does not exist")
    return path


def _temporary(path: Path) -> Path:
    return path.parent / f".{path.stem}.{secrets.token_hex(4)}.tmp.png"


def plot_mip(volume: Volume, path, mask=None, *, axis="k", title: str | None = None, dpi: int = 120) -> Path:
    """Write the maximum-intensity projection of ``volume`` along ``axis`` ("i", "j" or "k", or 0-2)
    to the PNG ``path``, with the outline of ``mask``'s projection (a Volume or array of the same
    shape, nonzero = object) in colour. The picture's axes are mm along the volume's other two axes
    from its origin (the projection is taken in index space, so it is exact for any direction).
    Returns the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not isinstance(volume, Volume):
        raise InputError(f"volume must be a meshloom.image.Volume, got {type(volume).__name__}")
    if axis not in _AXES:
        raise InputError(f"axis must be 'i', 'j', 'k' or 0, 1, 2, got {axis!r}")
    path = _target(path)
    a = _AXES[axis]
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
    height = 6.0
    width = height * (extent[1] - extent[0]) / (extent[2] - extent[3])
    fig, ax = plt.subplots(figsize=(min(max(width, 3.0), 16.0) + 1.0, height))
    try:
        ax.imshow(mip, cmap="gray", extent=extent, interpolation="nearest", aspect="equal")
        if outline is not None and outline.any() and not outline.all():
            ys = (np.arange(size[rows])) * spacing[rows]
            xs = (np.arange(size[cols])) * spacing[cols]
            ax.contour(xs, ys, outline, levels=[0.5], colors=[OUTLINE_COLOUR], linewidths=1.0)
        names = "ijk"
        ax.set_xlabel(f"{names[cols]} (mm)")
        ax.set_ylabel(f"{names[rows]} (mm)")
        ax.set_title(title or f"maximum-intensity projection along {names[a]}")
        tmp = _temporary(path)
        fig.savefig(tmp, dpi=dpi, bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        plt.close(fig)
    return path


def _decimate(points: np.ndarray, triangles: np.ndarray, max_triangles: int):
    """Vertex clustering: merge the vertices in each cell of a grid, coarser until the triangles
    that keep three distinct cells number at most max_triangles."""
    if len(triangles) <= max_triangles:
        return points, triangles
    lo, hi = points.min(axis=0), points.max(axis=0)
    cell = float(np.max(hi - lo)) / 256
    while True:
        key = np.floor((points - lo) / cell).astype(np.int64)
        _, cluster = np.unique(key, axis=0, return_inverse=True)
        cluster = cluster.reshape(-1)
        t = cluster[triangles]
        keep = (t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])
        t = t[keep]
        if len(t) <= max_triangles:
            counts = np.bincount(cluster)
            merged = np.stack([np.bincount(cluster, weights=points[:, c]) / counts for c in range(3)], axis=1)
            return merged, t
        cell *= 1.4


def _view(azimuth: float, elevation: float) -> np.ndarray:
    a, e = np.radians(azimuth), np.radians(elevation)
    return np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])  # towards the viewer


def _render_vtk(points, triangles, path: Path, size, azimuth, elevation, colour) -> None:
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkFiltersCore import vtkPolyDataNormals
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkRenderer, vtkWindowToImageFilter
    from vtkmodules.vtkRenderingOpenGL2 import vtkEGLRenderWindow

    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=True))
    cells = vtkCellArray()
    offsets = np.arange(0, 3 * len(triangles) + 1, 3, dtype=np.int64)
    cells.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True),
                  numpy_to_vtkIdTypeArray(np.ascontiguousarray(triangles, dtype=np.int64).ravel(), deep=True))
    poly = vtkPolyData()
    poly.SetPoints(pts)
    poly.SetPolys(cells)
    normals = vtkPolyDataNormals()  # smooth shading; the surface is oriented outward already
    normals.SetInputData(poly)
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
    renderer.SetBackground(1, 1, 1)
    window = vtkEGLRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(*size)
    window.AddRenderer(renderer)
    centre = points.mean(axis=0)
    camera = renderer.GetActiveCamera()
    camera.SetFocalPoint(*centre)
    camera.SetPosition(*(centre + _view(azimuth, elevation) * float(np.ptp(points, axis=0).max() + 1)))
    camera.SetViewUp(0, 0, 1)
    renderer.ResetCamera()
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.Update()
    tmp = _temporary(path)
    writer = vtkPNGWriter()
    writer.SetFileName(str(tmp))
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    window.Finalize()
    if not tmp.is_file():
        raise OSError(f"VTK did not write {tmp}")
    os.replace(tmp, path)


def _render_matplotlib(points, triangles, path: Path, size, azimuth, elevation, colour, max_triangles) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    points, triangles = _decimate(points, triangles, max_triangles)
    tri = points[triangles]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    light = _view(azimuth + 30, elevation + 30)
    shade = 0.25 + 0.75 * np.clip(normal @ light, 0, 1)  # ambient + Lambert; back faces stay dark
    faces = np.clip(np.asarray(colour)[None, :] * shade[:, None], 0, 1)
    dpi = 100
    fig = plt.figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
    try:
        ax = fig.add_subplot(projection="3d")
        ax.add_collection3d(Poly3DCollection(tri, facecolors=faces, edgecolors="none"))
        lo, hi = points.min(axis=0), points.max(axis=0)
        centre, half = (lo + hi) / 2, float(np.max(hi - lo)) / 2
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_zlim(centre[2] - half, centre[2] + half)
        ax.set_box_aspect((1, 1, 1), zoom=1.4)  # the 3-D axes leave wide margins otherwise
        ax.view_init(elev=elevation, azim=azimuth)
        ax.set_axis_off()
        tmp = _temporary(path)
        fig.savefig(tmp, dpi=dpi)
        os.replace(tmp, path)
    finally:
        plt.close(fig)


def _egl_available() -> bool:
    try:
        from vtkmodules.vtkRenderingOpenGL2 import vtkEGLRenderWindow  # noqa: F401
    except ImportError:
        return False
    return True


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
    if backend not in ("auto", "vtk", "matplotlib"):
        raise InputError(f"backend must be 'auto', 'vtk' or 'matplotlib', got {backend!r}")
    try:
        width, height = (int(v) for v in size)
    except (TypeError, ValueError):
        raise InputError(f"size must be (width, height) in pixels, got {size!r}") from None
    if not (16 <= width <= 8192 and 16 <= height <= 8192):
        raise InputError(f"size must lie within 16..8192 pixels, got {size!r}")
    if int(max_triangles) < 100:
        raise InputError(f"max_triangles must be at least 100, got {max_triangles!r}")
    path = _target(path)
    colour = np.asarray(colour, dtype=np.float64)
    if colour.shape != (3,) or np.any(colour < 0) or np.any(colour > 1):
        raise InputError(f"colour must be (r, g, b) in [0, 1], got {colour!r}")
    # Only the used points: a decimated or cut surface may carry unused ones.
    used, triangles = np.unique(surface.triangles, return_inverse=True)
    points, triangles = surface.points[used], triangles.reshape(-1, 3)
    if backend in ("auto", "vtk") and _egl_available():
        try:
            _render_vtk(points, triangles, path, (width, height), azimuth, elevation, colour)
            return path
        except Exception:
            if backend == "vtk":
                raise
    elif backend == "vtk":
        raise InputError("the vtk wheel has no EGL render window here: use backend='matplotlib'")
    _render_matplotlib(points, triangles, path, (width, height), azimuth, elevation, colour, int(max_triangles))
    return path
