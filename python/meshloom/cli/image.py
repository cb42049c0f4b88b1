"""meshloom phantom, segment, surface and volume-info: vascular phantoms, segmentation, vessel
surfaces (pipeline.segment_run, pipeline.vessel_run) and the geometry of a volume image."""
from __future__ import annotations

import json
from pathlib import Path

from .._core import InputError
from .options import add_seed_arguments, keep_rings, seeds


def add_commands(sub) -> None:
    """The parsers of phantom, segment, surface and volume-info."""
    p = sub.add_parser("phantom", help="vascular phantom image with its exact geometry",
                       description="Render a vascular phantom (partial-volume voxels, background clutter, Gaussian "
                                   "scanner blur, noise) and write the image plus its ground truth (centerlines, "
                                   "radii, branches; the exact signed distance follows from them) as "
                                   "<name>.truth.json beside it. Lengths are in mm; intensities run from 0 "
                                   "(background) to 1 (vessel).")
    p.add_argument("--kind", default="tree",
                   choices=["tree", "tube", "torus", "kissing", "y", "trifurcation", "tapered", "aneurysm"],
                   help="tree: tapered, curved, bifurcating tubes over several generations (default); tube: one "
                        "curved tube of constant radius; torus: a ring (genus 1); kissing: two branches crossing "
                        "0.1 mm apart (a loop in the image, none in the truth); y: a Y bifurcation, daughters 60 "
                        "degrees apart with Murray's-law radii; trifurcation: three daughters 60 degrees apart; "
                        "tapered: a straight tube whose radius halves linearly; aneurysm: a saccular aneurysm (a "
                        "sphere) on the apex of a Y bifurcation of 120 degrees. Their other parameters (angles, "
                        "radii, taper, sac) are set from Python: meshloom.examples.phantoms.make_phantom")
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
                   help="mm: root radius of a tree, radius of the tube, minor radius of the torus, parent radius "
                        "of a y, trifurcation or aneurysm, starting radius of the tapered tube (default: a fraction "
                        "of the box)")
    p.add_argument("--seed", type=int, default=0, help="random seed: the same seed gives the same phantom [0]")
    p.add_argument("-o", "--output", required=True,
                   help="image file (.nii.gz, .nii, .nrrd, .nhdr, .mha, .mhd, .vti, .npy, .npz)")
    p.set_defaults(func=run_phantom)

    p = sub.add_parser("segment", help="connected-threshold segmentation of a vessel from seed points",
                       description="Grow the vessel from seed points through voxel faces over the voxels with "
                                   "LOWER <= value <= UPPER, then remove contacts by an edge or a corner so that "
                                   "the mask's surface splits exactly as its face-connected components do. Writes "
                                   "a uint8 mask (1 = vessel) with the image's spacing, origin and direction. "
                                   "Without --lower/--upper the threshold is estimated by Otsu's method on the "
                                   "voxels within --radius mm of the seeds.")
    p.add_argument("image", help="volume file or DICOM folder")
    add_seed_arguments(p)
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
    p.set_defaults(func=run_segment)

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
    add_seed_arguments(p)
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
    p.set_defaults(func=run_surface)

    p = sub.add_parser("volume-info", help="print the geometry and value range of a volume image",
                       description="Print size, spacing (mm), origin (mm), direction (columns: the physical "
                                   "directions of the i, j, k axes, ITK/LPS), bounds and value range of a volume "
                                   "file or a DICOM series folder.")
    p.add_argument("file", help="volume file or DICOM folder")
    p.add_argument("--json", action="store_true", help="print the information as JSON")
    p.set_defaults(func=run_volume_info)


def run_phantom(args) -> int:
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


def run_segment(args) -> int:
    from ..io.volumes import read_volume
    from ..pipeline.segment_run import run_segment as run

    volume = read_volume(args.image)
    points, seeds_in = seeds(args)
    run(volume, points, args.output, seeds_in=seeds_in, lower=args.lower, upper=args.upper, radius_mm=args.radius,
        remove_loops=args.remove_loops, keep_rings=keep_rings(args), say=print)
    return 0


def run_surface(args) -> int:
    from ..io.volumes import read_volume
    from ..pipeline.vessel_run import phantom_truth, run_vessel, vessel_files

    files = vessel_files(args.output, report=args.report, mask=args.mask)  # every output checked before the work
    if args.no_loop_removal and (args.keep_rings or args.keep_ring):
        raise InputError("--keep-rings and --keep-ring go with loop removal, not with --no-loop-removal")
    files.make_folders()
    volume = read_volume(args.image)
    points, seeds_in = seeds(args)
    run_vessel(volume, points, files, seeds_in=seeds_in, lower=args.lower, upper=args.upper, radius_mm=args.radius,
               remove_loops=not args.no_loop_removal, keep_rings=keep_rings(args), smoothing_mm=args.smoothing,
               truth=phantom_truth(args.image, args.truth), pictures=not args.no_pictures, say=print)
    return 0


def run_volume_info(args) -> int:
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
