"""From an image or a surface to the centerlines and their files (``meshloom centerlines``): the
outputs checked before the work, the centerline tree (meshloom.centerline.extract) written as .vtp
polylines (``Radius``, ``BranchId``, ``ParentBranchId``), its JSON report (branches, bifurcations
with their angles, the segment table, timings, and the errors against a phantom's exact geometry
when its .truth.json lies beside the image), and on request the reconstruction from truncated cones,
the segment table as CSV and the pictures (the image's MIP with the centerlines coloured by radius,
the vessel surface translucent with the centerlines and branch points).

    files = centerline_files("cl.vtp", reconstruction="recon.vtp", table="segments.csv")
    run = run_centerlines(read_volume("tree.nii.gz"), files, seeds=[seed], truth=phantom_truth("tree.nii.gz"))
    print(run.tree, run.report["truth"]["axis_distance_voxel"])
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._core import InputError
from ..centerline.boundary_field import BoundaryField, boundary_field
from ..centerline.extract import extract_from_field
from ..centerline.reconstruct import FIT_FROM, FIT_TO
from ..centerline.tree import CenterlineTree
from ..examples.centerline_truth import compare_centerlines
from ..examples.phantoms import PhantomTruth
from ..files import write_text
from ..image.volume import Volume
from ..io.centerlines import write_centerlines
from ..io.surfaces import SURFACE_EXTENSIONS, write_surface
from ..plot.centerlines import plot_centerlines_mip, render_centerlines
from ..surface.triangle_surface import TriangleSurface
from .grid_files import Say, silent
from .vessel_surface import mask_surface

__all__ = ["CenterlineFiles", "CenterlineRun", "centerline_files", "run_centerlines"]


@dataclass
class CenterlineFiles:
    """Where run_centerlines writes: the centerlines (.vtp), the JSON report, the reconstruction
    and the CSV segment table (None: not written) and the two pictures (None: not drawn)."""

    centerlines: Path
    report: Path
    reconstruction: Path | None
    table: Path | None
    mip: Path | None
    picture: Path | None

    def make_folders(self) -> None:
        """Make the folders of every file."""
        for path in (self.centerlines, self.report, self.reconstruction, self.table):
            if path is not None:
                path.parent.mkdir(parents=True, exist_ok=True)


def centerline_files(centerlines, report=None, reconstruction=None, table=None, pictures: bool = True) -> CenterlineFiles:
    """The files of a run writing the centerlines to ``centerlines`` (.vtp): the report to ``report``
    (default NAME-report.json beside it), the reconstruction to ``reconstruction`` (a surface file:
    .vtp, .stl, ...), the segment table to ``table`` (.csv), with ``pictures`` NAME-mip.png (images
    only) and NAME.png beside the centerlines. InputError, before any work, for an ending that does
    not fit."""
    out = Path(centerlines)
    if out.suffix.lower() != ".vtp":
        raise InputError(f"centerlines are written as VTK PolyData lines: the file must end in .vtp, got {out.name!r}")
    if reconstruction is not None and Path(reconstruction).suffix.lower() not in SURFACE_EXTENSIONS:
        raise InputError(f"cannot write the reconstruction as {Path(reconstruction).suffix!r}: use one of "
                         f"{', '.join(SURFACE_EXTENSIONS)}")
    if table is not None and Path(table).suffix.lower() != ".csv":
        raise InputError(f"the segment table is written as CSV: the file must end in .csv, got {Path(table).name!r}")
    stem = out.with_suffix("")
    return CenterlineFiles(out, Path(report) if report else stem.with_name(stem.name + "-report.json"),
                           Path(reconstruction) if reconstruction else None, Path(table) if table else None,
                           stem.with_name(stem.name + "-mip.png") if pictures else None,
                           stem.with_name(stem.name + ".png") if pictures else None)


@dataclass
class CenterlineRun:
    """What run_centerlines extracted and the report it wrote."""

    tree: CenterlineTree
    report: dict
    files: CenterlineFiles
    reconstruction: TriangleSurface | None = None
    pictures: list[Path] = field(default_factory=list)


def _branches(tree: CenterlineTree, table) -> list[dict]:
    rows = table.rows()
    return [{**row, "end_mm": tree.points[run[-1]].tolist()} for row, run in zip(rows, tree.branches)]


def _bifurcation(b) -> dict:
    return {"point": b.point, "position_mm": b.position.tolist(), "radius_mm": b.radius,
            "parent": b.parent.branch, "daughters": [d.branch for d in b.daughters],
            "parent_direction": b.parent.direction.tolist(),
            "daughter_directions": [d.direction.tolist() for d in b.daughters],
            "parent_angles_deg": list(b.parent_angles),
            "daughter_angles_deg": [{"daughters": [b.daughters[i].branch, b.daughters[j].branch], "angle": a}
                                    for i, j, a in b.daughter_angles],
            "fit_mm": [b.fit_from, b.fit_to]}


def _vessel_surface(source, boundary: BoundaryField, tree: CenterlineTree) -> TriangleSurface:
    """The surface the rendering shows: the input surface, or the image's iso-surface inside the
    segmentation at its lower threshold (as ``meshloom surface`` extracts it), else (a mask given,
    no threshold) the reconstruction."""
    if isinstance(source, TriangleSurface):
        return source
    thresholds = boundary.info.get("thresholds")
    if boundary.mask is not None and thresholds and thresholds[0] is not None:
        bright = boundary.info.get("bright_vessel", True)
        iso = float(thresholds[0] if bright else thresholds[1])
        return mask_surface(source, boundary.mask, iso, bright)
    return tree.reconstruct()


def _json_safe(value):
    """``value`` with non-finite floats as None (an infinite tortuosity, a NaN angle), for JSON."""
    if isinstance(value, float):
        return value if np.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


def run_centerlines(source, files: CenterlineFiles, *, seeds=None, seeds_in: str = "physical",
                    lower: float | None = None, upper: float | None = None, radius_mm: float = 5.0,
                    units: str = "mm", fit_from: float = FIT_FROM, fit_to: float = FIT_TO,
                    resolution: float | None = None, truth: PhantomTruth | None = None, say: Say = None,
                    progress=None, **options) -> CenterlineRun:
    """The centerline tree of ``source`` (a Volume with ``seeds`` and the segmentation options of
    meshloom.centerline.image_boundary_field, or a TriangleSurface in ``units``, closed or with open
    ends) written to
    ``files`` (centerline_files): the centerlines, the reconstruction (``resolution`` mm) and the
    segment table if asked, the pictures if named, and the JSON report. Bifurcation angles are
    fitted from ``fit_from`` to ``fit_to`` radii past each branch point. ``truth``: a PhantomTruth
    the tree is scored against (the report's "truth"). ``options``: the extraction's
    (meshloom.centerline.extract.OPTIONS). ``say`` hears the summary and what was written."""
    say = say or silent
    files.make_folders()
    started = time.perf_counter()
    if isinstance(source, Volume):
        boundary = boundary_field(source, seeds, seeds_in=seeds_in, lower=lower, upper=upper, radius_mm=radius_mm,
                                  progress=progress)
    else:
        if seeds is not None:
            raise InputError("a surface takes no seed: its largest open end is the root")
        boundary = boundary_field(source, units=units)
    tree = extract_from_field(boundary, progress=progress, **options)
    seconds = {"extraction": time.perf_counter() - started}
    t0 = time.perf_counter()
    table = tree.segments()
    bifurcations = tree.bifurcations(fit_from, fit_to) if tree.branch_points else []
    seconds["morphometry"] = time.perf_counter() - t0
    write_centerlines(files.centerlines, tree)
    run = CenterlineRun(tree, {}, files)
    if files.reconstruction is not None:
        t0 = time.perf_counter()
        run.reconstruction = tree.reconstruct(resolution)
        write_surface(files.reconstruction, run.reconstruction)
        seconds["reconstruction"] = time.perf_counter() - t0
    if files.table is not None:
        table.to_csv(files.table)
    if files.picture is not None:
        t0 = time.perf_counter()
        if isinstance(source, Volume) and files.mip is not None:
            run.pictures.append(plot_centerlines_mip(source, tree, files.mip, mask=boundary.mask))
        run.pictures.append(render_centerlines(_vessel_surface(source, boundary, tree), tree, files.picture))
        seconds["pictures"] = time.perf_counter() - t0
    report = {
        "input": "image" if isinstance(source, Volume) else "surface",
        "points": len(tree.points), "branches": len(tree.branches), "branch_points": len(tree.branch_points),
        "ends": len(tree.end_points), "root_mm": tree.points[tree.end_points[0]].tolist(),
        "radius_mm": {"min": float(tree.radius.min()), "max": float(tree.radius.max()),
                      "median": float(np.median(tree.radius))},
        "branch_table": _branches(tree, table),
        "bifurcations": [_bifurcation(b) for b in bifurcations],
        "sacs": tree.info.get("sacs", {}).get("sacs", []),
        "boundary_field": boundary.report(), "extraction": tree.info, "seconds": {**seconds, "total": time.perf_counter() - started},
        "files": {k: str(v) for k, v in vars(files).items() if v is not None},
    }
    if truth is not None:
        # the unit of the distances: an image's finest spacing; a surface's wall point spacing
        voxel = (float(min(source.spacing)) if isinstance(source, Volume)
                 else float(tree.info["diagnostics"]["point_spacing"]))
        report["truth"] = compare_centerlines(truth, tree, voxel, fit_from=fit_from, fit_to=fit_to)
    run.report = report = _json_safe(report)
    write_text(files.report, json.dumps(report, indent=2, default=float, allow_nan=False) + "\n")
    say(f"{tree}: radius {report['radius_mm']['min']:.3g}-{report['radius_mm']['max']:.3g} mm, "
        f"{report['seconds']['extraction']:.2f} s")
    for b in bifurcations:
        angles = ", ".join(f"{a:.1f}" for _, _, a in b.daughter_angles)
        say(f"  branch point {b.point} at ({', '.join(f'{x:.2f}' for x in b.position)}) mm: daughters {angles} deg apart")
    for sac in report["sacs"]:
        where = ("" if sac["distance_to_branch_point_mm"] is None else
                 f", {sac['distance_to_branch_point_mm']:.1f} mm from branch point at "
                 f"({', '.join(f'{x:.2f}' for x in sac['branch_point_mm'])})")
        say(f"  saccular aneurysm: radius {sac['radius_mm']:.2f} mm at ({', '.join(f'{x:.2f}' for x in sac['centre_mm'])}) "
            f"mm on branch {sac['branch']}{where}; the centerlines pass it")
    if truth is not None:
        t = report["truth"]
        say(f"  against the exact axes: {t['axis_distance_voxel']['mean']:.3f} voxel mean distance, radius "
            f"{t['radius_error']['all']['mean_percent']:+.2f} % mean; branch points {t['branch_points']['matched']} of "
            f"{t['branch_points']['true']} found, {t['branch_points']['spurious']} spurious")
    say(f"wrote {files.centerlines} and {files.report}")
    return run
