"""The grid through a blade-cascade passage and its files (``meshloom cascade``): the grid, its
JSON report and pictures of three passages and of a blade's leading edge.

    run = run_cascade(naca("6412", n=1001), 0.8, "row.cgns", "cgns", plot="row.png", inlet_angle=45,
                      outlet_angle=15)
    run.grid_file, run.report_file, run.pictures   # row.cgns, row-report.json, [row.png, row-wall.png]
"""
from __future__ import annotations

from pathlib import Path

from ..cascade.cascade_grid import cascade_grid
from ..plot.grids import plot_cascade
from .grid_files import GridRun, Say, silent, write_with_report

__all__ = ["FIGURES", "run_cascade"]

# The report's figures said after the grid is written (those the grid has).
FIGURES = ("folded_cells", "max_skew_deg", "max_normal_growth", "max_tangential_growth",
           "wall_orthogonality_max_deviation_deg", "wall_orthogonality_max_deviation_deg_orthogonal_part",
           "first_cell_min", "first_cell_max", "periodic_max_mismatch")


def run_cascade(blade, pitch: float, output, fmt: str, *, plot=None, tolerance: float = 1e-8, say: Say = None,
                **grid_options) -> GridRun:
    """Build the passage grid of a cascade of ``blade`` sections ``pitch`` chords apart
    (meshloom.cascade.cascade_grid with ``tolerance`` and ``grid_options``: stagger, inlet_angle,
    outlet_angle, topology, ni, nj, first_cell, method, periodic_shift, ...) and write it to
    ``output`` as ``fmt`` (grid_files.write_grid_file), its report to NAME-report.json beside it and,
    with ``plot``, a PNG of three passages there and a zoom on a blade's leading edge as
    NAME-wall.png beside it. MeshingError, and nothing written, for an elliptic solve that did not
    converge. ``say`` hears the notes of the report, what was written and the main figures."""
    say = say or silent
    result = cascade_grid(blade, pitch, tolerance=tolerance, **grid_options)
    report = result.report()
    headline = (f"wrote {Path(output)}: {len(result.multiblock.blocks)} block(s) ({result.topology}-grid, "
                f"{result.method}, stagger {result.stagger:.4g} deg, pitch {pitch:g} chords, "
                f"{report['seconds'] * 1e3:.0f} ms)")
    out, report_file = write_with_report(result.multiblock, report, output, fmt, tolerance=tolerance,
                                         headline=headline, figures=FIGURES, width=52, say=say)
    pictures = []
    if plot:
        name = getattr(blade, "name", None) or "blade"
        pictures = list(plot_cascade(result, plot, title=f"{name} cascade: {result.topology}-grid, three passages"))
        say(f"wrote {pictures[0]} and {pictures[1]}")
    return GridRun(result, out, report_file, pictures)
