"""Centerline accuracy across the phantom kinds (issue 15): meshloom.centerline.extract from each
phantom's image and seed, with its defaults, scored by
meshloom.examples.centerline_truth.compare_centerlines against the exact axes and radii (away from
branch points and ends; the voxel the smallest spacing; bifurcation vectors fitted 2 to 5 radii past
each branch point, the defaults, on the tree and on the exact axes alike).

Phantoms (meshloom.examples.phantoms.make_phantom, seed 0, noise 5 % of the contrast, blur 0.3 mm,
clutter, unless the row says otherwise): the Y at 60 and 45 degrees with 0.25 mm voxels, the
trifurcation, the tapered tube, the curved tube, the saccular aneurysm on a Y, and the tree (vessels
2.7 to 15 voxels across) with noise 5 % and 10 % and with anisotropic voxels 0.3 x 0.3 x 0.6 mm.
Targets (the issue's): axis distance mean <= 0.1, p95 <= 0.3 voxel; radius error mean <= 0.5 % and
RMS <= 1 % for vessels >= 6 voxels across, <= 3 % for thinner ones; every bifurcation found once, no
spurious one; angles within 0.5 degree. The verdict column names the targets a row misses.
"""
from __future__ import annotations

import time

import numpy as np

CASES = [
    ("Y 60 deg, 0.25 mm", dict(kind="y", shape=(128, 128, 160), spacing=(0.25, 0.25, 0.25), angle=60.0)),
    ("Y 45 deg, 0.25 mm", dict(kind="y", shape=(128, 128, 160), spacing=(0.25, 0.25, 0.25), angle=45.0)),
    ("trifurcation", dict(kind="trifurcation")),
    ("tapered tube", dict(kind="tapered")),
    ("curved tube", dict(kind="tube")),
    ("aneurysm on a Y", dict(kind="aneurysm")),
    ("tree, noise 5 %", dict(kind="tree")),
    ("tree, noise 10 %", dict(kind="tree", noise=0.1)),
    ("tree, 0.3 x 0.3 x 0.6 mm", dict(kind="tree", shape=(256, 256, 107), spacing=(0.3, 0.3, 0.6))),
]


def _cell(value, digits=2, sign=False):
    if value is None or not np.isfinite(value):
        return "-"
    return f"{value:+.{digits}f}" if sign else f"{value:.{digits}f}"


def _misses(score) -> list[str]:
    axis, radius, found = score["axis_distance_voxel"], score["radius_error"], score["branch_points"]
    misses = []
    if axis["mean"] > 0.1 or axis["p95"] > 0.3:
        misses.append("axis")
    wide, thin = radius["at_least_6_voxels_across"], radius["under_6_voxels_across"]
    if wide["count"] and (abs(wide["mean_percent"]) > 0.5 or wide["rms_percent"] > 1.0):
        misses.append("radius >= 6 voxels")
    if thin["count"] and abs(thin["mean_percent"]) > 3.0:
        misses.append("radius < 6 voxels")
    if found["matched"] < found["true"] or found["spurious"]:
        misses.append("branch points")
    worst = score["angle_error_deg"]["max_abs"]
    if worst is not None and worst > 0.5:
        misses.append("angles")
    return misses


def run() -> list[str]:
    from meshloom.centerline import extract
    from meshloom.examples.centerline_truth import compare_centerlines
    from meshloom.examples.phantoms import make_phantom

    lines = ["| phantom | seconds | axis distance mean / p95 (voxel) | radius >= 6 voxels across mean / RMS % | "
             "radius < 6 voxels across mean / RMS % | branch points found / true, spurious | angle error median / "
             "max (deg) | sacs | misses |", "|---|---:|---:|---:|---:|---|---:|---:|---|"]
    for label, kwargs in CASES:
        phantom = make_phantom(**kwargs)
        started = time.perf_counter()
        tree = extract(phantom.volume, [phantom.truth.seed_point], progress=False)
        seconds = time.perf_counter() - started
        score = compare_centerlines(phantom.truth, tree, float(min(phantom.volume.spacing)))
        axis, radius, found = score["axis_distance_voxel"], score["radius_error"], score["branch_points"]
        wide, thin = radius["at_least_6_voxels_across"], radius["under_6_voxels_across"]
        angles = score["angle_error_deg"]
        angle_cell = "-" if angles["max_abs"] is None else f"{angles['median_abs']:.2f} / {angles['max_abs']:.2f}"
        misses = _misses(score)
        lines.append(f"| {label} | {seconds:.2f} | {axis['mean']:.3f} / {axis['p95']:.3f} | "
                     f"{_cell(wide['mean_percent'], sign=True)} / {_cell(wide['rms_percent'])} | "
                     f"{_cell(thin['mean_percent'], sign=True)} / {_cell(thin['rms_percent'])} | "
                     f"{found['matched']} / {found['true']}, {found['spurious']} | {angle_cell} | "
                     f"{len(tree.info['sacs']['sacs'])} | {', '.join(misses) or 'none'} |")
        print(f"centerline accuracy: {label} {seconds:.2f} s, misses: {', '.join(misses) or 'none'}", flush=True)
    return lines
