"""meshloom build, quality, plot and example: structured grids of job files and lecture examples,
their quality and pictures."""
from __future__ import annotations

import json
import sys

from .options import format_help, output_format

# The formats of single grids (example, build).
FORMATS = ("plot3d-ascii", "plot3d", "vts", "vtm")


def add_commands(sub) -> None:
    """The parsers of build, quality, plot and example."""
    from ..examples.registry import ALL
    from ..plot.grids import DEFAULT_METRIC

    p = sub.add_parser("build", help="build the structured grids of a TOML job file",
                       description="Build the blocks of a TOML job file (see meshloom.pipeline.jobs for the "
                                   "format; an example ships in meshloom/data/jobs/channel.toml), check their "
                                   "connections, write the grid, a quality report and optionally a PNG.")
    p.add_argument("job", help="job file (.toml)")
    p.add_argument("-o", "--output", help="output folder (default: the job file's folder)")
    p.add_argument("--format", choices=sorted(FORMATS),
                   help=f"grid file format (default: the job's [output] format, else {format_help(FORMATS)})")
    p.add_argument("--plot", help="also write a PNG of the grid and its quality to this path")
    p.set_defaults(func=run_build)

    p = sub.add_parser("quality", help="print a quality summary of a grid file",
                       description="Per-block quality summary of a Plot3D (.x, .xyz, .p3d, .g), .vts or .vtm file: "
                                   "folded cells, Jacobians, skewness, orthogonality, aspect and stretching ratios.")
    p.add_argument("grid", help="grid file")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=run_quality)

    p = sub.add_parser("plot", help="draw a grid and its quality to PNG",
                       description="Draw the grid lines and a per-cell quality field to a PNG (matplotlib).")
    p.add_argument("grid", help="grid file")
    p.add_argument("-o", "--output", required=True, help="PNG file to write")
    p.add_argument("--metric", default=DEFAULT_METRIC,
                   help=f"per-cell field to colour by (default {DEFAULT_METRIC}; also skewness, aspect_ratio, "
                        "jacobian, stretch_i, stretch_j)")
    p.add_argument("--zoom", nargs=4, type=float, metavar=("XMIN", "XMAX", "YMIN", "YMAX"),
                   help="limit the view (coordinate units)")
    p.set_defaults(func=run_plot)

    p = sub.add_parser("example", help="build one of the lecture examples",
                       description="Build an example grid (lectures 3.1-3.4: TFI, algebraic maps, successive layers, "
                                   "3-D hyperbolic marching, 2-D and 3-D elliptic smoothing) and write it.")
    p.add_argument("name", choices=sorted(ALL))
    p.add_argument("-o", "--output", required=True, help="grid file to write (.x, .vts, .vtm)")
    p.add_argument("--format", choices=sorted(FORMATS),
                   help=f"grid file format (default: {format_help(FORMATS)})")
    p.add_argument("--plot", help="also write a PNG to this path")
    p.set_defaults(func=run_example)


def run_build(args) -> int:
    from ..pipeline.job_files import job_grid_file, write_job
    from ..pipeline.jobs import load_job, run_job

    job = load_job(args.job)
    target = job_grid_file(job, args.output)
    fmt = output_format(target, args.format or job.output.get("format"), FORMATS)  # before the work
    grid = run_job(job)
    write_job(grid, job, fmt, folder=args.output, plot=args.plot, say=print)
    return 0


def run_quality(args) -> int:
    from ..io import read_grid
    from ..pipeline.grid_files import quality_text
    from ..structured.quality import grid_quality

    grids = read_grid(args.grid)
    if args.json:
        print(json.dumps({g.name: grid_quality(g).summary for g in grids}, indent=2))
    else:
        sys.stdout.write(quality_text(grids, args.grid))
    return 0


def run_plot(args) -> int:
    from ..io import read_grid
    from ..plot.grids import plot_grids

    grids = read_grid(args.grid)
    zoom = tuple(args.zoom) if args.zoom else None
    print(f"wrote {plot_grids(grids, args.output, metric=args.metric, zoom=zoom)}")
    return 0


def run_example(args) -> int:
    from ..examples.registry import ALL
    from ..pipeline.grid_files import write_example

    fmt = output_format(args.output, args.format, FORMATS)  # before the work
    grid = ALL[args.name]()
    write_example(grid, args.output, fmt, plot=args.plot, say=print)
    return 0
