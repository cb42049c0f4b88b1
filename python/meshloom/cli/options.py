"""What the commands share: the format a file name asks for, options that several commands take
(--y-plus/--reynolds, --tolerance/--max-iterations, the seeds), the values they turn into, and the
rewriting that lets a negative number such as -1e-5 reach a command's own checks."""
from __future__ import annotations

import argparse
import re
from pathlib import Path

from .._core import InputError

# What a file name's ending says: the formats it can hold, the first one the default.
PLOT3D_ENDINGS = (".x", ".xyz", ".p3d", ".g")
ENDING_FORMATS = {".cgns": ("cgns",), ".su2": ("su2",), ".vts": ("vts",), ".vtm": ("vtm",),
                  **{ending: ("plot3d-ascii", "plot3d") for ending in PLOT3D_ENDINGS}}


def format_help(formats: tuple[str, ...]) -> str:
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


def section(args, **naca_options):
    """The section of --naca (with ``naca_options``) or of the --airfoil file."""
    from .. import io
    from ..airfoil.section import naca

    if bool(args.naca) == bool(args.airfoil):
        raise InputError("give exactly one of --naca CODE or --airfoil FILE.dat")
    if args.naca:
        return naca(args.naca, **naca_options, sharp_te=not args.blunt_te)
    return io.read_airfoil(args.airfoil)


def add_y_plus_arguments(p) -> None:
    """--y-plus and --reynolds: the first cell from a target y+ (first_cell)."""
    p.add_argument("--y-plus", type=float,
                   help="target y+ of the first cell: its height from a turbulent flat-plate estimate at the chord "
                        "Reynolds number (needs --reynolds; instead of --first-cell)")
    p.add_argument("--reynolds", type=float, help="chord Reynolds number, for --y-plus")


def first_cell(args, default: float) -> float:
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


def add_solve_limits(parser, iterations: int) -> None:
    """--tolerance and --max-iterations of an elliptic solve."""
    parser.add_argument("--tolerance", type=float,
                        help="elliptic method: relative residual to converge to; an unconverged grid is not written "
                             "[1e-8]")
    parser.add_argument("--max-iterations", type=int,
                        help=f"elliptic method: most iterations of the solve [{iterations}]")


def solve_limits(args, iterations: int, *elliptic_only: tuple[str, object]) -> tuple[float, int]:
    """--tolerance and --max-iterations, or 1e-8 and ``iterations`` when not given. InputError for
    any of them, or of the (flag, value) pairs ``elliptic_only`` (checked first), given without
    --method elliptic."""
    for flag, value in (*elliptic_only, ("--tolerance", args.tolerance), ("--max-iterations", args.max_iterations)):
        if value is not None and args.method != "elliptic":
            raise InputError(f"{flag} applies to --method elliptic")
    return (1e-8 if args.tolerance is None else args.tolerance,
            iterations if args.max_iterations is None else args.max_iterations)


def add_seed_arguments(p) -> None:
    """--seed / --seed-voxel (seeds), --lower, --upper and --radius of a segmentation."""
    p.add_argument("--seed", nargs=3, type=float, action="append", metavar=("X", "Y", "Z"),
                   help="seed point in patient coordinates, mm (repeat for several seeds)")
    p.add_argument("--seed-voxel", nargs=3, type=int, action="append", metavar=("I", "J", "K"),
                   help="seed as voxel indices i, j, k (repeat for several seeds)")
    p.add_argument("--lower", type=float, help="lowest intensity in the vessel, image units (default: estimated)")
    p.add_argument("--upper", type=float, help="highest intensity in the vessel, image units (default: none)")
    p.add_argument("--radius", type=float, default=5.0,
                   help="mm: neighbourhood of the seeds used to estimate the threshold [5]")


def seeds(args) -> tuple[list, str]:
    """The seeds of --seed (mm) or --seed-voxel (indices) and which of the two they are."""
    if args.seed is not None and args.seed_voxel is not None:
        raise InputError("give --seed (mm) or --seed-voxel (indices), not both")
    if args.seed is None and args.seed_voxel is None:
        raise InputError("give a seed: --seed X Y Z (mm) or --seed-voxel I J K")
    return (args.seed, "physical") if args.seed is not None else (args.seed_voxel, "voxel")


def keep_rings(args):
    """--keep-rings (True: every loop) or the points of --keep-ring, else False: what
    meshloom.image.remove_loops takes as ``keep_rings``."""
    return True if args.keep_rings else (args.keep_ring or False)


# Values that start like a negative number: argparse takes -1 and -1.5 for numbers, but -1e-5, -inf
# and a periodic shift -2,3 for options.
NEGATIVE = re.compile(r"-(\d|\.\d|inf|nan)", re.IGNORECASE)


def negative_values(parser: argparse.ArgumentParser, argv: list[str]) -> list[str]:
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
        if out[-1] in takes_number and NEGATIVE.match(arg):
            out[-1] = f"{out[-1]}={arg}"
        else:
            out.append(arg)
    return out
