"""Pictures of structured grids and their quality (matplotlib, no display needed)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..structured.grid import StructuredGrid
from ..structured.quality import grid_quality

__all__ = ["plot_grids", "plot_cascade", "leading_edge_box", "DEFAULT_METRIC"]

DEFAULT_METRIC = "max_angle_deviation_deg"
_LABELS = {
    "max_angle_deviation_deg": "largest corner-angle deviation from 90° [deg]",
    "skewness": "equiangle skewness [-]",
    "aspect_ratio": "aspect ratio [-]",
    "jacobian": "cell Jacobian (area / volume per index cell)",
}


def _lines(ax, points: np.ndarray, max_lines: int, **style) -> None:
    """Draw i- and j-lines of a planar grid, at most max_lines of each."""
    ni, nj = points.shape[:2]
    for i in np.unique(np.linspace(0, ni - 1, min(ni, max_lines)).astype(int)):
        ax.plot(points[i, :, 0], points[i, :, 1], **style)
    for j in np.unique(np.linspace(0, nj - 1, min(nj, max_lines)).astype(int)):
        ax.plot(points[:, j, 0], points[:, j, 1], **style)


def plot_grids(grids: list[StructuredGrid], path: str | Path, metric: str = DEFAULT_METRIC,
               title: str | None = None, max_lines: int = 120, zoom: tuple[float, float, float, float] | None = None) -> Path:
    """Write a PNG with the grid lines (left) and the per-cell ``metric`` (right) of every block.

    Planar and surface grids are drawn in the x-y plane; 3-D blocks show their boundary faces in
    perspective and a histogram of the metric. ``zoom`` = (xmin, xmax, ymin, ymax) limits the view.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    volume = grids[0].is_volume
    fig = plt.figure(figsize=(13, 5.8), dpi=110)
    qualities = [grid_quality(g) for g in grids]
    values = [q.fields[metric] for q in qualities]
    finite = np.concatenate([v[np.isfinite(v)].ravel() for v in values])
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    if vmax - vmin <= 1e-9 * max(1.0, abs(vmax)):  # a constant field: centre it in the colour range
        vmin, vmax = vmin - 0.5, vmax + 0.5
    if not volume:
        xy = np.concatenate([g.points[..., :2].reshape(-1, 2) for g in grids])
        extent = np.ptp(xy, axis=0) if zoom is None else np.array([zoom[1] - zoom[0], zoom[3] - zoom[2]])
        wide = extent[1] < 0.45 * extent[0]  # wide domains stack the two panels
        fig.set_size_inches((13, 9) if wide else (13, 5.8))
        ax_grid, ax_q = (fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)) if wide else \
            (fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2))
        for g in grids:
            _lines(ax_grid, g.points, max_lines, color="k", lw=0.35)
        for g, v in zip(grids, values):
            mesh = ax_q.pcolormesh(g.points[..., 0], g.points[..., 1], v, shading="flat", cmap="viridis",
                                   vmin=vmin, vmax=vmax)
        fig.colorbar(mesh, ax=ax_q, shrink=0.85, label=_LABELS.get(metric, metric))
        for ax in (ax_grid, ax_q):
            ax.set_aspect("equal")
            ax.set_xlabel("x")
            ax.set_ylabel("y")
            if zoom:
                ax.set_xlim(zoom[0], zoom[1])
                ax.set_ylim(zoom[2], zoom[3])
        ax_grid.set_title(f"{len(grids)} block(s), {sum(g.num_points for g in grids):,} points")
        ax_q.set_title(metric)
    else:
        ax_grid = fig.add_subplot(1, 2, 1, projection="3d")
        for g in grids:
            p = g.points
            for face in (p[0], p[-1], p[:, 0], p[:, -1], p[:, :, 0], p[:, :, -1]):
                stride = max(1, max(face.shape[:2]) // 30)
                ax_grid.plot_wireframe(face[..., 0], face[..., 1], face[..., 2], color="k", lw=0.3,
                                       rstride=stride, cstride=stride)
        ax_grid.set_title(f"{len(grids)} block(s), {sum(g.num_points for g in grids):,} points (faces)")
        ax_q = fig.add_subplot(1, 2, 2)
        ax_q.hist(finite, bins=60, color="tab:blue")
        ax_q.set_xlabel(_LABELS.get(metric, metric))
        ax_q.set_ylabel("cells")
        ax_q.set_title(f"{metric} over {finite.size:,} cells")
    folded = sum(q.folded for q in qualities)
    fig.suptitle(title or f"{path.stem}: {folded} folded cell(s)")
    fig.tight_layout()
    tmp = path.with_name(path.name + ".part")
    fig.savefig(tmp, format="png")
    plt.close(fig)
    tmp.replace(path)
    return path


def leading_edge_box(contour, chord: float, half: float = 0.05, behind: float = 0.03) -> tuple[float, float, float, float]:
    """(xmin, xmax, ymin, ymax): a square of half-width ``half`` chords around a blade's leading
    edge, its centre ``behind`` chords from the leading edge toward the trailing edge, so that
    the nose and the first cells on both sides are in view. ``contour``: float64 (n, 2), Selig
    order (its ends the trailing edge); the leading edge is the point farthest from the trailing
    edge."""
    contour = np.asarray(contour, dtype=float)
    te = 0.5 * (contour[0] + contour[-1])
    le = contour[np.argmax(np.linalg.norm(contour - te, axis=1))]
    along = (te - le) / np.linalg.norm(te - le)
    cx, cy = le + behind * chord * along
    h = half * chord
    return (float(cx - h), float(cx + h), float(cy - h), float(cy + h))


def plot_cascade(cascade, path: str | Path, title: str | None = None, passages: int = 3) -> tuple[Path, Path]:
    """Write two PNGs of a cascade grid (a meshloom.cascade.CascadeGrid): ``path`` with
    ``passages`` passages one pitch apart, and NAME-wall.png beside it, zoomed on the leading
    edge of blade 1 (one pitch above blade 0) with the two passages on its sides (its suction
    side from passage 1, its pressure side from passage 0), every grid line drawn so that the
    wall cells show. Returns both paths."""
    path = Path(path)
    plot_grids(cascade.passages(passages), path, title=title)
    wall = path.with_name(path.stem + "-wall.png")
    blade = cascade.blade + np.asarray(cascade.translation)
    plot_grids(cascade.passages(2), wall, zoom=leading_edge_box(blade, cascade.chord), max_lines=1000,
               title=f"{title or path.stem}: the wall cells at blade 1's leading edge")
    return path, wall
