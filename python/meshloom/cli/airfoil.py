"""meshloom airfoil: the grid around a NACA section or an airfoil file (pipeline.airfoil_run)."""
from __future__ import annotations

from .options import (add_solve_limits, add_y_plus_arguments, first_cell, format_help, output_format, section,
                      solve_limits)

# The formats the command writes; the names are a contract: scripts pass them.
AIRFOIL_FORMATS = ("plot3d-ascii", "plot3d", "vts", "cgns", "su2")


def add_command(sub) -> None:
    """The parser of airfoil."""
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
    add_y_plus_arguments(p)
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
    add_solve_limits(p, 200)
    p.add_argument("-o", "--output", required=True,
                   help="grid file to write; its ending sets the format unless --format is given")
    p.add_argument("--format", choices=AIRFOIL_FORMATS,
                   help=f"grid file format; cgns and su2 carry the cuts and the boundary conditions "
                        f"(default: {format_help(AIRFOIL_FORMATS)})")
    p.add_argument("--plot", help="also write a PNG of the grid and its quality, and a near-wall zoom "
                                  "(NAME-wall.png beside it)")
    p.set_defaults(func=run_airfoil)


def run_airfoil(args) -> int:
    from ..pipeline.airfoil_run import run_airfoil as run

    fmt = output_format(args.output, args.format, AIRFOIL_FORMATS)  # before the work
    foil = section(args)
    first = first_cell(args, 1e-5)
    tolerance, iterations = solve_limits(args, 200, ("--interior-control", args.interior_control))
    nj = args.nj if args.nj is not None or args.max_growth is not None else 100
    run(foil, args.output, fmt, plot=args.plot, tolerance=tolerance, max_growth=args.max_growth, say=print,
        topology=args.topology, ni=args.ni, nj=nj, first_cell=first, farfield=args.farfield, method=args.method,
        progress=True, interior_control=args.interior_control or "initial", max_iterations=iterations)
    return 0
