"""Comparison figures of the example cases, as the demo and the README show them: the 3-D
elliptic wall, held, mixed and sliding cases before and after their solves
(meshloom.examples.elliptic_3d_walls), and the successive-layer cases of lecture 3.3
(meshloom.examples.successive_layers). Each function runs the cases and writes one PNG."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..examples import elliptic_3d_walls as wx
from ..examples import successive_layers as layer_cases
from ..plot.grids import plot_grids
from ..plot.sections import draw_section, save_figure
from ..structured.elliptic_3d import elliptic_3d

__all__ = ["plot_wall_cases", "plot_hold_cases", "plot_mixed_walls", "plot_sliding_cases", "write_layer_pictures"]


def plot_wall_cases(path: str | Path, layers: int = 8) -> Path:
    """Write a PNG: per case of ``CASES`` (meshloom.examples.elliptic_3d_walls) a section of the
    first ``layers`` layers off the wall, the initial grid (left) and the grid after ``elliptic_3d``
    with wall control on that face at the case's first cell (right), titled with the largest wall
    angle and first-cell error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(wx.CASES), 2, figsize=(10, 4 * len(wx.CASES)))
    for row, (name, (build, face, periodic, first_cell)) in enumerate(wx.CASES.items()):
        p0 = build()
        r = elliptic_3d(p0, periodic=periodic, walls={face}, first_cell=first_cell, max_iterations=300)
        cut, (a, b) = wx.SECTIONS[name]
        for col, (p, label) in enumerate(((p0, "initial"), (r.grid.points, "wall control"))):
            m = wx.first_cells(p, face, periodic)
            error = np.abs(m["height"] / first_cell - 1).max()
            draw_section(axes[row, col], cut(p)[:, :layers + 1], (a, b),
                         f"{name}, {label}: wall angle <= {m['angle_deg'].max():.2f} deg, "
                         f"first cell off by <= {100 * error:.1f} %")
    return save_figure(fig, path)


def plot_hold_cases(path: str | Path, layers: int = 8) -> Path:
    """Write a PNG: per case of ``CASES`` (meshloom.examples.elliptic_3d_walls) a section of the
    first ``layers`` layers off the wall, the initial grid (left), the grid after ``elliptic_3d``
    with that wall held one layer deep (``wall_control="hold"``, middle) and under wall control at
    the initial heights (right), titled with the largest wall angle and the largest line turn at the
    points the held solve moves."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(wx.CASES), 3, figsize=(15, 4 * len(wx.CASES)))
    for row, (name, (build, face, periodic, _)) in enumerate(wx.CASES.items()):
        p0 = build()
        held = elliptic_3d(p0, periodic=periodic, walls={face}, wall_control="hold", max_iterations=300)
        controlled = elliptic_3d(p0, periodic=periodic, walls={face}, max_iterations=300)
        solved = wx.solved_points(p0.shape, face, 1, periodic)
        cut, (a, b) = wx.SECTIONS[name]
        for col, (p, label) in enumerate(((p0, "initial"), (held.grid.points, "held"),
                                          (controlled.grid.points, "wall control"))):
            turn = wx.line_turns(p, periodic)[solved].max()
            draw_section(axes[row, col], cut(p)[:, :layers + 1], (a, b),
                         f"{name}, {label}: wall angle <= {wx.first_cells(p, face, periodic)['angle_deg'].max():.1f} "
                         f"deg, line turn <= {turn:.1f} deg")
    return save_figure(fig, path)


def plot_mixed_walls(path: str | Path, first_cell: float = 0.071) -> Path:
    """Write a PNG: the sheared annulus with z clustered to kmin at 0.03 (17 points in z) after
    ``elliptic_3d`` with its kmin and kmax walls both held one layer deep, both under wall control
    at their initial heights, and kmin held with kmax controlled at ``first_cell``; each a quarter of
    the cylinder half-way out (j = nj // 2) unrolled to (arc length, z), so the k-lines' lean off
    the end planes shows, titled with the largest angle off each wall's normal (``first_cells``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    periodic = (True, False, False)
    p0 = wx.sheared_annulus(nk=17, first_z=0.03)
    hold, control = "hold", "hilgenstock-white"
    rows = (("initial", None, 0.0), ("both held", {"kmin": hold, "kmax": hold}, 0.0),
            ("both controlled", {"kmin": control, "kmax": control}, 0.0),
            (f"kmin held, kmax controlled at {first_cell:g}", {"kmin": hold, "kmax": control}, first_cell))
    fig, axes = plt.subplots(2, 2, figsize=(11, 6))
    for ax, (label, modes, first) in zip(axes.flat, rows):
        p = p0 if modes is None else elliptic_3d(p0, periodic=periodic, walls=set(modes), wall_control=modes,
                                                 first_cell=first, max_iterations=300).grid.points
        ring = p[: (p.shape[0] - 1) // 4 + 1, p.shape[1] // 2]  # (i, k, 3)
        angle = np.unwrap(np.arctan2(ring[..., 1], ring[..., 0]), axis=0)
        unrolled = np.stack([-angle * np.hypot(ring[..., 0], ring[..., 1]), ring[..., 2], np.zeros(angle.shape)], -1)
        lean = ", ".join(f"{f} {wx.first_cells(p, f, periodic)['angle_deg'].max():.1f}" for f in ("kmin", "kmax"))
        draw_section(ax, unrolled, (0, 1), f"{label}: wall angles {lean} deg")
        ax.set_xlabel("arc length at mid radius")
        ax.set_ylabel("z")
    return save_figure(fig, path)


def plot_sliding_cases(path: str | Path) -> Path:
    """Write a PNG: per case of ``SLIDING_CASES`` (meshloom.examples.elliptic_3d_walls) a section
    through lines that meet its sliding faces, after ``elliptic_3d`` with those faces fixed (left),
    sliding (middle) and sliding with their edges (right, ``sliding_edges=True``), titled with the
    largest angle of a line off a sliding face's normal (``first_cells``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    treatments = (("fixed", False, False), ("sliding", True, False), ("sliding + edges", True, True))
    fig, axes = plt.subplots(len(wx.SLIDING_CASES), len(treatments), figsize=(15, 4 * len(wx.SLIDING_CASES)))
    for row, (name, (build, walls, faces, periodic, first_cell)) in enumerate(wx.SLIDING_CASES.items()):
        p0 = build()
        cut, (a, b) = wx.SLIDING_SECTIONS[name]
        for col, (label, slide, edges) in enumerate(treatments):
            r = elliptic_3d(p0, periodic=periodic, walls=walls, first_cell=first_cell,
                            sliding=faces if slide else (), sliding_edges=edges, max_iterations=300)
            p = r.grid.points
            angle = max(wx.first_cells(p, f, periodic)["angle_deg"].max() for f in faces)
            draw_section(axes[row, col], cut(p), (a, b), f"{name}, {'+'.join(faces)} {label}: "
                                                         f"side angle <= {angle:.2f} deg")
    return save_figure(fig, path)


def write_layer_pictures(folder: str | Path, names=None) -> list[Path]:
    """One PNG per successive-layer case (all of meshloom.examples.successive_layers.CASES unless
    ``names`` is given) in ``folder``, named layers-NAME.png; returns the paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    zooms = {"naca0012": (-0.3, 1.3, -0.5, 0.5)}
    paths = []
    for name in names or layer_cases.CASES:
        grid = layer_cases.closed_copy(layer_cases.CASES[name]())
        paths.append(plot_grids([grid], folder / f"layers-{name}.png", title=name, zoom=zooms.get(name)))
    return paths
