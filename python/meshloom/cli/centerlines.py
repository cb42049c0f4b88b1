"""meshloom centerlines: centerlines, radii, the branch graph and bifurcation angles of a vessel from
an image (with a seed) or a surface (pipeline.centerline_run)."""
from __future__ import annotations

from pathlib import Path

from .._core import InputError
from ..centerline.reconstruct import FIT_FROM, FIT_TO
from ..io.surfaces import SURFACE_EXTENSIONS
from .options import add_seed_arguments, seeds

# The extraction's options on the command line: flag -> (keyword, type, help with unit and default).
EXTRACTION = {
    "--cross-section-threshold": ("cross_section_threshold", float,
                                  ("a tetrahedron face is a cross-section candidate when |n_face . v| is below this at "
                                  "its three corners (the cosine between the face's normal and the wall vectors; "
                                  "smaller is stricter) [0.3]")),
    "--min-directions": ("min_directions", int,
                         ("noise rule: a center point counts when wall points point at it from at least this many of "
                         "the angular sectors around it [3 of 8]")),
    "--gap-distance": ("gap_distance", float, "line ends join lines within this many local radii [3]"),
    "--spur-length": ("spur_length", float, "side branches shorter than this many local radii are removed [1.5]"),
    "--spacing": ("spacing", float, ("mm between the output centerline points (0: the wall points' median "
                                    "spacing) [0]")),
}


def add_command(sub) -> None:
    """The parser of centerlines."""
    p = sub.add_parser("centerlines", help="centerlines with radii, branch graph and bifurcation angles of a vessel",
                       description="Centerlines of a vessel tree by the vector field on its wall (chapter 7.3): "
                                   "the wall points with inward vectors (an image's sub-voxel boundary points of "
                                   "the vessel grown from the seed, or a surface's vertices with inward normals), "
                                   "a Delaunay tetrahedrization, the singular points of the field in the faces "
                                   "that cross the vessel, connected through the tetrahedra into branches between "
                                   "ends and branch points. An image's ends are where it cuts the vessel; a "
                                   "surface's open ends (inlets, outlets) are branch ends, the largest the root, "
                                   "with no picking. Writes the centerlines (.vtp: point array Radius in mm, cell "
                                   "arrays BranchId and ParentBranchId, one polyline per branch, the polylines of a "
                                   "branch point sharing it), NAME-report.json (branches, bifurcations with their "
                                   "angles, the segment table, the saccular aneurysms found, which the centerlines "
                                   "pass, timings; the errors against the exact axes when a "
                                   "phantom's .truth.json lies beside the image), NAME-mip.png (images) and "
                                   "NAME.png. Lengths in mm, angles in degrees.")
    p.add_argument("input", help="volume file or DICOM folder (with --seed), or a surface file "
                                 f"({', '.join(SURFACE_EXTENSIONS)}), closed or with open ends")
    add_seed_arguments(p)
    p.add_argument("-o", "--output", required=True, help="centerline file (.vtp)")
    p.add_argument("--report", help="JSON report file [NAME-report.json beside the output]")
    p.add_argument("--reconstruction", metavar="SURFACE",
                   help="also write the tree reconstructed from truncated cones as one closed surface "
                        f"({', '.join(SURFACE_EXTENSIONS)})")
    p.add_argument("--resolution", type=float,
                   help="mm: lattice spacing of the reconstruction [a quarter of the smallest radius]")
    p.add_argument("--table", metavar="CSV", help="also write the segment table (one row per branch: length, "
                                                  "tortuosity, mean/min/max radius, volume, lateral area) as CSV")
    p.add_argument("--fit", nargs=2, type=float, default=[FIT_FROM, FIT_TO], metavar=("FROM", "TO"),
                   help="bifurcation vectors: each branch's direction is the line fitted to its centerline from "
                        "FROM to TO radii (the parent's at the branch point) past the branch point (nearer, the "
                        "junction bends the centerline) "
                        f"[{FIT_FROM:g} {FIT_TO:g}]")
    p.add_argument("--units", default="mm", choices=["mm", "cm", "m", "um"],
                   help="length unit of a surface file's coordinates [mm]")
    for flag, (_, kind, text) in EXTRACTION.items():
        p.add_argument(flag, type=kind, help=text)
    p.add_argument("--truth", help="a phantom's .truth.json to score the centerlines against (default: the one "
                                   "beside the image, if any)")
    p.add_argument("--no-pictures", action="store_true", help="skip the two pictures")
    p.set_defaults(func=run_centerlines)


def run_centerlines(args) -> int:
    from ..io.surfaces import read_surface
    from ..io.volumes import read_volume
    from ..pipeline.centerline_run import centerline_files, run_centerlines as run
    from ..pipeline.vessel_run import phantom_truth

    files = centerline_files(args.output, report=args.report, reconstruction=args.reconstruction, table=args.table,
                             pictures=not args.no_pictures)  # every output checked before the work
    options = {keyword: getattr(args, flag[2:].replace("-", "_")) for flag, (keyword, _, _) in EXTRACTION.items()}
    is_surface = Path(args.input).suffix.lower() in SURFACE_EXTENSIONS
    common = dict(fit_from=args.fit[0], fit_to=args.fit[1], resolution=args.resolution, say=print, **options)
    if is_surface:
        if args.seed or args.seed_voxel or args.lower is not None or args.upper is not None:
            raise InputError("a surface takes no seed or thresholds: its open ends are the branch ends, the "
                             "largest the root")
        truth = phantom_truth(args.input, args.truth) if args.truth else None
        run(read_surface(args.input), files, units=args.units, truth=truth, **common)
        return 0
    points, seeds_in = seeds(args)
    volume = read_volume(args.input)
    run(volume, files, seeds=points, seeds_in=seeds_in, lower=args.lower, upper=args.upper, radius_mm=args.radius,
        truth=phantom_truth(args.input, args.truth), **common)
    return 0
