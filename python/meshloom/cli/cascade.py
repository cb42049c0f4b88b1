"""meshloom cascade: the grid through a blade-cascade passage (pipeline.cascade_run)."""
from __future__ import annotations

import re

from .options import (add_solve_limits, add_y_plus_arguments, first_cell, format_help, output_format, section,
                      solve_limits)

# The formats the command writes; the names are a contract: scripts pass them.
CASCADE_FORMATS = ("plot3d-ascii", "plot3d", "cgns", "su2")


def add_command(sub) -> None:
    """The parser of cascade."""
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
    add_y_plus_arguments(p)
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
    add_solve_limits(p, 300)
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
                        f"connections) (default: {format_help(CASCADE_FORMATS)})")
    p.add_argument("--plot", help="also write a PNG of three passages and their quality, and a zoom on a blade's "
                                  "leading edge with its wall cells on both sides (NAME-wall.png beside it)")
    p.set_defaults(func=run_cascade)


def periodic_shift(text: str):
    """--periodic-shift: auto, none, M (both ends) or M1,M2 (upstream, downstream)."""
    # ASCII digits only: str.isdigit() passes "²", which int() refuses.
    if re.fullmatch(r"\s*[+-]?[0-9]+\s*(,\s*[+-]?[0-9]+\s*)?", text):
        values = [int(p) for p in text.split(",")]
        return values[0] if len(values) == 1 else tuple(values)
    return text  # auto / none, or a bad value the grid generator names (InputError)


def run_cascade(args) -> int:
    from ..pipeline.cascade_run import run_cascade as run

    fmt = output_format(args.output, args.format, CASCADE_FORMATS)  # before the work
    foil = section(args, n=1001)
    first = first_cell(args, 1e-3)
    tolerance, iterations = solve_limits(args, 300)
    run(foil, args.pitch, args.output, fmt, plot=args.plot, tolerance=tolerance, say=print, chord=args.chord,
        stagger=args.stagger, inlet_angle=args.inlet_angle, outlet_angle=args.outlet_angle, ni=args.ni, nj=args.nj,
        blade_points=args.blade_points, first_cell=first, upstream=args.upstream, downstream=args.downstream,
        orthogonal=not args.linear, topology=args.topology, o_thickness=args.o_thickness,
        periodic_shift=periodic_shift(args.periodic_shift), method=args.method, max_iterations=iterations,
        progress=True)
    return 0
