"""The meshloom command: ``meshloom --help``."""
from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from .. import __version__
from .._core import InputError, MeshingError

# The formats of single grids (example, build) and of the airfoil and cascade commands.
_FORMATS = ("plot3d-ascii", "plot3d", "vts", "vtm")
AIRFOIL_FORMATS = ("plot3d-ascii", "plot3d", "vts", "cgns", "su2")
CASCADE_FORMATS = ("plot3d-ascii", "plot3d", "cgns", "su2")
# What a file name's ending says: the formats it can hold, the first one the default.
PLOT3D_ENDINGS = (".x", ".xyz", ".p3d", ".g")
ENDING_FORMATS = {".cgns": ("cgns",), ".su2": ("su2",), ".vts": ("vts",), ".vtm": ("vtm",),
                  **{ending: ("plot3d-ascii", "plot3d") for ending in PLOT3D_ENDINGS}}


def _format_help(formats: tuple[str, ...]) -> str:
    """--format's default, as the help says it: each ending of ``formats`` and its format."""
    named = [f"{ending} {says[0]}" for ending, says in ENDING_FORMATS.items()
             if says[0] in formats and ending not in PLOT3D_ENDINGS]
    return (f"from the file name, {', '.join(named)}, {'/'.join(PLOT3D_ENDINGS)} (and any other ending) "
            "plot3d-ascii; a --format given is used as given (a note says when the ending says otherwise)")


def output_format(path, fmt: str | None, formats: tuple[str, ...]) -> str:
    """The format to write ``path`` in: ``fmt`` (--format) if given, else the one its ending says
    (plot3d-ascii for the Plot3D endings and for endings no format claims). InputError for a
    format not in ``formats`` and for an ending whose format is not in ``formats``. A ``fmt`` that
    contradicts a known ending is used as given, with a note: the issue's own command writes
    ``-o grid.x --format cgns``, and scripts rely on it."""
    path = Path(path)
    ending = path.suffix.lower()
    says = ENDING_FORMATS.get(ending)
    if fmt is None:
        fmt = says[0] if says else "plot3d-ascii"
        if fmt not in formats:
            raise InputError(f"cannot write {path.name}: {ending} is {fmt}, which this command does not write "
                             f"(its formats: {', '.join(formats)})")
        return fmt
    if fmt not in formats:
        raise InputError(f"unknown format '{fmt}' (one of {', '.join(formats)})")
    if says and fmt not in says:
        print(f"note: writing {path.name} as {fmt}, as --format says, though its ending {ending} usually holds "
              f"{' or '.join(says)}")
    return fmt


def _write(grids, path: Path, fmt: str | None) -> Path:
    from .. import io

    fmt = output_format(path, fmt, _FORMATS)
    path.parent.mkdir(parents=True, exist_ok=True)
    if fmt in ("plot3d-ascii", "plot3d"):
        io.write_plot3d(path, grids, ascii=(fmt == "plot3d-ascii"))
    elif fmt == "vts":
        if len(grids) != 1:
            raise InputError(f".vts holds one block, the job has {len(grids)}: use vtm")
        io.write_vts(path, grids[0])
    else:
        io.write_vtm(path, grids)
    return path


def _quality_text(grids, source: str) -> str:
    from ..structured.quality import grid_quality

    parts = [f"# quality of {source}"]
    for g in grids:
        q = grid_quality(g)
        shape = " x ".join(str(n) for n in g.index_shape)
        parts.append(f"\n## block '{g.name}' ({shape} points)\n{q.format_table()}")
    return "\n".join(parts) + "\n"


def cmd_build(args) -> int:
    from ..pipeline.jobs import load_job, run_job
    from ..plot.grids import plot_grids

    job = load_job(args.job)
    out_dir = Path(args.output) if args.output else job.folder
    target = out_dir / job.output.get("file", Path(args.job).with_suffix(".x").name)
    fmt = output_format(target, args.format or job.output.get("format"), _FORMATS)  # before the work
    grid = run_job(job)
    _write(grid.blocks, target, fmt)
    report = out_dir / (target.stem + "-quality.txt")
    text = _quality_text(grid.blocks, target.name)
    for c in grid.connections:
        text += f"\n{c.describe(grid.blocks)}: max gap {grid.mismatch(c):.3g}"
    report.write_text(text + "\n")
    print(f"wrote {target} ({len(grid.blocks)} block(s), {len(grid.connections)} connection(s)) and {report}")
    if job.output.get("plot") or args.plot:
        png = plot_grids(grid.blocks, Path(args.plot) if args.plot else out_dir / job.output["plot"])
        print(f"wrote {png}")
    return 0


def cmd_quality(args) -> int:
    from ..io import read_grid
    from ..structured.quality import grid_quality

    grids = read_grid(args.grid)
    if args.json:
        print(json.dumps({g.name: grid_quality(g).summary for g in grids}, indent=2))
    else:
        sys.stdout.write(_quality_text(grids, args.grid))
    return 0


def cmd_plot(args) -> int:
    from ..io import read_grid
    from ..plot.grids import plot_grids

    grids = read_grid(args.grid)
    zoom = tuple(args.zoom) if args.zoom else None
    print(f"wrote {plot_grids(grids, args.output, metric=args.metric, zoom=zoom)}")
    return 0


def cmd_example(args) -> int:
    from ..examples.registry import ALL
    from ..plot.grids import plot_grids

    fmt = output_format(args.output, args.format, _FORMATS)  # before the work
    grid = ALL[args.name]()
    target = _write([grid], Path(args.output), fmt)
    print(f"wrote {target}: {grid}")
    if args.plot:
        print(f"wrote {plot_grids([grid], args.plot)}")
    return 0


def cmd_airfoil(args) -> int:
    from .. import io
    from ..airfoil import section as af
    from ..airfoil.airfoil_grid import airfoil_grid
    from ..plot.grids import plot_grids

    fmt = output_format(args.output, args.format, AIRFOIL_FORMATS)  # before the work
    if bool(args.naca) == bool(args.airfoil):
        raise InputError("give exactly one of --naca CODE or --airfoil FILE.dat")
    foil = af.naca(args.naca, sharp_te=not args.blunt_te) if args.naca else io.read_airfoil(args.airfoil)
    first = _first_cell(args, 1e-5)
    for flag, value in (("--interior-control", args.interior_control), ("--tolerance", args.tolerance),
                        ("--max-iterations", args.max_iterations)):
        if value is not None and args.method != "elliptic":
            raise InputError(f"{flag} applies to --method elliptic")
    tolerance = 1e-8 if args.tolerance is None else args.tolerance
    iterations = 200 if args.max_iterations is None else args.max_iterations
    nj = args.nj if args.nj is not None or args.max_growth is not None else 100
    result = airfoil_grid(foil, topology=args.topology, ni=args.ni, nj=nj, first_cell=first,
                          farfield=args.farfield, method=args.method, progress=True,
                          interior_control=args.interior_control or "initial", max_growth=args.max_growth,
                          tolerance=tolerance, max_iterations=iterations)
    if args.max_growth is not None:
        print(f"--max-growth {args.max_growth:g}: nj = {result.grid.index_shape[1]}")
    report = result.report()
    for note in report["notes"]:
        print(f"note: {note}")
    _refuse_unconverged(report, tolerance)
    out = Path(args.output)
    _write_structured(result.multiblock(), out, fmt)
    blocks = result.multiblock().blocks
    shapes = " + ".join(" x ".join(map(str, b.index_shape)) for b in blocks)
    print(f"wrote {out}: {len(blocks)} block(s), {shapes} points ({args.topology}-grid, {report['method']}, "
          f"{report['seconds'] * 1e3:.0f} ms)")
    keys = ("folded_cells", "max_skew_deg", "max_skew_deg_excluding_trailing_edge", "max_normal_growth",
            "max_tangential_growth", "wall_orthogonality_max_deviation_deg", "first_cell_min", "first_cell_max",
            "farfield_min", "farfield_max")
    for key in keys:
        print(f"  {key:40s} {report[key]:.4g}")
    report_path = out.with_name(out.stem + "-report.json")
    report_path.write_text(json.dumps(report, indent=2) + "\n")
    print(f"wrote {report_path}")
    if args.plot:
        blocks = result.multiblock().blocks
        plot_grids(blocks, args.plot, title=f"{foil.name} {args.topology}-grid ({report['method']})")
        zoom_path = Path(args.plot).with_name(Path(args.plot).stem + "-wall.png")
        plot_grids(blocks, zoom_path, zoom=(-0.05, 1.1, -0.3, 0.3), title=f"{foil.name}: near the wall")
        print(f"wrote {args.plot} and {zoom_path}")
    return 0


def _first_cell(args, default: float) -> float:
    """The first-cell height in chords: --first-cell, or from --y-plus and --reynolds (chord
    Reynolds number, flat-plate estimate; printed), else ``default``."""
    from ..airfoil.wall_spacing import first_cell_height

    if args.y_plus is None:
        if args.reynolds is not None:
            raise InputError("--reynolds goes with --y-plus (the first cell from y+ and the chord Reynolds number)")
        return default if args.first_cell is None else args.first_cell
    if args.reynolds is None:
        raise InputError("--y-plus needs --reynolds (chord Reynolds number)")
    if args.first_cell is not None:
        raise InputError("give --first-cell or --y-plus with --reynolds, not both")
    first = first_cell_height(args.y_plus, args.reynolds)
    print(f"first cell for y+ = {args.y_plus:g} at Re = {args.reynolds:g}: {first:.3e} chords")
    return first


def _add_solve_limits(parser, iterations: int) -> None:
    """--tolerance and --max-iterations of an elliptic solve."""
    parser.add_argument("--tolerance", type=float,
                        help="elliptic method: relative residual to converge to; an unconverged grid is not written "
                             "[1e-8]")
    parser.add_argument("--max-iterations", type=int,
                        help=f"elliptic method: most iterations of the solve [{iterations}]")


def _refuse_unconverged(report: dict, tolerance: float) -> None:
    """A grid the elliptic solver did not finish is not written as if it were."""
    if report["converged"] is False:
        from ..structured.elliptic import meetable_tolerance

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


def _write_structured(grid, path: Path, fmt: str) -> None:
    """Writes a MultiBlockGrid: Plot3D and VTK carry the points, CGNS and SU2 also the cuts,
    periodic pairs and named boundaries."""
    from .. import io

    path.parent.mkdir(parents=True, exist_ok=True)
    if fmt in ("plot3d-ascii", "plot3d"):
        io.write_plot3d(path, grid.blocks, ascii=(fmt == "plot3d-ascii"))
    elif fmt == "vts":
        if len(grid.blocks) != 1:
            raise InputError(f".vts holds one block, this grid has {len(grid.blocks)}: use cgns, su2 or plot3d")
        io.write_vts(path, grid.blocks[0])
    elif fmt == "cgns":
        io.write_cgns(path, grid)
    elif fmt == "su2":
        io.write_su2(path, grid)
    else:
        raise InputError(f"unknown format '{fmt}'")


def _periodic_shift_arg(text: str):
    """--periodic-shift: auto, none, M (both ends) or M1,M2 (upstream, downstream)."""
    # ASCII digits only: str.isdigit() passes "²", which int() refuses.
    if re.fullmatch(r"\s*[+-]?[0-9]+\s*(,\s*[+-]?[0-9]+\s*)?", text):
        values = [int(p) for p in text.split(",")]
        return values[0] if len(values) == 1 else tuple(values)
    return text  # auto / none, or a bad value the grid generator names (InputError)


def cmd_cascade(args) -> int:
    from .. import io
    from ..airfoil import section as af
    from ..cascade.cascade_grid import cascade_grid
    from ..plot.grids import plot_cascade

    fmt = output_format(args.output, args.format, CASCADE_FORMATS)  # before the work
    if bool(args.naca) == bool(args.airfoil):
        raise InputError("give exactly one of --naca CODE or --airfoil FILE.dat")
    foil = af.naca(args.naca, n=1001, sharp_te=not args.blunt_te) if args.naca else io.read_airfoil(args.airfoil)
    first = _first_cell(args, 1e-3)
    for flag, value in (("--tolerance", args.tolerance), ("--max-iterations", args.max_iterations)):
        if value is not None and args.method != "elliptic":
            raise InputError(f"{flag} applies to --method elliptic")
    tolerance = 1e-8 if args.tolerance is None else args.tolerance
    iterations = 300 if args.max_iterations is None else args.max_iterations
    result = cascade_grid(foil, args.pitch, chord=args.chord, stagger=args.stagger, inlet_angle=args.inlet_angle,
                          outlet_angle=args.outlet_angle, ni=args.ni, nj=args.nj, blade_points=args.blade_points,
                          first_cell=first, upstream=args.upstream, downstream=args.downstream,
                          orthogonal=not args.linear, topology=args.topology, o_thickness=args.o_thickness,
                          periodic_shift=_periodic_shift_arg(args.periodic_shift), method=args.method,
                          tolerance=tolerance, max_iterations=iterations, progress=True)
    report = result.report()
    for note in report["notes"]:
        print(f"note: {note}")
    _refuse_unconverged(report, tolerance)
    out = Path(args.output)
    _write_structured(result.multiblock, out, fmt)
    print(f"wrote {out}: {len(result.multiblock.blocks)} block(s) ({result.topology}-grid, {result.method}, "
          f"stagger {result.stagger:.4g} deg, pitch {args.pitch:g} chords, {report['seconds'] * 1e3:.0f} ms)")
    keys = ("folded_cells", "max_skew_deg", "max_normal_growth", "max_tangential_growth",
            "wall_orthogonality_max_deviation_deg", "wall_orthogonality_max_deviation_deg_orthogonal_part",
            "first_cell_min", "first_cell_max",
            "periodic_max_mismatch")
    for key in keys:
        if report[key] is not None:
            print(f"  {key:52s} {report[key]:.4g}")
    report_path = out.with_name(out.stem + "-report.json")
    report_path.write_text(json.dumps(report, indent=2) + "\n")
    print(f"wrote {report_path}")
    if args.plot:
        picture, wall = plot_cascade(result, args.plot,
                                     title=f"{foil.name or 'blade'} cascade: {result.topology}-grid, three passages")
        print(f"wrote {picture} and {wall}")
    return 0


def cmd_phantom(args) -> int:
    from ..examples.phantoms import make_phantom

    phantom = make_phantom(args.kind, tuple(args.shape), tuple(args.spacing), seed=args.seed, noise=args.noise,
                           blur=args.blur, clutter=args.clutter, generations=args.generations, radius=args.radius)
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    image, truth = phantom.write(out)
    print(f"wrote {image}: {phantom.volume} ({phantom.truth.info['seconds']:.1f} s)")
    print(f"wrote {truth}: {phantom.truth}")
    x, y, z = phantom.truth.seed_point
    print(f"seed point in the root vessel (the ostium), mm: --seed {x:.6g} {y:.6g} {z:.6g}")
    return 0


def _seeds(args) -> tuple[list, str]:
    """The seeds of --seed (mm) or --seed-voxel (indices) and which of the two they are."""
    if args.seed is not None and args.seed_voxel is not None:
        raise InputError("give --seed (mm) or --seed-voxel (indices), not both")
    if args.seed is None and args.seed_voxel is None:
        raise InputError("give a seed: --seed X Y Z (mm) or --seed-voxel I J K")
    return (args.seed, "physical") if args.seed is not None else (args.seed_voxel, "voxel")


def _add_y_plus_arguments(p) -> None:
    p.add_argument("--y-plus", type=float,
                   help="target y+ of the first cell: its height from a turbulent flat-plate estimate at the chord "
                        "Reynolds number (needs --reynolds; instead of --first-cell)")
    p.add_argument("--reynolds", type=float, help="chord Reynolds number, for --y-plus")


def _add_seed_arguments(p) -> None:
    p.add_argument("--seed", nargs=3, type=float, action="append", metavar=("X", "Y", "Z"),
                   help="seed point in patient coordinates, mm (repeat for several seeds)")
    p.add_argument("--seed-voxel", nargs=3, type=int, action="append", metavar=("I", "J", "K"),
                   help="seed as voxel indices i, j, k (repeat for several seeds)")
    p.add_argument("--lower", type=float, help="lowest intensity in the vessel, image units (default: estimated)")
    p.add_argument("--upper", type=float, help="highest intensity in the vessel, image units (default: none)")
    p.add_argument("--radius", type=float, default=5.0,
                   help="mm: neighbourhood of the seeds used to estimate the threshold [5]")


def cmd_surface(args) -> int:
    import json

    from ..examples.phantoms import read_truth, truth_path
    from ..io.surfaces import SURFACE_EXTENSIONS, write_surface
    from ..io.volumes import read_volume, volume_format, write_volume
    from ..pipeline.vessel import extract_vessel_surface

    # Every output is checked before the work, not after it.
    out = Path(args.output)
    if out.suffix.lower() not in SURFACE_EXTENSIONS:
        raise InputError(f"cannot write a surface as {out.suffix!r}: use one of {', '.join(SURFACE_EXTENSIONS)}")
    if args.mask:
        volume_format(args.mask)  # InputError for an extension no volume format has
    if args.no_loop_removal and (args.keep_rings or args.keep_ring):
        raise InputError("--keep-rings and --keep-ring go with loop removal, not with --no-loop-removal")
    stem = out.with_suffix("")
    report_path = Path(args.report) if args.report else stem.with_name(stem.name + "-report.json")
    for path in [out, report_path] + ([Path(args.mask)] if args.mask else []):
        path.parent.mkdir(parents=True, exist_ok=True)
    volume = read_volume(args.image)
    seeds, seeds_in = _seeds(args)
    truth = None
    if args.truth:
        truth = read_truth(args.truth)
    else:
        try:
            beside = truth_path(args.image)
            truth = read_truth(beside) if beside.exists() else None
        except InputError:
            truth = None  # a DICOM folder or an odd name: no truth beside it
    result = extract_vessel_surface(volume, seeds, seeds_in=seeds_in, lower=args.lower, upper=args.upper,
                                    radius_mm=args.radius, remove_loops=not args.no_loop_removal,
                                    keep_rings=True if args.keep_rings else (args.keep_ring or False),
                                    smoothing_mm=args.smoothing, truth=truth,
                                    progress=None)
    write_surface(out, result.surface)
    report = result.report()
    if args.mask:
        write_volume(args.mask, result.mask)
    if not args.no_pictures:
        from ..plot.image import plot_mip, render_surface

        mip = stem.with_name(stem.name + "-mip.png")
        picture = stem.with_name(stem.name + ".png")
        plot_mip(volume, mip, mask=result.mask)
        render_surface(result.surface, picture)
        report["pictures"] = [str(mip), str(picture)]
    report_path.write_text(json.dumps(report, indent=2, default=float, allow_nan=False) + "\n")
    print(result)
    print(f"wrote {out} and {report_path}")
    return 0


def cmd_segment(args) -> int:
    import numpy as np

    from ..image.region_growing import connected_threshold, estimate_thresholds
    from ..io.volumes import read_volume, write_volume

    volume = read_volume(args.image)
    seeds, seeds_in = _seeds(args)
    lower, upper = args.lower, args.upper
    if lower is None and upper is None:
        lower, upper = estimate_thresholds(volume, seeds, args.radius, seeds_in=seeds_in)
        print(f"estimated thresholds: [{lower:g}, {upper:g}] (Otsu within {args.radius:g} mm of the seeds)")
    mask = connected_threshold(volume, seeds, lower, upper, seeds_in=seeds_in, progress=None)
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    loops = None
    if args.remove_loops or args.keep_rings or args.keep_ring:
        from ..image.loop_removal import remove_loops

        if not args.remove_loops:
            raise InputError("--keep-rings and --keep-ring go with --remove-loops")
        keep = True if args.keep_rings else (args.keep_ring or False)
        loops = remove_loops(mask, seeds, seeds_in=seeds_in, keep_rings=keep, progress=None)
        mask = loops.mask
    write_volume(out, mask)
    count = int(mask.data.sum())
    print(f"wrote {out}: {count} voxels, {count * float(np.prod(volume.spacing)):.1f} mm^3")
    if loops is not None:
        from ..files import atomic_write
        from ..io.volumes import volume_format

        report = out.with_name(out.name[: -len(volume_format(out))] + ".loops.json")
        with atomic_write(report, binary=False) as fh:
            json.dump(loops.report(), fh, indent=2)
            fh.write("\n")
        print(loops)
        print(f"wrote {report}")
    return 0


def cmd_volume_info(args) -> int:
    from ..io.volumes import read_volume

    volume = read_volume(args.file)
    lo, hi = volume.value_range()
    info = {"file": str(args.file), "size_ijk": list(volume.size), "array_shape_kji": list(volume.shape),
            "dtype": str(volume.data.dtype), "spacing_mm": list(volume.spacing), "origin_mm": volume.origin.tolist(),
            "direction": volume.direction.tolist(), "bounds_mm": volume.bounds.tolist(), "value_range": [lo, hi],
            "bytes": volume.nbytes}
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(f"{args.file}")
    print(f"  size (i, j, k)    {' x '.join(str(n) for n in volume.size)} voxels, {volume.data.dtype}, "
          f"{volume.nbytes / 2**20:.1f} MiB (array data[k, j, i])")
    print(f"  spacing           {' x '.join(f'{s:g}' for s in volume.spacing)} mm")
    print(f"  origin            ({', '.join(f'{v:g}' for v in volume.origin)}) mm")
    for n, row in enumerate(volume.direction):
        label = "direction" if n == 0 else ("(columns: i j k)" if n == 1 else "")
        print(f"  {label:17s} [{' '.join(f'{v:9.6f}' for v in row)}]")
    print(f"  bounds            {volume.bounds[0].round(4).tolist()} .. {volume.bounds[1].round(4).tolist()} mm")
    print(f"  value range       {lo:g} .. {hi:g}")
    return 0


def cmd_demo(args) -> int:
    from ..pipeline.demo import run_demo

    run_demo(Path(args.output))
    return 0


def build_parser() -> argparse.ArgumentParser:
    from ..examples.registry import ALL
    from ..plot.grids import DEFAULT_METRIC

    parser = argparse.ArgumentParser(
        prog="meshloom",
        description="meshloom: structured CFD grids and image-based vascular meshes. "
                    "Lengths are in the units of the input coordinates (e.g. chords or mm).")
    parser.add_argument("--version", action="version", version=f"meshloom {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("build", help="build the structured grids of a TOML job file",
                       description="Build the blocks of a TOML job file (see meshloom.structured.jobs for the "
                                   "format; an example ships in meshloom/data/jobs/channel.toml), check their "
                                   "connections, write the grid, a quality report and optionally a PNG.")
    p.add_argument("job", help="job file (.toml)")
    p.add_argument("-o", "--output", help="output folder (default: the job file's folder)")
    p.add_argument("--format", choices=sorted(_FORMATS),
                   help=f"grid file format (default: the job's [output] format, else {_format_help(_FORMATS)})")
    p.add_argument("--plot", help="also write a PNG of the grid and its quality to this path")
    p.set_defaults(func=cmd_build)

    p = sub.add_parser("quality", help="print a quality summary of a grid file",
                       description="Per-block quality summary of a Plot3D (.x, .xyz, .p3d, .g), .vts or .vtm file: "
                                   "folded cells, Jacobians, skewness, orthogonality, aspect and stretching ratios.")
    p.add_argument("grid", help="grid file")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=cmd_quality)

    p = sub.add_parser("plot", help="draw a grid and its quality to PNG",
                       description="Draw the grid lines and a per-cell quality field to a PNG (matplotlib).")
    p.add_argument("grid", help="grid file")
    p.add_argument("-o", "--output", required=True, help="PNG file to write")
    p.add_argument("--metric", default=DEFAULT_METRIC,
                   help=f"per-cell field to colour by (default {DEFAULT_METRIC}; also skewness, aspect_ratio, "
                        "jacobian, stretch_i, stretch_j)")
    p.add_argument("--zoom", nargs=4, type=float, metavar=("XMIN", "XMAX", "YMIN", "YMAX"),
                   help="limit the view (coordinate units)")
    p.set_defaults(func=cmd_plot)

    p = sub.add_parser("example", help="build one of the lecture examples",
                       description="Build an example grid (lectures 3.1-3.4: TFI, algebraic maps, successive layers, 3-D hyperbolic marching, 2-D and 3-D elliptic smoothing) and write it.")
    p.add_argument("name", choices=sorted(ALL))
    p.add_argument("-o", "--output", required=True, help="grid file to write (.x, .vts, .vtm)")
    p.add_argument("--format", choices=sorted(_FORMATS),
                   help=f"grid file format (default: {_format_help(_FORMATS)})")
    p.add_argument("--plot", help="also write a PNG to this path")
    p.set_defaults(func=cmd_example)

    p = sub.add_parser("airfoil", help="body-fitted grid around an airfoil",
                       description="Grid around a NACA section or an airfoil coordinate file (Selig or Lednicer "
                                   "format). Lengths are in chords.")
    src = p.add_argument_group("geometry")
    src.add_argument("--naca", help="NACA 4- or 5-digit designation, e.g. 0012, 2412, 23012")
    src.add_argument("--airfoil", help="airfoil coordinate file (.dat, Selig or Lednicer format)")
    src.add_argument("--blunt-te", action="store_true", help="NACA sections: keep the standard blunt trailing edge")
    p.add_argument("--topology", default="C", choices=["C", "O", "H"],
                   help="C: wake cut, the usual choice (default; around a blunt trailing edge a base block fills "
                        "the wake); O: branch cut, closes around blunt trailing edges; H: upper and lower blocks "
                        "meeting on the cuts ahead of and behind the airfoil (sharp trailing edges)")
    p.add_argument("--ni", type=int, default=350, help="points around the airfoil (and along the wake for C) [350]")
    p.add_argument("--nj", type=int, help="points from the wall to the farfield [100; set by --max-growth]")
    p.add_argument("--first-cell", type=float, help="first-cell height at the wall, chords [1e-5]")
    _add_y_plus_arguments(p)
    p.add_argument("--farfield", type=float, default=15.0, help="distance of the outer boundary, chords [15]")
    p.add_argument("--max-growth", type=float,
                   help="largest ratio of consecutive wall-normal spacings, e.g. 1.15: sets nj (instead of --nj) "
                        "to the fewest points that reach the farfield from the first cell within it")
    p.add_argument("--method", default="hyperbolic", choices=["hyperbolic", "elliptic", "layers"],
                   help="grid solver; an H-grid is algebraic (TFI: hyperbolic and layers do not apply, the "
                        "report says tfi), and elliptic then solves its blocks with wall control on the surface "
                        "[hyperbolic]")
    p.add_argument("--interior-control", choices=["initial", "thomas-middlecoff", "none"],
                   help="elliptic method: interior control functions. initial: from the hyperbolic grid (keeps its "
                        "point distributions, default); thomas-middlecoff: from the boundary point distributions, "
                        "blended across; none: plain Winslow off the wall. Around airfoils only initial works: "
                        "the other two fold the grid (an error says where) [initial]")
    _add_solve_limits(p, 200)
    p.add_argument("-o", "--output", required=True,
                   help="grid file to write; its ending sets the format unless --format is given")
    p.add_argument("--format", choices=AIRFOIL_FORMATS,
                   help=f"grid file format; cgns and su2 carry the cuts and the boundary conditions "
                        f"(default: {_format_help(AIRFOIL_FORMATS)})")
    p.add_argument("--plot", help="also write a PNG of the grid and its quality, and a near-wall zoom "
                                  "(NAME-wall.png beside it)")
    p.set_defaults(func=cmd_airfoil)

    p = sub.add_parser("cascade", help="H-, O- or C-type grid through a blade-cascade passage",
                       description="Grid through one passage of a linear cascade: periodic boundaries one pitch "
                                   "apart (matched point for point), the suction side of one blade and the "
                                   "pressure side of the next as walls, inflow and outflow extensions. x is axial, "
                                   "y tangential; angles are degrees from the axial direction, positive toward +y. "
                                   "Lengths are in chords.")
    src = p.add_argument_group("geometry")
    src.add_argument("--naca", help="NACA 4- or 5-digit blade section, e.g. 0012, 6412 (sharp trailing edge "
                                    "unless --blunt-te)")
    src.add_argument("--airfoil", help="blade section coordinate file (.dat, Selig or Lednicer format; an open "
                                       "trailing edge is a blunt one)")
    src.add_argument("--blunt-te", action="store_true",
                     help="NACA sections: keep the standard blunt trailing edge (a base block fills the wake "
                          "behind it; the O block closes around it)")
    src.add_argument("--chord", type=float, default=1.0, help="blade chord in output units [1]")
    src.add_argument("--pitch", type=float, required=True, help="blade spacing (tangential, y), chords")
    src.add_argument("--stagger", type=float,
                     help="stagger angle, deg: the chord line's angle to the axial direction, the blade turned "
                          "about its leading edge (positive lifts the trailing edge); default: the mean of "
                          "--inlet-angle and --outlet-angle")
    src.add_argument("--inlet-angle", type=float,
                     help="inlet flow angle, deg from axial: direction of the upstream extension "
                          "(default: the stagger)")
    src.add_argument("--outlet-angle", type=float,
                     help="outlet flow angle, deg from axial: direction of the downstream extension "
                          "(default: the stagger)")
    src.add_argument("--upstream", type=float, default=1.0,
                     help="axial length of the inflow extension ahead of the leading edge, chords [1]")
    src.add_argument("--downstream", type=float, default=1.5,
                     help="axial length of the outflow extension behind the trailing edge, chords [1.5]")
    p.add_argument("--ni", type=int, default=161, help="points from inlet to outlet [161]")
    p.add_argument("--nj", type=int, default=49, help="points across the passage, blade to blade [49]")
    p.add_argument("--blade-points", type=int, help="of the ni points, those on the suction side of blade 0 "
                                                         "(the H passage's pressure side gets M2 - M1 more with a "
                                                         "periodic shift M1,M2, auto's included) [ni / 2]")
    p.add_argument("--first-cell", type=float, help="first-cell height at the blade walls, chords [1e-3]")
    _add_y_plus_arguments(p)
    p.add_argument("--topology", default="H", choices=["H", "O", "C"],
                   help="H: one block between the blades (default); O: an O block around the blade (lines leave "
                        "the wall orthogonally) inside an H block of the passage; C: a C block around the blade "
                        "and its wake to the outlet inside an H block")
    p.add_argument("--o-thickness", type=float, default=None,
                   help="O and C topologies: thickness of the block around the blade, chords [0.1; a C block "
                        "that folds at the outlet plane at 0.1 is built 0.05 (then 0.025) thick, with a note]")
    p.add_argument("--linear", action="store_true",
                   help="linear TFI only (no Hermite blending: walls not orthogonal, first cell approximate)")
    p.add_argument("--method", default="algebraic", choices=["algebraic", "elliptic"],
                   help="algebraic: transfinite interpolation (Hermite at the walls away from the blade edges); "
                        "elliptic (H topology): the passage then solved by the elliptic equations with wall control "
                        "on both blades, lines orthogonal to them with --first-cell everywhere but at the edges, "
                        "periodic lines held [algebraic]")
    _add_solve_limits(p, 300)
    p.add_argument("--periodic-shift", default="auto", metavar="auto|none|M|M1,M2",
                   help="index offset of the periodic point pairs: point i of the lower periodic line is matched "
                        "with point i + M of the upper one (still one pitch up), so that the lines across the "
                        "inflow and outflow extensions run nearly normal to the flow instead of along the pitch "
                        "(less skew; the inlet and outlet become saw-toothed, their parts along the periodic lines "
                        "inflow/outflow). auto: offsets per extension from the flow angle, pitch and spacing, kept "
                        "only where the worst passage cell is no worse than with none; none: i <-> i (axial inlet "
                        "and outlet, axial matching); M: both extensions; M1,M2: upstream, downstream (O and C "
                        "topologies: M2 - M1 even) [auto]")
    p.add_argument("-o", "--output", required=True,
                   help="grid file to write; its ending sets the format unless --format is given")
    p.add_argument("--format", choices=CASCADE_FORMATS,
                   help="grid file format; cgns and su2 carry the boundary conditions (and cgns the periodic "
                        f"connections) (default: {_format_help(CASCADE_FORMATS)})")
    p.add_argument("--plot", help="also write a PNG of three passages and their quality, and a zoom on a blade's "
                                  "leading edge with its wall cells on both sides (NAME-wall.png beside it)")
    p.set_defaults(func=cmd_cascade)

    p = sub.add_parser("phantom", help="vascular phantom image with its exact geometry",
                       description="Render a vascular phantom (partial-volume voxels, background clutter, Gaussian "
                                   "scanner blur, noise) and write the image plus its ground truth (centerlines, "
                                   "radii, branches; the exact signed distance follows from them) as "
                                   "<name>.truth.json beside it. Lengths are in mm; intensities run from 0 "
                                   "(background) to 1 (vessel).")
    p.add_argument("--kind", default="tree", choices=["tree", "tube", "torus", "kissing"],
                   help="tree: tapered, curved, bifurcating tubes over several generations (default); tube: one "
                        "curved tube of constant radius; torus: a ring (genus 1); kissing: two branches crossing "
                        "0.1 mm apart (a loop in the image, none in the truth)")
    p.add_argument("--shape", nargs=3, type=int, default=[256, 256, 160], metavar=("NX", "NY", "NZ"),
                   help="voxels along x, y, z (i, j, k) [256 256 160]")
    p.add_argument("--spacing", nargs=3, type=float, default=[0.3, 0.3, 0.4], metavar=("SX", "SY", "SZ"),
                   help="voxel size along x, y, z, mm [0.3 0.3 0.4]")
    p.add_argument("--noise", type=float, default=0.05,
                   help="noise standard deviation as a fraction of the vessel/background contrast [0.05]")
    p.add_argument("--blur", type=float, default=0.3, help="scanner blur: Gaussian PSF standard deviation, mm [0.3]")
    p.add_argument("--clutter", type=float, default=0.3,
                   help="brightest background blob as a fraction of the contrast, below 1; 0 for none [0.3]")
    p.add_argument("--generations", type=int, default=5, help="tree: branching generations [5]")
    p.add_argument("--radius", type=float,
                   help="mm: root radius of a tree, radius of the tube, minor radius of the torus "
                        "(default: a fraction of the box)")
    p.add_argument("--seed", type=int, default=0, help="random seed: the same seed gives the same phantom [0]")
    p.add_argument("-o", "--output", required=True,
                   help="image file (.nii.gz, .nii, .nrrd, .nhdr, .mha, .mhd, .vti, .npy, .npz)")
    p.set_defaults(func=cmd_phantom)

    p = sub.add_parser("segment", help="connected-threshold segmentation of a vessel from seed points",
                       description="Grow the vessel from seed points through voxel faces over the voxels with "
                                   "LOWER <= value <= UPPER, then remove contacts by an edge or a corner so that "
                                   "the mask's surface splits exactly as its face-connected components do. Writes "
                                   "a uint8 mask (1 = vessel) with the image's spacing, origin and direction. "
                                   "Without --lower/--upper the threshold is estimated by Otsu's method on the "
                                   "voxels within --radius mm of the seeds.")
    p.add_argument("image", help="volume file or DICOM folder")
    _add_seed_arguments(p)
    p.add_argument("-o", "--output", required=True,
                   help="mask file (.nii.gz, .nii, .nrrd, .nhdr, .mha, .mhd, .vti, .npy, .npz)")
    p.add_argument("--remove-loops", action="store_true",
                   help="cut the mask's loops (false contacts between vessels) so that it is a tree of genus 0; "
                        "writes the loop report as <mask>.loops.json beside the mask")
    p.add_argument("--keep-rings", action="store_true",
                   help="with --remove-loops: keep every loop (report them, cut none)")
    p.add_argument("--keep-ring", nargs=3, type=float, action="append", metavar=("X", "Y", "Z"),
                   help="with --remove-loops: keep the loop passing nearest this point (mm, or voxel indices "
                        "with --seed-voxel; repeat for several rings)")
    p.set_defaults(func=cmd_segment)

    p = sub.add_parser("surface", help="vessel surface from an image: segment, remove loops, Marching Tetrahedra",
                       description="Segment the vessel grown from the seeds (as 'meshloom segment'), cut every loop "
                                   "of the segmentation where its cross-section is smallest so that the vessel is a "
                                   "tree (genus 0), and extract its surface by Marching Tetrahedra from the image "
                                   "inside the segmentation: closed, 2-manifold, oriented outward, in patient "
                                   "coordinates (mm), with exactly the segmentation's topology. Writes the surface, "
                                   "a JSON report (topology, loops cut, volume, timings; distance to the exact "
                                   "surface when a phantom's .truth.json lies beside the image), a maximum-intensity "
                                   "projection with the segmentation outline (NAME-mip.png) and a rendering "
                                   "(NAME.png).")
    p.add_argument("image", help="volume file or DICOM folder")
    _add_seed_arguments(p)
    p.add_argument("--keep-rings", action="store_true",
                   help="keep every loop of the vessel (real rings) instead of cutting them")
    p.add_argument("--keep-ring", nargs=3, type=float, action="append", metavar=("X", "Y", "Z"),
                   help="keep the loop passing nearest this point, mm (voxel indices with --seed-voxel; "
                        "repeat for several rings)")
    p.add_argument("--no-loop-removal", action="store_true", help="skip loop removal: the surface keeps every loop")
    p.add_argument("--smoothing", type=float,
                   help="mm: Gaussian smoothing of the image before the surface is extracted, standard deviation "
                        "[half the smallest voxel spacing; 0 = none]")
    p.add_argument("-o", "--output", required=True, help="surface file (.vtp, .stl, .ply, .obj, .vtk, .vtu)")
    p.add_argument("--report", help="JSON report path (default: NAME-report.json beside the surface)")
    p.add_argument("--mask", help="also write the final (loop-free) segmentation to this volume file")
    p.add_argument("--truth", help="phantom truth (.truth.json) to measure the surface against "
                                   "(default: the one beside the image, if any)")
    p.add_argument("--no-pictures", action="store_true", help="do not write the MIP and rendered PNGs")
    p.set_defaults(func=cmd_surface)

    p = sub.add_parser("volume-info", help="print the geometry and value range of a volume image",
                       description="Print size, spacing (mm), origin (mm), direction (columns: the physical "
                                   "directions of the i, j, k axes, ITK/LPS), bounds and value range of a volume "
                                   "file or a DICOM series folder.")
    p.add_argument("file", help="volume file or DICOM folder")
    p.add_argument("--json", action="store_true", help="print the information as JSON")
    p.set_defaults(func=cmd_volume_info)

    p = sub.add_parser("demo", help="build every example, with quality reports and pictures",
                       description="Build the example grids, write them (Plot3D, VTK), their quality "
                                   "summaries and PNG pictures into a folder, and a summary.md.")
    p.add_argument("-o", "--output", default="demo-output", help="folder to write (default demo-output)")
    p.set_defaults(func=cmd_demo)
    return parser


# Values that start like a negative number: argparse takes -1 and -1.5 for numbers, but -1e-5, -inf
# and a periodic shift -2,3 for options.
_NEGATIVE = re.compile(r"-(\d|\.\d|inf|nan)", re.IGNORECASE)


def _negative_values(parser: argparse.ArgumentParser, argv: list[str]) -> list[str]:
    """``argv`` with "--first-cell -1e-5" as "--first-cell=-1e-5" for every option taking one number
    (or a periodic shift), so that such a value reaches the command's own check (an InputError
    naming it) instead of argparse's "expected one argument"."""
    # Only the named command's options: one name can take one number in one command and three in
    # another (phantom --seed N against segment --seed X Y Z).
    commands = {name: command for sub in parser._actions if isinstance(sub, argparse._SubParsersAction)
                for name, command in sub.choices.items()}
    at = next((k for k, arg in enumerate(argv) if arg in commands), None)
    if at is None:
        return argv
    takes_number = {option for action in commands[argv[at]]._actions
                    if (action.type in (float, int) or action.dest == "periodic_shift") and action.nargs is None
                    for option in action.option_strings}
    out = argv[:at + 1]
    for arg in argv[at + 1:]:
        if out[-1] in takes_number and _NEGATIVE.match(arg):
            out[-1] = f"{out[-1]}={arg}"
        else:
            out.append(arg)
    return out


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(_negative_values(parser, sys.argv[1:] if argv is None else list(argv)))
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    try:
        return args.func(args)
    except (InputError, MeshingError, OSError) as err:  # OSError: an unwritable -o or --plot, no traceback
        print(f"meshloom {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"meshloom {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
