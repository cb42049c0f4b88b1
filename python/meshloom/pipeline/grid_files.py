"""Structured grids to files: a grid in the format named, its quality report, its JSON report
beside it, and the refusal to write an elliptic grid whose solve did not converge; what the runs of
``meshloom build``, ``airfoil`` and ``cascade`` share (job_files, airfoil_run, cascade_run), and
what ``meshloom example`` writes (write_example).

The runs take ``say``, where their messages go (the command line passes ``print``); None keeps
them quiet.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional, Sequence, Union

from .. import io
from .._core import InputError, MeshingError
from ..files import write_text
from ..plot.grids import plot_grids
from ..structured.elliptic import meetable_tolerance
from ..structured.grid import StructuredGrid
from ..structured.multiblock import MultiBlockGrid
from ..structured.quality import grid_quality

__all__ = ["GridRun", "Say", "quality_text", "refuse_unconverged", "say_figures", "silent", "write_example",
           "write_grid_file", "write_report", "write_with_report"]

Say = Optional[Callable[[str], None]]


def silent(message: str) -> None:
    """A ``say`` that says nothing: the runs' default."""


@dataclass
class GridRun:
    """What a run built and the files it wrote."""

    result: object                 # the run's grid: AirfoilGrid, CascadeGrid, MultiBlockGrid or StructuredGrid
    grid_file: Path
    report_file: Path | None = None  # the JSON report (airfoil, cascade) or the quality text (build)
    pictures: list[Path] = field(default_factory=list)


def write_grid_file(grid: Union[MultiBlockGrid, Sequence[StructuredGrid]], path, fmt: str) -> Path:
    """Write ``grid`` (a MultiBlockGrid, or a list of blocks) to ``path`` as ``fmt``, named as the
    commands' --format names it (io.write_grid takes the names of its own registry), its folder
    made first: Plot3D (plot3d-ascii, or plot3d: unformatted) and VTK (vts: one block; vtm) carry
    the points, CGNS and SU2 also the cuts, periodic pairs and named boundaries. InputError for a
    grid of several blocks as vts and for an unknown format."""
    path = Path(path)
    blocks = list(grid.blocks if isinstance(grid, MultiBlockGrid) else grid)
    path.parent.mkdir(parents=True, exist_ok=True)
    if fmt in ("plot3d-ascii", "plot3d"):
        io.write_plot3d(path, blocks, ascii=(fmt == "plot3d-ascii"))
    elif fmt == "vts":
        if len(blocks) != 1:
            raise InputError(f".vts holds one block, this grid has {len(blocks)}: use cgns, su2 or plot3d")
        io.write_vts(path, blocks[0])
    elif fmt == "vtm":
        io.write_vtm(path, blocks)
    elif fmt in ("cgns", "su2"):
        multiblock = grid if isinstance(grid, MultiBlockGrid) else MultiBlockGrid(blocks)
        (io.write_cgns if fmt == "cgns" else io.write_su2)(path, multiblock)
    else:
        raise InputError(f"unknown format '{fmt}'")
    return path


def quality_text(blocks: Sequence[StructuredGrid], source: str) -> str:
    """The quality report of ``blocks`` (what ``meshloom quality`` prints): a table per block."""
    parts = [f"# quality of {source}"]
    for g in blocks:
        q = grid_quality(g)
        shape = " x ".join(str(n) for n in g.index_shape)
        parts.append(f"\n## block '{g.name}' ({shape} points)\n{q.format_table()}")
    return "\n".join(parts) + "\n"


def refuse_unconverged(report: dict, tolerance: float) -> None:
    """A grid the elliptic solver did not finish is not written as if it were: MeshingError, with
    what to change, when ``report`` (an airfoil or cascade grid's) says it did not converge."""
    if report["converged"] is False:
        met = meetable_tolerance({"converged": False, "residual": report["elliptic_residual"],
                                  "residual_floor": report.get("elliptic_residual_floor")})
        if met is not None:  # more iterations do not help (see the notes)
            advice = (f"the tolerance is below this grid's round-off floor ({report['elliptic_residual_floor']:.1e}): "
                      f"give --tolerance {met:g} or more, or a larger --first-cell")
        else:
            advice = "give more --max-iterations or a looser --tolerance"
        raise MeshingError(f"the elliptic solve did not converge: relative residual {report['elliptic_residual']:.2e} "
                           f"after {report['elliptic_iterations']} iterations (tolerance {tolerance:g}); nothing "
                           f"written: {advice}")


def say_figures(report: dict, keys: Sequence[str], width: int, say: Say) -> None:
    """Say the figures of ``report`` under ``keys`` (those it has a value for), one a line."""
    say = say or silent
    for key in keys:
        if report[key] is not None:
            say(f"  {key:{width}s} {report[key]:.4g}")


def write_report(report: dict, grid_file) -> Path:
    """Write ``report`` as JSON to NAME-report.json beside the grid file NAME.ext; returns its path."""
    grid_file = Path(grid_file)
    path = grid_file.with_name(grid_file.stem + "-report.json")
    write_text(path, json.dumps(report, indent=2) + "\n")
    return path


def write_with_report(grid, report: dict, output, fmt: str, *, tolerance: float, headline: str,
                      figures: Sequence[str], width: int, say: Say = None) -> tuple[Path, Path]:
    """The steps the airfoil and cascade runs share, in order: say the notes of ``report`` (the
    grid's), refuse it if its elliptic solve did not converge to ``tolerance`` (refuse_unconverged),
    write ``grid`` to ``output`` as ``fmt`` (write_grid_file), say ``headline`` and the ``figures`` of the
    report (say_figures, keys ``width`` wide), write the report beside the grid (write_report) and
    say so. Returns the grid file and the report file."""
    say = say or silent
    for note in report["notes"]:
        say(f"note: {note}")
    refuse_unconverged(report, tolerance)
    out = write_grid_file(grid, output, fmt)
    say(headline)
    say_figures(report, figures, width, say)
    report_file = write_report(report, out)
    say(f"wrote {report_file}")
    return out, report_file


def write_example(grid: StructuredGrid, path, fmt: str, *, plot=None, say: Say = None) -> GridRun:
    """What ``meshloom example`` writes: ``grid`` to ``path`` as ``fmt`` (see write_grid_file) and, with
    ``plot``, a PNG of it and its quality there."""
    say = say or silent
    target = write_grid_file([grid], path, fmt)
    say(f"wrote {target}: {grid}")
    pictures = []
    if plot:
        pictures.append(plot_grids([grid], plot))
        say(f"wrote {pictures[-1]}")
    return GridRun(grid, target, None, pictures)
