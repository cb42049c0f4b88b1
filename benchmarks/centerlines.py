"""Centerline benchmark (issue 15): meshloom's centerlines side by side with VMTK's vmtkcenterlines
on the same surface and with kimimaro's TEASAR skeleton of the same segmentation, on a Y phantom of
0.25 mm voxels and on the 512 x 512 x 200 tree phantom, every tool's output scored by one function
against the phantom's exact axes and radii.

Inputs. make_phantom("y", 128 x 128 x 160, 0.25 mm: 2.6 M voxels, the issue's case; 60 degrees,
Murray radii) and make_phantom("tree", 512 x 512 x 200, 0.3 x 0.3 x 0.4 mm), seed 0, default noise,
blur and clutter. Each is segmented and surfaced as `meshloom surface` does
(meshloom.pipeline.extract_vessel_surface from the truth's seed: connected-threshold region growing,
loop removal, Marching Tetrahedra of the image restricted to the mask). The closed surface (.vtp,
meshloom.io.write_surface) goes to VMTK and to meshloom's surface extraction, the mask to kimimaro.
meshloom's image extraction gets the image and the seed alone and segments it itself
(meshloom.centerline.extract(volume, seed): thresholds estimated around the seed, boundary points,
vector field, centerlines), as `meshloom centerlines IMAGE --seed` does.

meshloom: meshloom.centerline.extract with its defaults, from the image and from the surface; from
the surface once more with ``intersections=False`` (the front-end's self-intersection test skipped:
VMTK tests nothing of the kind, so this row is the like-for-like time; the default row is what a
user gets).

Peers (benchmarks/peers.py: venvs of their own under build/peers/, made once from PyPI, pinned).
VMTK runs in its own Python 3.12 process: vmtkcenterlines with `-seedselector pointlist` and no
picking, the source and targets taken from the truth, each 2 radii inside an end of the segmented
tree along the true axis (the root's start; per branch the mask reaches but none of whose daughters
it enters, its last point in the mask); each snaps to its nearest surface vertex. That is the
user's picking done perfectly, on well-formed tube (at the thin ends themselves VMTK's descent
fails more often); meshloom finds the ends itself. Paths whose descent stopped at once ("Degenerate
descent detected. Target not reached") are dropped, as a user would: one such stub breaks
vmtkcenterlinemerge. Then vmtkbranchextractor + vmtkcenterlinemerge give the branch graph (radius:
MaximumInscribedSphereRadius), vmtkbifurcationreferencesystems + vmtkbifurcationvectors VMTK's own
bifurcation vectors. kimimaro: skeletonize the mask with anisotropy = spacing, TEASAR scale 1.5 and
const 1 voxel (invalidation ball 1.5 x the boundary distance + 1 voxel; the defaults are nm for
neurons), fix_branching, no soma; radius: its boundary distance at the vertices. The peers' graphs
become CenterlineTrees (split at vertices of degree != 2, rooted at the end nearest the seed).

Timing and memory. A fresh process per call, the tools taking turns (3 rounds on the Y, 2 on the
tree), the best time kept. "seconds": the wall clock of the tool's own calls (VMTK: centerlines,
branches, bifurcation vectors; meshloom: the one extract call), each tool's libraries loaded before
the clock (VMTK's modules; meshloom and the scipy modules it calls), their import time in the notes;
"process s": the whole subprocess with interpreter start, imports and file input/output. Peak: growth of the resident set's
high-water mark over the resident set once the input is loaded (benchmarks/memory.py PeakGrowth in
meshloom's process, the same VmHWM reset and reading in the peers' drivers, peers.PeakMeter),
the least of the rounds, MiB and over the phantom image's bytes (float32).

Errors: meshloom.examples.centerline_truth.compare_centerlines(truth, tree, voxel), the project's
own scoring, for every tool alike, with the voxel the smallest spacing. At the tree's points whose
nearest true axis point lies more than 2 radii from every true branch point and 1 radius from
every end: the distance to the true axis in voxels (mean, 95th percentile), the radius error
(r - r_true) / r_true against the true cross-section radius, signed mean and RMS, for all vessels,
for those >= 6 voxels across and for the thinner ones. Branch points: a true one is matched by a
tree branch point within 2 true radii (each used once); spurious: the tree's unmatched branch
points. Angles at each matched bifurcation: each branch's direction a line fitted over 2 to 5
radii past the branch point (CenterlineTree.bifurcations) on the tool's tree and on the exact
axes alike; the errors |tool - truth| of the angles between daughters and of each daughter's
angle to the parent, mean and max. "VMTK's own vectors": VMTK's bifurcation vectors (chords from
the ends of its bifurcation region to the touching spheres' centres) against the same true angles,
for its bifurcations within 3 true radii of a true one; on curved branches part of that error is
VMTK's other choice of where to measure.

The verdicts under the table are computed from the figures of this run against the issue's
targets; a target missed reads MISSED.
"""
from __future__ import annotations

import contextlib
import itertools
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import peers

from meshloom.centerline.reconstruct import FIT_FROM, FIT_TO

Y_SHAPE, Y_SPACING, Y_ANGLE = (128, 128, 160), (0.25, 0.25, 0.25), 60.0  # 2.6 M voxels
TREE_SHAPE, TREE_SPACING = (512, 512, 200), (0.3, 0.3, 0.4)
REPEATS = {"y": 3, "tree": 2}
FIT = (FIT_FROM, FIT_TO)  # radii past a branch point over which the branch directions are fitted (the defaults)
SEED_INSET = 2.0  # radii between a VMTK seed and the end of the segmented vessel, along the true axis
KIMIMARO = {"scale": 1.5, "pdrf_scale": 100000, "pdrf_exponent": 4, "soma_detection_threshold": 1e9,
            "soma_acceptance_threshold": 1e9, "soma_invalidation_scale": 0, "soma_invalidation_const": 0}
KIMIMARO_OPTIONS = {"dust_threshold": 0, "fix_branching": True, "fix_borders": True, "parallel": 1}
# meshloom's runs: child kind -> the row's label and extract's options
MESHLOOM = {"image": ("meshloom, from the image and seed", {}),
            "surface": ("meshloom, from the surface", {}),
            "surface-fast": ("meshloom, from the surface, intersections=False", {"intersections": False})}
# the targets
GOAL_SPEEDUP, GOAL_TREE_SECONDS, GOAL_TREE_PEAK = 10.0, 10.0, 2.0
GOAL_AXIS, GOAL_RADIUS, GOAL_ANGLE = (0.1, 0.3), (0.5, 1.0), 0.5


# --------------------------------------------------------------------------------------- inputs

def _phantom(name: str):
    """(phantom, label) of case ``name``."""
    from meshloom.examples.phantoms import make_phantom

    if name == "tree":
        return (make_phantom("tree", shape=TREE_SHAPE, spacing=TREE_SPACING, seed=0),
                "tree phantom 512 x 512 x 200, 0.3 x 0.3 x 0.4 mm (seed 0)")
    return (make_phantom("y", shape=Y_SHAPE, spacing=Y_SPACING, seed=0, angle=Y_ANGLE),
            f"Y phantom 128 x 128 x 160, 0.25 mm, daughters {Y_ANGLE:g} degrees apart (seed 0)")


def _inside(mask, points) -> np.ndarray:
    ijk = np.rint(mask.physical_to_index(np.atleast_2d(points))).astype(int)
    size = np.asarray(mask.size)
    ok = np.all((ijk >= 0) & (ijk < size), axis=1)
    out = np.zeros(len(ijk), bool)
    out[ok] = np.asarray(mask.data)[ijk[ok, 2], ijk[ok, 1], ijk[ok, 0]] != 0
    return out


def _inward(line, radius, k: int) -> np.ndarray:
    """The point of polyline ``line`` SEED_INSET radii (``radius[k]``) of arc length in from its
    point ``k`` (its first or last), along the line; its far end if the line is shorter."""
    run = line if k == 0 else line[::-1]
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(run, axis=0), axis=1))])
    at = min(SEED_INSET * float(radius[k]), s[-1])
    return np.array([np.interp(at, s, run[:, c]) for c in range(3)])


def _ends(truth, mask):
    """(source, targets, tips): ``tips`` (point, radius) the ends of the segmented tree on the true
    axis: the root's start, and per branch that the mask reaches but none of whose daughters it
    enters, its last point in the mask (its true end for a leaf the mask holds whole). The VMTK
    seeds lie SEED_INSET radii inside those ends along the axis: the source the root's, the
    targets the others'."""
    root = int(np.flatnonzero(truth.parent < 0)[0])
    start, stop = truth.branches[root]
    source = _inward(truth.points[start:stop], truth.radius[start:stop], 0)
    tips = [(truth.points[start], truth.radius[start])]
    targets = []
    for n, (a, b) in enumerate(truth.branches):
        if truth.closed[n] or not _inside(mask, truth.points[a])[0]:
            continue
        children = np.flatnonzero(truth.parent == n)
        if any(_inside(mask, truth.points[truth.branches[c][0] + 1])[0] for c in children):
            continue  # the segmentation goes on into a daughter: not an end
        last = a + int(np.flatnonzero(_inside(mask, truth.points[a:b])).max())
        targets.append(_inward(truth.points[a:last + 1], truth.radius[a:last + 1], -1))
        tips.append((truth.points[last], truth.radius[last]))
    return source, targets, tips


def _prepare(name: str, work: Path) -> dict:
    from meshloom.io import write_surface
    from meshloom.pipeline.vessel_surface import extract_vessel_surface

    phantom, label = _phantom(name)
    truth = phantom.truth
    vessel = extract_vessel_surface(phantom.volume, [truth.seed_point])
    work.mkdir(parents=True, exist_ok=True)
    write_surface(work / "surface.vtp", vessel.surface)
    np.save(work / "mask.npy", (np.asarray(vessel.mask.data) != 0).astype(np.uint8))
    np.save(work / "volume.npy", np.asarray(phantom.volume.data))
    (work / "image.json").write_text(json.dumps({"spacing": list(phantom.volume.spacing),
                                                 "origin": np.asarray(phantom.volume.origin).tolist(),
                                                 "direction": np.asarray(phantom.volume.direction).tolist(),
                                                 "seed": truth.seed_point.tolist()}))
    source, targets, tips = _ends(truth, vessel.mask)
    return {"name": name, "label": label, "work": work, "phantom": phantom, "vessel": vessel, "source": source,
            "targets": targets, "tips": tips}


# ----------------------------------------------------------------------------- the tools' runs

def _meshloom_child(kind: str, work: str) -> None:
    """One timed meshloom.centerline.extract in this fresh process (``kind``: a key of MESHLOOM),
    its peak memory growth over the process once the input is loaded."""
    from memory import PeakGrowth

    started = time.perf_counter()
    # The libraries meshloom's calls load on first use, loaded before the clock as VMTK's are (its
    # imports are timed apart too).
    import scipy.ndimage  # noqa: F401
    import scipy.sparse.csgraph  # noqa: F401
    import scipy.spatial  # noqa: F401

    from meshloom import centerline
    imports = time.perf_counter() - started

    work = Path(work)
    options = MESHLOOM[kind][1]
    if kind.startswith("surface"):
        from meshloom.io import read_surface

        given = read_surface(work / "surface.vtp")
        seeds = None
    else:
        from meshloom.image.volume import Volume

        meta = json.loads((work / "image.json").read_text())
        given = Volume(np.load(work / "volume.npy"), tuple(meta["spacing"]), meta["origin"], meta["direction"])
        seeds = meta["seed"]
    with PeakGrowth() as peak:
        start = time.perf_counter()
        tree = centerline.extract(given, seeds, progress=False, **options)
        seconds = time.perf_counter() - start
    lengths = [len(b) for b in tree.branches]
    np.savez(work / f"meshloom-{kind}-arrays.npz", points=tree.points, radius=tree.radius,
             branch_ids=np.concatenate(tree.branches), branch_offsets=np.concatenate([[0], np.cumsum(lengths)]),
             parent=tree.parent)
    front = tree.info.get("boundary_field", {}).get("seconds", {})
    (work / f"meshloom-{kind}-result.json").write_text(json.dumps({
        "seconds_total": seconds, "peak_bytes": peak.bytes, "peak_exact": peak.exact, "import_seconds": imports,
        "stages": {**{f"front-end {k}": float(v) for k, v in front.items()},
                   **{f"extraction {k}": float(v) for k, v in tree.info["seconds"].items()}},
        "input_points": int(tree.info["diagnostics"].get("points", 0))}))


def _run_meshloom(kind: str, work: Path) -> dict:
    started = time.perf_counter()
    subprocess.run([sys.executable, __file__, "--child", kind, str(work)], check=True)
    out = json.loads((work / f"meshloom-{kind}-result.json").read_text())
    out["subprocess_seconds"] = time.perf_counter() - started
    out["arrays"] = work / f"meshloom-{kind}-arrays.npz"
    return out


def _runs(case: dict) -> dict:
    """{tool: best run} of every tool, taking turns."""
    work, volume = case["work"], case["phantom"].volume
    voxel = float(min(volume.spacing))
    kimimaro = dict(KIMIMARO, const=voxel)
    tools = {f"meshloom-{kind}": (lambda kind=kind: _run_meshloom(kind, work)) for kind in MESHLOOM}
    tools["vmtk"] = lambda: peers.run_vmtk(work / "surface.vtp", case["source"], case["targets"], work)
    tools["kimimaro"] = lambda: peers.run_kimimaro(work / "mask.npy", volume.spacing, volume.origin,
                                                   {"teasar_params": kimimaro, **KIMIMARO_OPTIONS}, work)
    runs = {name: [] for name in tools}
    for _ in range(REPEATS[case["name"]]):
        for name, call in tools.items():
            out = call()
            out["arrays_copy"] = case["work"] / f"{name}-{len(runs[name])}.npz"
            os.replace(out["arrays"], out["arrays_copy"])  # the next round writes the same file
            out["arrays"] = out["arrays_copy"]
            runs[name].append(out)
            print(f"centerlines: {case['name']} {name} {out['seconds_total']:.2f} s", file=sys.stderr, flush=True)
    best = {}
    for name, r in runs.items():
        best[name] = min(r, key=lambda x: x["seconds_total"])
        best[name]["peak_bytes"] = min(x["peak_bytes"] for x in r)
        best[name]["repeats"] = len(r)
        best[name]["seconds_all"] = [x["seconds_total"] for x in r]
    return best


# ------------------------------------------------------------------ outputs as CenterlineTrees

def tree_from_edges(points, radius, edges, root_near):
    """A meshloom CenterlineTree from a graph of centerline points (edges: (m, 2) point index pairs),
    split into branches at the vertices of degree != 2, rooted at the end nearest ``root_near``;
    the component of that end only, a cycle broken where the walk closes it."""
    from meshloom.centerline import CenterlineTree

    edges = np.asarray(edges, np.int64).reshape(-1, 2)
    edges = np.unique(np.sort(edges[edges[:, 0] != edges[:, 1]], axis=1), axis=0)
    adjacent = [[] for _ in range(len(points))]
    for u, v in edges:
        adjacent[u].append(int(v))
        adjacent[v].append(int(u))
    degree = np.array([len(a) for a in adjacent])
    ends = np.flatnonzero(degree == 1)
    if len(ends) == 0:
        raise ValueError("the centerline graph has no end")
    root = int(ends[np.argmin(np.linalg.norm(points[ends] - root_near, axis=1))])
    seen = {root}
    branches, parent = [], []
    stack = [(root, -1, adjacent[root][0])]
    while stack:
        start, up, step = stack.pop()
        if step in seen:
            continue
        run, previous, current = [start, step], start, step
        seen.add(step)
        while degree[current] == 2:
            following = adjacent[current][0] if adjacent[current][1] == previous else adjacent[current][1]
            if following in seen:
                break
            run.append(following)
            seen.add(following)
            previous, current = current, following
        branches.append(run)
        parent.append(up)
        if degree[current] > 2:
            stack += [(current, len(branches) - 1, n) for n in adjacent[current] if n not in seen]
    used = np.unique(np.concatenate(branches))
    index = np.full(len(points), -1, np.int64)
    index[used] = np.arange(len(used))
    # a CenterlineTree needs radii > 0: a tool's 0 (none seen here) would be kept as 1e-9, a 100 % error
    return CenterlineTree(np.asarray(points, np.float64)[used], np.maximum(np.asarray(radius, np.float64)[used], 1e-9),
                          [index[np.asarray(b)] for b in branches], np.asarray(parent, np.int64))


def _tool_tree(name: str, run: dict, root_near):
    data = np.load(run["arrays"])
    if name == "vmtk":
        ids, offsets = data["line_ids"], data["line_offsets"]
        edges = np.vstack([np.stack([ids[a:b - 1], ids[a + 1:b]], axis=1) for a, b in itertools.pairwise(offsets)])
        return tree_from_edges(data["points"], data["radius"], edges, root_near)
    if name == "kimimaro":
        return tree_from_edges(data["vertices"], data["radius"], data["edges"], root_near)
    from meshloom.centerline import CenterlineTree

    ids, offsets = data["branch_ids"], data["branch_offsets"]
    return CenterlineTree(data["points"], data["radius"], [ids[a:b] for a, b in itertools.pairwise(offsets)],
                          data["parent"])


# ------------------------------------------------------------------------- VMTK's own vectors

def _angle(u, v) -> float:
    u, v = np.asarray(u, float), np.asarray(v, float)
    return float(np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v)), u @ v)))


def _own_angle_errors(run: dict, truth) -> list[float]:
    """|VMTK - truth| of the daughters' angles to each other and to the parent, VMTK's from its own
    bifurcation vectors (upstream: the parent's, downstream: the daughters'), the truth's from
    the exact axes fitted as compare_centerlines fits them; each VMTK bifurcation paired with the
    true branch point within 3 true radii of its vectors' mean origin, its daughters with the true
    ones greedily by direction."""
    data = np.load(run["arrays"])
    true_bifs = truth.centerline_tree().bifurcations(*FIT)
    errors = []
    for b in np.unique(data["bv_bifurcations"]):
        sel = data["bv_bifurcations"] == b
        vectors, orientation = data["bv_vectors"][sel], data["bv_orientation"][sel]
        up, down = vectors[orientation == 0], vectors[orientation == 1]
        if not len(up) or not len(down):
            continue
        where = data["bv_points"][sel].mean(axis=0)
        gaps = [np.linalg.norm(t.position - where) for t in true_bifs]
        k = int(np.argmin(gaps))
        tb = true_bifs[k]
        if gaps[k] > 3 * tb.radius or len(down) != len(tb.daughters):
            continue
        true_dirs = [d.direction for d in tb.daughters]
        cost = sorted((_angle(d, t), i, j) for i, d in enumerate(down) for j, t in enumerate(true_dirs))
        pair, used = {}, set()
        for _, i, j in cost:
            if j not in pair and i not in used:
                pair[j] = i
                used.add(i)
        errors += [abs(_angle(up[0], down[pair[j]]) - value) for j, value in enumerate(tb.parent_angles)]
        errors += [abs(_angle(down[pair[i]], down[pair[j]]) - value) for i, j, value in tb.daughter_angles]
    return errors


# -------------------------------------------------------------------------------------- table

def _pair(a, b, signed: bool = False, digits: int = 2) -> str:
    if a is None or b is None:
        return "-"
    return f"{a:+.{digits}f} / {b:.{digits}f}" if signed else f"{a:.{digits}f} / {b:.{digits}f}"


def _row(case_label: str, label: str, run: dict, score: dict, image_bytes: int, vmtk_seconds: float,
         own: list | None) -> str:
    peak = run["peak_bytes"]
    radius, angles, bp = score["radius_error"], score["angle_error_deg"], score["branch_points"]
    ratio = vmtk_seconds / run["seconds_total"]
    own_text = "-" if own is None else (f"{np.mean(own):.2f} / {np.max(own):.2f}" if own else "none paired")
    return (f"| {case_label} | {label} | {run['seconds_total']:.2f} | {run['subprocess_seconds']:.1f} | "
            f"{peak / 2**20:.0f} ({peak / image_bytes:.2f}x) | {ratio:.1f}x | "
            f"{_pair(score['axis_distance_voxel']['mean'], score['axis_distance_voxel']['p95'])} | "
            f"{_pair(radius['all']['mean_percent'], radius['all']['rms_percent'], True, 1)} | "
            f"{_pair(radius['at_least_6_voxels_across']['mean_percent'], radius['at_least_6_voxels_across']['rms_percent'], True, 1)} | "
            f"{_pair(radius['under_6_voxels_across']['mean_percent'], radius['under_6_voxels_across']['rms_percent'], True, 1)} | "
            f"{bp['matched']} / {bp['true']}, {bp['spurious']} spurious | "
            f"{_pair(angles['daughters_mean_abs'], angles['daughters_max_abs'])} | "
            f"{_pair(angles['parent_mean_abs'], angles['parent_max_abs'])} | {own_text} | "
            f"{score['points']:,} points ({score['points_measured']:,} scored), {run.get('branches', '?')} branches |")


def _verdict(ok: bool) -> str:
    return "met" if ok else "MISSED"


def _accuracy(short: str, label: str, s: dict) -> str:
    """The issue's accuracy targets against one tool's score, in words."""
    axis, wide = s["axis_distance_voxel"], s["radius_error"]["at_least_6_voxels_across"]
    angles = s["angle_error_deg"]
    parts = []
    if axis["mean"] is not None:
        parts.append(f"axis distance {axis['mean']:.3f} / {axis['p95']:.3f} voxel (goal <= {GOAL_AXIS[0]} / "
                     f"{GOAL_AXIS[1]}): {_verdict(axis['mean'] <= GOAL_AXIS[0] and axis['p95'] <= GOAL_AXIS[1])}")
    if wide["count"]:
        parts.append(f"radius error >= 6 voxels across {wide['mean_percent']:+.2f} % mean, {wide['rms_percent']:.2f} % "
                     f"RMS (goal |mean| <= {GOAL_RADIUS[0]}, RMS <= {GOAL_RADIUS[1]}): "
                     f"{_verdict(abs(wide['mean_percent']) <= GOAL_RADIUS[0] and wide['rms_percent'] <= GOAL_RADIUS[1])}")
    bp = s["branch_points"]
    parts.append(f"branch points {bp['matched']} of {bp['true']} found, {bp['spurious']} spurious (goal: all, none): "
                 f"{_verdict(bp['matched'] == bp['true'] and bp['spurious'] == 0)}")
    worst = max([a for a in (angles["daughters_max_abs"], angles["parent_max_abs"]) if a is not None], default=None)
    if worst is not None:
        parts.append(f"largest angle error {worst:.2f} degrees (goal <= {GOAL_ANGLE}): {_verdict(worst <= GOAL_ANGLE)}")
    return f"{short}, {label}: " + "; ".join(parts) + "."


HEADER = [("| case | tool | seconds | process s | peak MiB (/ image) | VMTK s / tool s | "
          "axis distance mean / p95 (voxel; goal <= 0.1 / 0.3) | radius error mean / RMS %, all | "
          ">= 6 voxels across: radius error mean / RMS % (goal 0.5 / 1) | < 6 voxels across: mean / RMS % | "
          "branch points found / true | angle error between daughters mean / max (deg; goal 0.5) | "
          "daughter-to-parent angle error mean / max (deg) | VMTK's own vectors: angle error mean / max (deg) | "
          "output |"), "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---|"]


def run() -> list[str]:
    from meshloom.examples.centerline_truth import compare_centerlines

    lines, notes, verdicts, best = list(HEADER), [], [], {}
    started = time.perf_counter()
    keep = os.environ.get("MESHLOOM_CENTERLINES_WORK")  # a folder to keep the inputs and outputs in
    with (contextlib.nullcontext(keep) if keep else tempfile.TemporaryDirectory(prefix="meshloom-centerlines-")) as tmp:
        for name in ("y", "tree"):
            case = _prepare(name, Path(tmp) / name)
            truth, volume, vessel = case["phantom"].truth, case["phantom"].volume, case["vessel"]
            voxel = float(min(volume.spacing))
            runs = best[name] = _runs(case)
            image_bytes = int(np.asarray(volume.data).nbytes)
            short = "Y" if name == "y" else "tree 512 x 512 x 200"
            vmtk_seconds = runs["vmtk"]["seconds_total"]
            labels = {f"meshloom-{k}": label for k, (label, _) in MESHLOOM.items()}
            labels["vmtk"] = (f"VMTK {runs['vmtk']['versions']['vmtk']} vmtkcenterlines "
                              "(surface; pointlist seeds from the truth)")
            labels["kimimaro"] = f"kimimaro {runs['kimimaro']['versions']['kimimaro']} TEASAR (mask)"
            scores = {}
            for tool, label in labels.items():
                tree = _tool_tree(tool, runs[tool], truth.seed_point)
                runs[tool]["branches"] = len(tree.branches)
                score = scores[tool] = compare_centerlines(truth, tree, voxel, fit_from=FIT[0], fit_to=FIT[1])
                own = _own_angle_errors(runs[tool], truth) if tool == "vmtk" else None
                lines.append(_row(short, label, runs[tool], score, image_bytes, vmtk_seconds, own))
            for tool in ("meshloom-image", "meshloom-surface", "vmtk"):
                verdicts.append(_accuracy(short, labels[tool], scores[tool]))
            positions = np.array([b.position for b in truth.centerline_tree().bifurcations(*FIT)]).reshape(-1, 3)
            in_mask = int(_inside(vessel.mask, positions).sum()) if len(positions) else 0
            depth = truth.signed_distance(vessel.surface.points) / voxel
            notes.append(f"{short}: {case['label']}; {len(truth.branches)} true branches, {len(positions)} true branch "
                         f"points ({in_mask} inside the segmentation VMTK and kimimaro get: "
                         f"{int(np.count_nonzero(vessel.mask.data)):,} voxels, "
                         f"{len(vessel.loops.cuts) if vessel.loops else 0} loops cut); true radii "
                         f"{truth.radius.min() / voxel:.1f} to {truth.radius.max() / voxel:.1f} voxels; surface "
                         f"{len(vessel.surface.triangles):,} triangles, signed distance of its vertices to the exact "
                         f"surface mean {depth.mean():+.2f}, RMS {np.sqrt(np.mean(depth ** 2)):.2f} voxel (negative: "
                         f"inside; every surface-based radius inherits it).")
            for kind in MESHLOOM:
                r = runs[f"meshloom-{kind}"]
                stages = ", ".join(f"{k} {v:.2f}" for k, v in r["stages"].items() if not k.endswith("total"))
                notes.append(f"{short}, {MESHLOOM[kind][0]}: {r['input_points']:,} wall points; stages (s): {stages}; "
                             f"imports {r['import_seconds']:.1f} s; every round (s): "
                             f"{', '.join(f'{s:.2f}' for s in r['seconds_all'])}.")
            v = runs["vmtk"]
            s = v["seconds"]
            notes.append(f"{short}, VMTK: {v['centerline_paths'] - v['failed_paths']} of {v['centerline_paths']} "
                         f"source-to-target paths traced ({v['failed_paths']} stopped at once: \"Degenerate descent "
                         f"detected. Target not reached\"); centerlines {s['centerlines']:.2f} s + branch extraction "
                         f"and merge {s['branches']:.2f} s + bifurcation vectors {s['bifurcation_vectors']:.2f} s, "
                         f"imports {v['import_seconds']:.1f} s; every round (s): "
                         f"{', '.join(f'{x:.2f}' for x in v['seconds_all'])}. kimimaro: every round (s): "
                         f"{', '.join(f'{x:.2f}' for x in runs['kimimaro']['seconds_all'])}, imports "
                         f"{runs['kimimaro']['import_seconds']:.1f} s.")
    y, t = best["y"], best["tree"]["meshloom-image"]
    speed = y["vmtk"]["seconds_total"] / y["meshloom-surface"]["seconds_total"]
    fast = y["vmtk"]["seconds_total"] / y["meshloom-surface-fast"]["seconds_total"]
    tree_peak = t["peak_bytes"] / int(np.prod(TREE_SHAPE) * 4)
    venvs = "; ".join(f"{p} venv: Python {i['python']}, {i['size_bytes'] / 2**20:.0f} MiB, made in "
                      f"{i['install_seconds']:.0f} s" for p, i in ((p, peers.info(p)) for p in peers.PEERS))
    summary = [
        (f"**Speed, Y (goal >= {GOAL_SPEEDUP:g}x VMTK on the same surface):** VMTK "
        f"{y['vmtk']['seconds_total']:.2f} s / meshloom from the surface {y['meshloom-surface']['seconds_total']:.2f} s "
        f"= {speed:.2f}x: {_verdict(speed >= GOAL_SPEEDUP)}; with the self-intersection test skipped "
        f"(intersections=False, {y['meshloom-surface-fast']['seconds_total']:.2f} s) {fast:.2f}x: "
        f"{_verdict(fast >= GOAL_SPEEDUP)}; meshloom from the image and seed "
        f"({y['meshloom-image']['seconds_total']:.2f} s, its own segmentation included; not VMTK's input, so not "
        f"the target's measure) {y['vmtk']['seconds_total'] / y['meshloom-image']['seconds_total']:.1f}x. The issue "
        f"quotes VMTK at 36 s on a 2.6 M-voxel Y; here it took {y['vmtk']['seconds_total']:.1f} s, and the ratios "
        f"are against that. Where meshloom's time goes: the stages in the notes (the surface front-end's checks "
        f"{y['meshloom-surface']['stages']['front-end checks']:.2f} s of {y['meshloom-surface']['seconds_total']:.2f} s)."),
        (f"**512 x 512 x 200 tree from the image (goal <= {GOAL_TREE_SECONDS:g} s, peak <= {GOAL_TREE_PEAK:g}x the "
        f"image's {int(np.prod(TREE_SHAPE) * 4) / 2**20:.0f} MiB):** {t['seconds_total']:.2f} s: "
        f"{_verdict(t['seconds_total'] <= GOAL_TREE_SECONDS)}; peak {t['peak_bytes'] / 2**20:.0f} MiB = "
        f"{tree_peak:.2f}x: {_verdict(tree_peak <= GOAL_TREE_PEAK)}."),
        "**Accuracy against the issue's targets** (the issue sets them for meshloom; VMTK's for comparison):"]
    return lines + [""] + [f"{x}\n" for x in summary[:-1]] + [summary[-1], ""] + [f"- {v}" for v in verdicts] + \
        ["", "Notes:", ""] + [f"- {n}" for n in notes] + \
        [f"- {venvs}; this section took {time.perf_counter() - started:.0f} s."]


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--child":
        _meshloom_child(sys.argv[2], sys.argv[3])
    else:
        print("\n".join(run()))
