"""Loop removal benchmark (issue 4, goal <= 20 s on a 512 x 512 x 200 mask).

Method. Two 512 x 512 x 200 phantoms at the seed's CT spacing, segmented by connected-threshold
region growing with the estimated threshold, as `meshloom segment` does:

* the tree phantom (seed 0, noise 5 % of the contrast, blur, clutter) with four artificial
  bridges added to its mask: for the four closest pairs of unrelated branches (neither the
  parent, a child nor a sibling of the other), a line of voxels thickened by its face
  neighbours joins their centerlines where they pass closest, so each bridge closes one loop;
* the kissing phantom, whose two branches pass 0.1 mm apart (a third of a 0.3 mm voxel).

Each is timed through `meshloom.image.remove_loops` (skeleton, loop search, test cuts, clean-up,
the whole Python call), side by side with the region growing of the same volume in the same run
as the reference: the ratio says what loop removal costs relative to the segmentation itself. The
table also says whether the result is a tree (Euler characteristic, one component, no cavity),
how many loops were found and cut, and how far the cuts are from the bridges (the closest-approach
point, for the kissing phantom). The machine is shared, so the seconds are noisy; the ratios
less so.
"""
from __future__ import annotations

import time

import numpy as np

from meshloom.examples.phantoms import make_phantom
from meshloom.image import connected_threshold, mask_topology, remove_loops

SHAPE, SPACING = (512, 512, 200), (0.3, 0.3, 0.4)


def _dense(points, step):
    pieces = [a + np.linspace(0, 1, max(2, int(np.linalg.norm(b - a) / step)), endpoint=False)[:, None] * (b - a)
              for a, b in zip(points[:-1], points[1:])]
    return np.vstack(pieces + [points[-1:]])


def _bridges(truth, mask, count):
    """(p, q) mm: where the `count` closest pairs of unrelated branches pass closest, both ends
    inside the mask (thin branches that the growing did not reach would make no loop)."""
    parent = truth.parent
    lines = [_dense(truth.points[a:b], 0.3) for a, b in truth.branches]
    pairs = []
    for u in range(len(lines)):
        for v in range(u + 1, len(lines)):
            if parent[u] == v or parent[v] == u or parent[u] == parent[v]:
                continue
            d = np.linalg.norm(lines[u][:, None] - lines[v][None], axis=2)
            i, j = np.unravel_index(np.argmin(d), d.shape)
            pairs.append((d[i, j], lines[u][i], lines[v][j]))
    pairs.sort(key=lambda t: t[0])
    inside = lambda x: mask.data[tuple(np.rint(mask.physical_to_index(x)).astype(int)[::-1])] == 1  # noqa: E731
    chosen = []
    for _, p, q in pairs:  # apart from each other, so that each closes its own loop
        if inside(p) and inside(q) and all(np.linalg.norm((p + q - a - b) / 2) > 10 for a, b in chosen):
            chosen.append((p, q))
    return chosen[:count]


def _draw(data, volume, p, q):
    a, b = volume.physical_to_index(np.array([p, q]))
    n = int(np.ceil(np.abs(b - a).max() * 2)) + 1
    cells = np.unique(np.rint(a + np.linspace(0, 1, n)[:, None] * (b - a)).astype(int), axis=0)
    for d in ((0, 0, 0), (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
        c = np.clip(cells + d, 0, np.asarray(volume.size) - 1)
        data[c[:, 2], c[:, 1], c[:, 0]] = 1


def _segment_distance(x, p, q):
    t = np.clip(np.dot(x - p, q - p) / np.dot(q - p, q - p), 0, 1)
    return float(np.linalg.norm(x - (p + t * (q - p))))


def _tree_row():
    phantom = make_phantom("tree", shape=SHAPE, spacing=SPACING, seed=0)
    seed = phantom.truth.seed_point
    start = time.perf_counter()
    mask = connected_threshold(phantom.volume, seed)
    grow = time.perf_counter() - start
    data = mask.data.copy()
    bridges = _bridges(phantom.truth, mask, 4)
    for p, q in bridges:
        _draw(data, mask, p, q)
    bridged = mask.with_data(data)
    loops_in = mask_topology(bridged).loops  # the bridges' plus any the segmentation had
    start = time.perf_counter()
    result = remove_loops(bridged, seed)
    seconds = time.perf_counter() - start
    cut_points = [np.asarray(c.cut_point_mm) for c in result.cuts]
    on_bridge = sum(any(_segment_distance(x, p, q) <= 2 * max(SPACING) for x in cut_points) for p, q in bridges)
    return (f"| tree phantom + 4 bridges ({int(bridged.data.sum()):,} voxels, {loops_in} loops) | {grow:.2f} | "
            f"{seconds:.2f} | {seconds / grow:.1f}x | <= 20 | {len(result.loops)} found, {len(result.cuts)} cut, "
            f"{on_bridge}/{len(bridges)} bridges cut within 2 voxels, tree: {result.after.is_tree} |")


def _kissing_row():
    phantom = make_phantom("kissing", shape=SHAPE, spacing=SPACING, seed=0)
    truth, seed = phantom.truth, phantom.truth.seed_point
    start = time.perf_counter()
    mask = connected_threshold(phantom.volume, seed)
    grow = time.perf_counter() - start
    start = time.perf_counter()
    result = remove_loops(mask, seed)
    seconds = time.perf_counter() - start
    a, b = (_dense(truth.points[s:e], 0.05) for s, e in truth.branches[1:3])
    far = lambda c: c[np.linalg.norm(c - c[0], axis=1) > 4 * truth.info["radius_mm"]]  # noqa: E731
    a, b = far(a), far(b)
    d = np.linalg.norm(a[:, None] - b[None], axis=2)
    i, j = np.unravel_index(np.argmin(d), d.shape)
    kiss = (a[i] + b[j]) / 2
    miss = min((np.linalg.norm(np.asarray(c.cut_point_mm) - kiss) for c in result.cuts), default=float("nan"))
    return (f"| kissing phantom, gap 0.1 mm ({int(mask.data.sum()):,} voxels, {result.before.loops} loop) | {grow:.2f} | "
            f"{seconds:.2f} | {seconds / grow:.1f}x | <= 20 | {len(result.cuts)} cut, {miss:.2f} mm "
            f"({miss / min(SPACING):.1f} voxel) from the closest approach, tree: {result.after.is_tree} |")


def run() -> list[str]:
    return ["| 512 x 512 x 200 mask, spacing 0.3 x 0.3 x 0.4 mm | region growing s | loop removal s | ratio | goal s | "
            "result |", "|---|---:|---:|---:|---:|---|", _tree_row(), _kissing_row()]


if __name__ == "__main__":
    print("\n".join(run()))
