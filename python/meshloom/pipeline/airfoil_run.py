"""The grid around an airfoil and its files (``meshloom airfoil``): the grid, its JSON report and
pictures of the whole grid and of the wall.

    run = run_airfoil(naca("0012"), "n0012.cgns", "cgns", plot="n0012.png", topology="C", ni=200, nj=60)
    run.grid_file, run.report_file, run.pictures   # n0012.cgns, n0012-report.json, [n0012.png, n0012-wall.png]
"""
from __future__ import annotations

from pathlib import Path

from ..airfoil.airfoil_grid import airfoil_grid
from ..airfoil.section import Airfoil
from ..plot.grids import plot_grids
from .grid_files import GridRun, Say, silent, write_with_report

__all__ = ["FIGURES", "WALL_ZOOM", "run_airfoil"]

# The report's figures said after the grid is written.
FIGURES = ("folded_cells", "max_skew_deg", "max_skew_deg_excluding_trailing_edge", "max_normal_growth",
           "max_tangential_growth", "wall_orthogonality_max_deviation_deg", "first_cell_min", "first_cell_max",
           "farfield_min", "farfield_max")
# The view of NAME-wall.png, chords: (xmin, xmax, ymin, ymax).
WALL_ZOOM = (-0.05, 1.1, -0.3, 0.3)


def run_airfoil(foil: Airfoil, output, fmt: str, *, plot=None, tolerance: float = 1e-8,
                max_growth: float | None = None, say: Say = None, **grid_options) -> GridRun:
    """Build the grid around ``foil`` (meshloom.airfoil.airfoil_grid with ``tolerance``,
    ``max_growth`` and ``grid_options``: topology, ni, nj, first_cell, farfield, method, ...) and
    write it to ``output`` as ``fmt`` (grid_files.write_grid_file), its report to NAME-report.json
    beside it and, with ``plot``, a PNG of the grid and its quality there and a near-wall zoom as
    NAME-wall.png beside it. MeshingError, and nothing written, for an elliptic solve that did not
    converge. ``say`` hears the notes of the report, what was written and the main figures."""
    say = say or silent
    result = airfoil_grid(foil, tolerance=tolerance, max_growth=max_growth, **grid_options)
    if max_growth is not None:
        say(f"--max-growth {max_growth:g}: nj = {result.grid.index_shape[1]}")
    report = result.report()
    grid = result.multiblock()
    blocks = grid.blocks
    shapes = " + ".join(" x ".join(map(str, b.index_shape)) for b in blocks)
    headline = (f"wrote {Path(output)}: {len(blocks)} block(s), {shapes} points ({result.topology}-grid, "
                f"{report['method']}, {report['seconds'] * 1e3:.0f} ms)")
    out, report_file = write_with_report(grid, report, output, fmt, tolerance=tolerance, headline=headline,
                                         figures=FIGURES, width=40, say=say)
    pictures = []
    if plot:
        plot_grids(blocks, plot, title=f"{foil.name} {result.topology}-grid ({report['method']})")
        wall = Path(plot).with_name(Path(plot).stem + "-wall.png")
        plot_grids(blocks, wall, zoom=WALL_ZOOM, title=f"{foil.name}: near the wall")
        pictures = [Path(plot), wall]
        say(f"wrote {plot} and {wall}")  # the picture's name as given
    return GridRun(result, out, report_file, pictures)
