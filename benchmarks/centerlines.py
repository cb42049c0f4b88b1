"""Centerline benchmark (issue 15): meshloom's centerlines side by side with VMTK's vmtkcenterlines
on the same surface and with kimimaro's TEASAR skeleton of the same segmentation, on a Y phantom of
0.25 mm voxels and on the 512 x 512 x 200 tree phantom, every tool's output measured the same way
against the phantom's exact axis and radii.

Inputs. Each phantom is segmented and surfaced as `meshloom surface` does
(meshloom.pipeline.extract_vessel_surface from the truth's seed: connected-threshold region growing,
loop removal, Marching Tetrahedra of the image restricted to the mask). The closed surface (.vtp,
meshloom.io.write_surface) goes to VMTK and to meshloom's surface extraction, the mask to kimimaro,
the image and the seed to meshloom's image extraction.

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
neurons), fix_branching, no soma; radius: its boundary distance at the vertices.

Timing and memory. A fresh process per call, the tools taking turns (3 rounds on the Y, 2 on the
tree), the best time kept. "seconds": the wall clock of the tool's own calls (VMTK: centerlines,
branches, bifurcation vectors); "process s": the whole subprocess with interpreter start, imports
and file input/output. Peak: growth of the resident set's high-water mark (VmHWM, reset when the
input is loaded) during the calls, MiB and over the phantom image's bytes (float32); ru_maxrss
would not do, as Linux carries it across exec from the large parent.

Errors, one measure for every tool (`_Truth` below, to be swapped for the phantoms' exact-truth
helpers). Each centerline point is projected onto the true axis polylines: its axis distance and
the true radius there. Only points whose projection lies more than 2 true radii from every true
branch point and end count. Axis distance in voxels of the smallest spacing, mean and 95th
percentile; radius error (r - r_true) / r_true, signed mean and RMS, over all vessels and over
those >= 6 voxels across. Branches found: a true branch counts when 80 % of its interior axis
samples (0.5 voxel apart) have a centerline point within max(radius, 1 voxel), out of the
branches whose samples lie 80 % in the mask. Spurious ends: leaf branches longer than the local
radius ending more than 3 radii (>= 2 voxels) from every end of the segmented tree. Bifurcations:
those whose branches the mask holds and are >= 4 parent radii long; found when the tool has a
branch point within 2 parent radii of the true one; each branch's direction is the principal axis
of its polyline resampled over arc length [r, 3 r] from the branch point (r the true parent
radius, the parent's pointing into the bifurcation), the same for the truth and every tool; the
errors are |tool - truth| of each daughter's angle to the parent and of the angles between
daughters, mean and max. "Own angles": the tool's own bifurcation vectors (VMTK:
chords from the ends of its bifurcation region to the touching spheres' centres) against the same
true angles; on curved branches part of that error is VMTK's other choice of where to measure.

meshloom's rows read "not yet run" until meshloom.centerline.extract lands; the integration checks
the two calls in `_meshloom_child` against the landed signature. They must not reach main unfilled.
"""
from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import peers

Y_SHAPE, Y_SPACING = (128, 128, 160), (0.25, 0.25, 0.25)  # 2.6 M voxels
TREE_SHAPE, TREE_SPACING = (512, 512, 200), (0.3, 0.3, 0.4)
REPEATS = {"y": 3, "tree": 2}
EXCLUDE = 2.0  # radii around true branch points and ends left out of the error measures
SEED_INSET = 2.0  # radii between a VMTK seed and the end of the segmented vessel, along the true axis
KIMIMARO = {"scale": 1.5, "pdrf_scale": 100000, "pdrf_exponent": 4, "soma_detection_threshold": 1e9,
            "soma_acceptance_threshold": 1e9, "soma_invalidation_scale": 0, "soma_invalidation_const": 0}
KIMIMARO_OPTIONS = {"dust_threshold": 0, "fix_branching": True, "fix_borders": True, "parallel": 1}


# --------------------------------------------------------------------------------------- inputs

def _phantom(name: str):
    """(phantom, label) of case ``name``."""
    from meshloom.examples.phantoms import KINDS, make_phantom

    if name == "tree":
        return (make_phantom("tree", shape=TREE_SHAPE, spacing=TREE_SPACING, seed=0),
                "tree phantom 512 x 512 x 200, 0.3 x 0.3 x 0.4 mm (seed 0)")
    if "y" in KINDS:
        return make_phantom("y", shape=Y_SHAPE, spacing=Y_SPACING, seed=0), "Y phantom 128 x 128 x 160, 0.25 mm"
    return (make_phantom("tree", shape=Y_SHAPE, spacing=Y_SPACING, generations=2, seed=0),
            "Y stand-in 128 x 128 x 160, 0.25 mm: make_phantom(\"tree\", generations=2) until make_phantom(\"y\") "
            "lands (one bifurcation, curved tapered branches)")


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
    source, targets, tips = _ends(truth, vessel.mask)
    case = {"name": name, "label": label, "work": work, "phantom": phantom, "vessel": vessel, "source": source,
            "targets": targets, "tips": tips}
    if _meshloom_ready():
        np.save(work / "volume.npy", np.asarray(phantom.volume.data))
        (work / "image.json").write_text(json.dumps({"spacing": list(phantom.volume.spacing),
                                                     "origin": np.asarray(phantom.volume.origin).tolist(),
                                                     "seed": truth.seed_point.tolist()}))
    return case


# ----------------------------------------------------------------------------- the tools' runs

def _meshloom_ready() -> bool:
    import meshloom.centerline

    return hasattr(meshloom.centerline, "extract")


def _meshloom_child(kind: str, work: str) -> None:
    """One timed meshloom extraction in this fresh process (``kind``: surface | image)."""
    from meshloom import centerline

    work = Path(work)
    if kind == "surface":
        from meshloom.io import read_surface

        given = read_surface(work / "surface.vtp")
        call = lambda: centerline.extract(given)  # integration: check against the landed signature
    else:
        from meshloom.image.volume import Volume

        meta = json.loads((work / "image.json").read_text())
        given = Volume(np.load(work / "volume.npy"), tuple(meta["spacing"]), meta["origin"])
        call = lambda: centerline.extract(given, seed=meta["seed"])  # integration: idem
    meter = peers.PeakMeter()
    start = time.perf_counter()
    tree = call()
    seconds = time.perf_counter() - start
    peak = meter.growth()
    lengths = [len(b) for b in tree.branches]
    np.savez(work / f"meshloom-{kind}-arrays.npz", points=tree.points, radius=tree.radius,
             branch_ids=np.concatenate(tree.branches), branch_offsets=np.concatenate([[0], np.cumsum(lengths)]),
             parent=tree.parent)
    (work / f"meshloom-{kind}-result.json").write_text(json.dumps({"seconds_total": seconds, "peak_bytes": peak}))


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
    tools = {
        "vmtk": lambda: peers.run_vmtk(work / "surface.vtp", case["source"], case["targets"], work),
        "kimimaro": lambda: peers.run_kimimaro(work / "mask.npy", volume.spacing, volume.origin,
                                               {"teasar_params": kimimaro, **KIMIMARO_OPTIONS}, work),
    }
    if _meshloom_ready():
        tools["meshloom-surface"] = lambda: _run_meshloom("surface", work)
        tools["meshloom-image"] = lambda: _run_meshloom("image", work)
    runs = {name: [] for name in tools}
    for _ in range(REPEATS[case["name"]]):
        for name, call in tools.items():
            runs[name].append(call())
    best = {}
    for name, r in runs.items():
        best[name] = min(r, key=lambda x: x["seconds_total"])
        best[name]["peak_bytes"] = min(x["peak_bytes"] for x in r)
        best[name]["repeats"] = len(r)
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
        edges = np.vstack([np.stack([ids[a:b - 1], ids[a + 1:b]], axis=1) for a, b in zip(offsets[:-1], offsets[1:])])
        return tree_from_edges(data["points"], data["radius"], edges, root_near)
    if name == "kimimaro":
        return tree_from_edges(data["vertices"], data["radius"], data["edges"], root_near)
    from meshloom.centerline import CenterlineTree

    ids, offsets = data["branch_ids"], data["branch_offsets"]
    return CenterlineTree(data["points"], data["radius"], [ids[a:b] for a, b in zip(offsets[:-1], offsets[1:])],
                          data["parent"])


def _own_vectors(name: str, run: dict) -> list:
    """[(position, upstream vectors, downstream vectors)] per bifurcation, from a tool's own output."""
    if name != "vmtk":
        return []
    data = np.load(run["arrays"])
    out = []
    for b in np.unique(data["bv_bifurcations"]):
        sel = data["bv_bifurcations"] == b
        vectors, orientation = data["bv_vectors"][sel], data["bv_orientation"][sel]
        out.append((data["bv_points"][sel].mean(axis=0), vectors[orientation == 0], vectors[orientation == 1]))
    return out


# ---------------------------------------------------------------------------- truth measures

class _Truth:
    """The exact axis of a phantom as the measures need it: projection of points onto it, and which
    projections lie away from branch points and ends. Small on purpose: the phantoms' exact-truth
    helpers (distance to the true axis, true angles) replace it when they land."""

    def __init__(self, truth, mask, tips):
        self.truth = truth
        self.voxel = float(min(mask.spacing))
        self.a, self.b, self.ra, self.rb, self.owner = truth.segments()
        joints = [int(truth.branches[p][1]) - 1 for p in truth.parent if p >= 0]
        roots = [int(truth.branches[n][0]) for n in np.flatnonzero(truth.parent < 0)]
        leaves = [int(stop) - 1 for n, (_, stop) in enumerate(truth.branches)
                  if not truth.closed[n] and n not in set(truth.parent.tolist())]
        special = np.unique(joints + roots + leaves).astype(int)
        self.special, self.special_r = truth.points[special], truth.radius[special]
        self.tips = np.array([p for p, _ in tips]), np.array([r for _, r in tips])
        self.samples, self.sample_r, self.sample_branch = self._samples(0.5 * self.voxel)
        self.sample_interior = self.interior(self.samples)
        self.sample_in_mask = _inside(mask, self.samples)
        self.held = sum(self.holds(n) for n in range(len(truth.branches)))

    def holds(self, n) -> bool:
        """Whether true branch ``n`` can be found: enough interior samples, 80 % of them in the mask."""
        sel = self.sample_interior & (self.sample_branch == n)
        return bool(sel.sum() >= 3 and self.sample_in_mask[sel].mean() >= 0.8)

    def project(self, points):
        """(distance, true radius, branch, foot point) of each point's nearest point on the axis."""
        points = np.atleast_2d(points)
        ab = self.b - self.a
        l2 = np.einsum("ij,ij->i", ab, ab)
        dist, radius = np.empty(len(points)), np.empty(len(points))
        branch, foot = np.empty(len(points), np.int64), np.empty((len(points), 3))
        for s in range(0, len(points), 512):
            p = points[s:s + 512]
            t = np.clip(np.einsum("pij,ij->pi", p[:, None] - self.a[None], ab) / l2, 0, 1)
            q = self.a[None] + t[..., None] * ab[None]
            d = np.linalg.norm(p[:, None] - q, axis=2)
            k = np.argmin(d, axis=1)
            rows = np.arange(len(p))
            dist[s:s + 512], foot[s:s + 512] = d[rows, k], q[rows, k]
            radius[s:s + 512] = self.ra[k] + t[rows, k] * (self.rb[k] - self.ra[k])
            branch[s:s + 512] = self.owner[k]
        return dist, radius, branch, foot

    def interior(self, foot) -> np.ndarray:
        """Whether each axis point lies more than EXCLUDE radii from every branch point and end."""
        d = np.linalg.norm(np.atleast_2d(foot)[:, None] - self.special[None], axis=2)
        return np.all(d > EXCLUDE * self.special_r[None], axis=1)

    def _samples(self, step):
        pts, rad, owner = [], [], []
        for a, b, ra, rb, n in zip(self.a, self.b, self.ra, self.rb, self.owner):
            k = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
            t = np.arange(k)[:, None] / k
            pts.append(a + t * (b - a))
            rad.append(ra + t[:, 0] * (rb - ra))
            owner.append(np.full(k, n))
        return np.vstack(pts), np.concatenate(rad), np.concatenate(owner)

    def direction(self, line, r) -> np.ndarray:
        """Unit direction of ``line`` (from its first point on), fitted over arc length [r, 3 r]."""
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
        hi = min(3 * r, s[-1])
        t = np.linspace(min(r, hi / 3), hi, 9)
        pts = np.stack([np.interp(t, s, line[:, c]) for c in range(3)], axis=1)
        v = np.linalg.svd(pts - pts.mean(axis=0))[2][0]
        return v if v @ (pts[-1] - pts[0]) >= 0 else -v

    def bifurcations(self):
        """[(point, parent radius, parent direction into it, [daughter directions])] per true branch
        point whose parent and daughters the mask holds and are all 4 parent radii long at least
        (a stub shorter than the fitting window has no direction to compare)."""
        t = self.truth
        out = []
        for p in np.unique(t.parent[t.parent >= 0]):
            a, b = t.branches[p]
            r = float(t.radius[b - 1])
            children = np.flatnonzero(t.parent == p)
            lines = [t.points[a:b][::-1]] + [t.points[t.branches[c][0]:t.branches[c][1]] for c in children]
            if not all(self.holds(n) for n in [p, *children]) or \
                    min(np.linalg.norm(np.diff(q, axis=0), axis=1).sum() for q in lines) < 4 * r:
                continue
            out.append((t.points[b - 1], r, -self.direction(lines[0], r), [self.direction(q, r) for q in lines[1:]]))
        return out


def _angle(u, v) -> float:
    return float(np.degrees(np.arccos(np.clip(u @ v / (np.linalg.norm(u) * np.linalg.norm(v)), -1, 1))))


def _angle_errors(true_parent, true_daughters, parent, daughters) -> list[float]:
    """|tool - truth| of each daughter's angle to the parent and of the daughters' angles to each
    other, the tool's daughters paired with the true ones greedily by direction."""
    pairs, used = [], set()
    cost = sorted((_angle(d, t), i, j) for i, d in enumerate(daughters) for j, t in enumerate(true_daughters))
    for _, i, j in cost:
        if i not in {p[0] for p in pairs} and j not in used:
            pairs.append((i, j))
            used.add(j)
    errors = [abs(_angle(parent, daughters[i]) - _angle(true_parent, true_daughters[j])) for i, j in pairs]
    for x in range(len(pairs)):
        for y in range(x + 1, len(pairs)):
            (i1, j1), (i2, j2) = pairs[x], pairs[y]
            errors.append(abs(_angle(daughters[i1], daughters[i2]) - _angle(true_daughters[j1], true_daughters[j2])))
    return errors


def measure(tree, truth: _Truth, own_vectors=()) -> dict:
    """Every error measure of one tool's CenterlineTree (see the module documentation)."""
    from scipy.spatial import cKDTree

    voxel = truth.voxel
    dist, r_true, _, foot = truth.project(tree.points)
    inner = truth.interior(foot)
    axis = dist[inner] / voxel
    rel = (tree.radius[inner] - r_true[inner]) / r_true[inner]
    wide = rel[r_true[inner] >= 3 * voxel]  # vessels >= 6 voxels across
    # branches found, among those the segmentation holds
    near, _ = cKDTree(tree.points).query(truth.samples)
    close = near <= np.maximum(truth.sample_r, voxel)
    found = 0
    for n in range(len(truth.truth.branches)):
        sel = truth.sample_interior & (truth.sample_branch == n)
        found += truth.holds(n) and close[sel].mean() >= 0.8
    # spurious ends
    tip_p, tip_r = truth.tips
    spurious = 0
    for n, b in enumerate(tree.branches):
        if np.any(tree.parent == n):
            continue
        line = tree.points[b]
        length = np.linalg.norm(np.diff(line, axis=0), axis=1).sum()
        start_r = truth.project(line[:1])[1][0]
        end_d = np.linalg.norm(tip_p - line[-1], axis=1)
        if length > start_r and np.all(end_d > np.maximum((SEED_INSET + 1) * tip_r, 2 * voxel)):
            spurious += 1
    # bifurcation angles: one measure for all, and the tool's own vectors
    errors, own_errors, evaluated, matched = [], [], 0, 0
    bps = tree.branch_points
    for point, r, t_parent, t_daughters in truth.bifurcations():
        evaluated += 1
        if bps:
            d = [np.linalg.norm(tree.points[bp.point] - point) for bp in bps]
            k = int(np.argmin(d))
            if d[k] <= EXCLUDE * r:
                matched += 1
                bp = bps[k]
                parent_line = tree.points[tree.branches[bp.parent]][::-1]
                parent = -truth.direction(parent_line, r)
                daughters = [truth.direction(tree.points[tree.branches[c]], r) for c in bp.daughters]
                errors += _angle_errors(t_parent, t_daughters, parent, daughters)
        own = [(np.linalg.norm(position - point), up, down) for position, up, down in own_vectors
               if len(up) and len(down)]
        if own:
            gap, up, down = min(own, key=lambda o: o[0])
            if gap <= (EXCLUDE + 1) * r:  # VMTK places its vectors' origins at the bifurcation region's ends
                own_errors += _angle_errors(t_parent, t_daughters, up[0], list(down))
    return {"points": len(tree.points), "branches": len(tree.branches), "interior": int(inner.sum()),
            "axis_mean": float(axis.mean()) if len(axis) else float("nan"),
            "axis_p95": float(np.percentile(axis, 95)) if len(axis) else float("nan"),
            "radius_mean": 100 * float(rel.mean()) if len(rel) else float("nan"),
            "radius_rms": 100 * float(np.sqrt(np.mean(rel ** 2))) if len(rel) else float("nan"),
            "wide_mean": 100 * float(wide.mean()) if len(wide) else float("nan"),
            "wide_rms": 100 * float(np.sqrt(np.mean(wide ** 2))) if len(wide) else float("nan"),
            "found": int(found), "held": truth.held, "spurious": spurious, "bifurcations": evaluated,
            "bifurcations_found": matched, "angle_errors": errors, "own_angle_errors": own_errors}


# -------------------------------------------------------------------------------------- table

def _angles(errors) -> str:
    return f"{np.mean(errors):.1f} / {np.max(errors):.1f}" if errors else "-"


def _row(case_label: str, tool: str, run: dict | None, m: dict | None, image_bytes: int) -> str:
    if run is None:
        return f"| {case_label} | {tool} |" + " not yet run |" * 10
    peak = run["peak_bytes"]
    return (f"| {case_label} | {tool} | {run['seconds_total']:.2f} | {run['subprocess_seconds']:.1f} | "
            f"{peak / 2**20:.0f} ({peak / image_bytes:.2f}x) | {m['found']} / {m['held']}, {m['spurious']} spurious | "
            f"{m['axis_mean']:.2f} / {m['axis_p95']:.2f} | {m['radius_mean']:+.1f} / {m['radius_rms']:.1f} | "
            f"{m['wide_mean']:+.1f} / {m['wide_rms']:.1f} | "
            f"{m['bifurcations_found']} / {m['bifurcations']}: {_angles(m['angle_errors'])} | "
            f"{_angles(m['own_angle_errors'])} | {m['points']:,} points, {m['branches']} branches |")


def run() -> list[str]:
    lines = ["| case | tool | seconds | process s | peak MiB (/ image) | branches found, spurious ends | "
             "axis distance mean / p95 (voxel; goal <= 0.1 / 0.3) | radius error mean / RMS % | "
             ">= 6 voxels across: radius error mean / RMS % (goal 0.5 / 1) | "
             "bifurcations found: angle error mean / max (deg; goal 0.5) | own angles: error mean / max (deg) | "
             "output |", "|---|---|---:|---:|---:|---|---:|---:|---:|---|---:|---|"]
    notes, best = [], {}
    started = time.perf_counter()
    keep = os.environ.get("MESHLOOM_CENTERLINES_WORK")  # a folder to keep the inputs and outputs in
    with (contextlib.nullcontext(keep) if keep else tempfile.TemporaryDirectory(prefix="meshloom-centerlines-")) as tmp:
        for name in ("y", "tree"):
            case = _prepare(name, Path(tmp) / name)
            truth, volume, vessel = case["phantom"].truth, case["phantom"].volume, case["vessel"]
            measures = _Truth(truth, vessel.mask, case["tips"])
            runs = best[name] = _runs(case)
            image_bytes = int(np.asarray(volume.data).nbytes)
            short = "Y" if name == "y" else "tree 512 x 512 x 200"
            depth = truth.signed_distance(vessel.surface.points) / measures.voxel
            notes.append(f"{short}: {case['label']}; {len(truth.branches)} true branches, {measures.held} of them "
                         f"in the mask ({int(np.count_nonzero(vessel.mask.data)):,} voxels, "
                         f"{len(vessel.loops.cuts) if vessel.loops else 0} loops cut); surface "
                         f"{len(vessel.surface.triangles):,} triangles, signed distance of its vertices to the exact "
                         f"surface mean {depth.mean():+.2f}, RMS {np.sqrt(np.mean(depth ** 2)):.2f} voxel (negative: "
                         f"inside; every surface-based radius inherits it).")
            for tool, label in (("meshloom-surface", "meshloom, from the surface"),
                                ("meshloom-image", "meshloom, from the image")):
                r = runs.get(tool)
                lines.append(_row(short, label, r, r and measure(_tool_tree(tool, r, truth.seed_point), measures),
                                  image_bytes))
            for tool in ("vmtk", "kimimaro"):
                r = runs[tool]
                version = r["versions"][tool]
                label = (f"VMTK {version} vmtkcenterlines (surface; pointlist seeds from the truth)" if tool == "vmtk"
                         else f"kimimaro {version} TEASAR (mask)")
                m = measure(_tool_tree(tool, r, truth.seed_point), measures, _own_vectors(tool, r))
                lines.append(_row(short, label, r, m, image_bytes))
            v = runs["vmtk"]
            s = v["seconds"]
            notes.append(f"{short}, VMTK: {v['centerline_paths'] - v['failed_paths']} of {v['centerline_paths']} "
                         f"source-to-target paths traced ({v['failed_paths']} stopped at once: \"Degenerate descent "
                         f"detected. Target not reached\"); centerlines {s['centerlines']:.2f} s + branch extraction "
                         f"and merge {s['branches']:.2f} s + bifurcation vectors {s['bifurcation_vectors']:.2f} s, "
                         f"imports {v['import_seconds']:.1f} s; best of {v['repeats']} runs. kimimaro: best of "
                         f"{runs['kimimaro']['repeats']}, imports {runs['kimimaro']['import_seconds']:.1f} s.")
    if "meshloom-surface" in best["y"]:
        y, t = best["y"], best["tree"]["meshloom-image"]
        speed = f"{y['vmtk']['seconds_total'] / y['meshloom-surface']['seconds_total']:.1f}x"
        big = f"{t['seconds_total']:.2f} s, peak {t['peak_bytes'] / int(np.prod(TREE_SHAPE) * 4):.2f}x"
    else:
        speed = big = "not yet run"
    venvs = "; ".join(f"{p} venv: Python {i['python']}, {i['size_bytes'] / 2**20:.0f} MiB, made in "
                      f"{i['install_seconds']:.0f} s" for p, i in ((p, peers.info(p)) for p in peers.PEERS))
    return lines + ["", f"Speed-up VMTK / meshloom from the surface on the Y (goal >= 10x): {speed}. "
                    f"meshloom on the 512 x 512 x 200 tree from the image (goal <= 10 s, peak <= 2x the image): {big}.",
                    ""] + [f"- {n}" for n in notes] + \
        [f"- {venvs}; this section took {time.perf_counter() - started:.0f} s."]


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--child":
        _meshloom_child(sys.argv[2], sys.argv[3])
    else:
        print("\n".join(run()))
