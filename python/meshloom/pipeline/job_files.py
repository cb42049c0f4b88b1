"""The files of a TOML job (``meshloom build``): where its [output] table puts the grid, and
writing the grid, its quality report with the gaps of its connections, and its picture.

    job = load_job("channel.toml")                     # meshloom.pipeline.jobs
    grid = run_job(job)
    write_job(grid, job, "plot3d-ascii", folder="out")  # out/channel.x, out/channel-quality.txt, out/channel.png
"""
from __future__ import annotations

from pathlib import Path

from .._core import InputError
from ..files import write_text
from ..plot.grids import plot_grids
from ..structured.multiblock import MultiBlockGrid
from .grid_files import GridRun, Say, quality_text, silent, write_grid_file
from .jobs import Job

__all__ = ["job_grid_file", "write_job"]


def job_grid_file(job: Job, folder=None) -> Path:
    """The grid file of ``job``: its [output] ``file`` (default: the job file's name ending in .x)
    in ``folder`` (default: the job file's folder)."""
    folder = Path(folder) if folder else job.folder
    return folder / job.output.get("file", Path(job.source).with_suffix(".x").name)


def write_job(grid: MultiBlockGrid, job: Job, fmt: str, *, folder=None, plot=None, say: Say = None) -> GridRun:
    """Write ``grid``, built by run_job from ``job``, to job_grid_file(job, folder) as ``fmt`` (see
    grid_files.write_grid_file; vts only for a single block), its quality report NAME-quality.txt (the
    tables of every block and the largest gap of every connection) into ``folder``, and a PNG of it
    to ``plot`` or, without it, to the job's [output] ``plot`` in ``folder`` if it names one."""
    say = say or silent
    folder = Path(folder) if folder else job.folder
    target = job_grid_file(job, folder)
    target.parent.mkdir(parents=True, exist_ok=True)
    if fmt == "vts" and len(grid.blocks) != 1:
        raise InputError(f".vts holds one block, the job has {len(grid.blocks)}: use vtm")
    write_grid_file(grid, target, fmt)
    report = folder / (target.stem + "-quality.txt")
    text = quality_text(grid.blocks, target.name)
    for c in grid.connections:
        text += f"\n{c.describe(grid.blocks)}: max gap {grid.mismatch(c):.3g}"
    write_text(report, text + "\n")
    say(f"wrote {target} ({len(grid.blocks)} block(s), {len(grid.connections)} connection(s)) and {report}")
    pictures = []
    if job.output.get("plot") or plot:
        pictures.append(plot_grids(grid.blocks, Path(plot) if plot else folder / job.output["plot"]))
        say(f"wrote {pictures[-1]}")
    return GridRun(grid, target, report, pictures)
