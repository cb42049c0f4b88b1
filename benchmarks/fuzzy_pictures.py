"""Fuzzy connectedness and pictures (issue 4).

Fuzzy connectedness (max-min propagation in C++, floor = threshold, then the connected_threshold
post-check) against the crisp connected_threshold, its anchor, side by side on the same 512 x 512 x
200 tree phantom (noise 5 % of the contrast, blur, clutter) from the same seed with estimated
parameters: seconds, and Dice against the voxels more than half inside the exact geometry (the
phantom rendered without blur, noise or clutter). Then the two pictures the `meshloom surface`
command writes, on a 256 x 256 x 160 tree (goal < 10 s together): the maximum-intensity projection
with the outline, and the rendered surface (VTK offscreen where EGL exists, matplotlib otherwise).
Wall-clock times on a shared machine: noisy, take the ratios."""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from meshloom.examples.phantoms import make_phantom
from meshloom.image import connected_threshold, fuzzy_connectedness, marching_tetrahedra
from meshloom.plot import plot_mip, render_surface


def _dice(a, b) -> float:
    return float(2 * np.sum(a & b) / (np.sum(a) + np.sum(b)))


def run() -> list[str]:
    shape, spacing = (512, 512, 200), (0.3, 0.3, 0.4)
    phantom = make_phantom("tree", shape, spacing, seed=0)
    truth = make_phantom("tree", shape, spacing, seed=0, noise=0, blur=0, clutter=0).volume.data >= 0.5
    seed = phantom.truth.seed_point
    rows = []
    for name, fn in (("connected_threshold (crisp, anchor)", connected_threshold), ("fuzzy_connectedness", fuzzy_connectedness)):
        start = time.perf_counter()
        mask = fn(phantom.volume, seed).data.astype(bool)
        rows.append((name, time.perf_counter() - start, _dice(mask, truth), int(mask.sum())))
    lines = ["| 512 x 512 x 200 tree phantom | seconds | Dice vs exact inside | voxels |", "|---|---:|---:|---:|"]
    lines += [f"| {n} | {t:.2f} | {d:.3f} | {v:,} |" for n, t, d, v in rows]

    small = make_phantom("tree", (256, 256, 160), spacing, seed=0)
    mask = connected_threshold(small.volume, small.truth.seed_point)
    surface = marching_tetrahedra(mask, 0.5)
    lines += ["", "| pictures, 256 x 256 x 160 tree | seconds (goal < 10 together) |", "|---|---:|"]
    with tempfile.TemporaryDirectory() as folder:
        for name, call in (("plot_mip with outline", lambda: plot_mip(small.volume, Path(folder) / "mip.png", mask=mask)),
                           ("render_surface (auto: VTK EGL)", lambda: render_surface(surface, Path(folder) / "a.png")),
                           ("render_surface (matplotlib)",
                            lambda: render_surface(surface, Path(folder) / "m.png", backend="matplotlib"))):
            start = time.perf_counter()
            call()
            lines.append(f"| {name} ({len(surface.triangles):,} triangles) | {time.perf_counter() - start:.2f} |"
                         if "render" in name else f"| {name} | {time.perf_counter() - start:.2f} |")
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
