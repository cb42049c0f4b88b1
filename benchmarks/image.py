"""Image benchmarks (issue 4) on a 512 x 512 x 200 tree phantom (noise 5 % of the contrast, blur,
clutter): connected-threshold region growing with its post-check (goal <= 2 s) and sub-voxel
boundary points (goal <= 10 s), with the boundary points' RMS distance to the exact surface."""
from __future__ import annotations

import time

import numpy as np

from meshloom.examples.phantoms import make_phantom
from meshloom.image import boundary_points, connected_threshold


def run() -> list[str]:
    start = time.perf_counter()
    phantom = make_phantom("tree", shape=(512, 512, 200), spacing=(0.3, 0.3, 0.4), seed=0)
    build = time.perf_counter() - start
    seed = [phantom.truth.seed_point]
    start = time.perf_counter()
    mask = connected_threshold(phantom.volume, seed)
    grow = time.perf_counter() - start
    start = time.perf_counter()
    points = boundary_points(phantom.volume)
    edges = time.perf_counter() - start
    rms = _rms_in_voxels(phantom, points)
    tube = make_phantom("tube", shape=(128, 128, 96), spacing=(0.3, 0.3, 0.4), noise=0.05, seed=1)
    tube_rms = _rms_in_voxels(tube, boundary_points(tube.volume))
    return ["| 512 x 512 x 200 tree phantom | seconds | goal | result |", "|---|---:|---:|---|",
            f"| phantom generation | {build:.2f} | - | {phantom.volume.nbytes / 2**20:.0f} MiB image |",
            f"| region growing + post-check | {grow:.3f} | <= 2 | {int(mask.data.sum()):,} voxels |",
            f"| boundary points | {edges:.2f} | <= 10 | {len(points.points):,} points, RMS {rms:.2f} voxel to the exact "
            f"surface (thinnest vessels ~1 voxel) |",
            f"| boundary points, tube phantom 128 x 128 x 96, noise 5 % | - | RMS <= 0.1 voxel | RMS {tube_rms:.3f} voxel |"]


def _rms_in_voxels(phantom, points) -> float:
    d = phantom.truth.signed_distance(points.points)
    return float(np.sqrt(np.mean(d ** 2))) / float(min(phantom.volume.spacing))


if __name__ == "__main__":
    print("\n".join(run()))
