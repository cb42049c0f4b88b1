"""meshloom demo: every example case written with its reports and pictures (pipeline.demo)."""
from __future__ import annotations

from pathlib import Path


def add_command(sub) -> None:
    """The parser of demo."""
    p = sub.add_parser("demo", help="build every example, with quality reports and pictures",
                       description="Build the example grids, write them (Plot3D, VTK), their quality "
                                   "summaries and PNG pictures into a folder, and a summary.md.")
    p.add_argument("-o", "--output", default="demo-output", help="folder to write (default demo-output)")
    p.set_defaults(func=run_demo)


def run_demo(args) -> int:
    from ..pipeline.demo import run_demo as run

    run(Path(args.output))
    return 0
