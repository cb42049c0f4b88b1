"""The exact centerlines of a phantom and the measures that score extracted centerlines against them.

A phantom's vessels are round cones (tapered capsules) between consecutive axis points, so its
axes are exactly the polylines of its PhantomTruth (meshloom.examples.phantoms) and its radius at an
axis point is the radius of the ball centred there. Each measure is a PhantomTruth method
(``truth.centerline_tree()``, ``truth.axis_distance(points)``, ``truth.branch_points()``); this
module holds them, as functions of a truth, with the round-cone distance they rest on:

- ``centerline_tree(truth)``: the axes as a meshloom.centerline.CenterlineTree. The truth repeats a
  branch point at the start of each daughter's run; the tree keeps it once (the daughters' runs start
  at their parent's last index) with the parent's radius there. ``tree_index(truth)`` maps truth
  point indices to tree point indices.
- ``axis_distance(truth, points)``: for each query point the distance to the nearest true axis, the
  true radius there, the branch and the arc position along it, and whether it lies away from branch
  points, ends and aneurysm sacs (where the issue's accuracy targets are measured).
- ``branch_points(truth)``: the true branch points with the unit directions of the parent and the
  daughters there and the angles between them.
- ``compare_centerlines(truth, tree, voxel_mm)``: extracted centerlines scored as issue 15 states its
  targets (axis distance in voxels, radius error, branch points found and spurious, angle errors).

All lengths are mm, angles degrees; everything is numpy, vectorised over the query points.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._arrays import non_negative_number, positive_number, real_array
from .._core import InputError
from ..centerline.reconstruct import FIT_FROM, FIT_TO
from ..centerline.tree import CenterlineTree
from ..surface.clip import clip_by_plane
from ..surface.triangle_surface import TriangleSurface

__all__ = ["AxisDistance", "TrueBranchPoint", "axis_distance", "branch_points", "centerline_tree", "compare_centerlines",
           "cut_open", "end_points", "nearest_round_cone", "round_cone_distance", "tree_index"]


# ------------------------------------------------------------------------------- round cones

def round_cone_distance(p, a, b, r1, r2):
    """Exact signed distance from points ``p`` (..., 3) to round cones from sphere (a, r1) to
    sphere (b, r2) (broadcasting; Quilez's closed form, one square root). Needs |a b| > |r1 - r2|.
    With r1 = r2 = 0 it is the distance to the segment a b."""
    ba = b - a
    l2 = np.einsum("...i,...i->...", ba, ba)
    rr = r1 - r2
    a2 = l2 - rr * rr
    il2 = 1.0 / l2
    pa = p - a
    y = np.einsum("...i,...i->...", pa, ba)
    z = y - l2
    q = pa * l2[..., None] - ba * y[..., None]
    x2 = np.einsum("...i,...i->...", q, q)
    y2 = y * y * l2
    z2 = z * z * l2
    k = np.sign(rr) * rr * rr * x2
    end = np.sqrt(x2 + z2) * il2 - r2
    start = np.sqrt(x2 + y2) * il2 - r1
    side = (np.sqrt(np.maximum(x2 * a2 * il2, 0.0)) + y * rr) * il2 - r1
    return np.where(np.sign(z) * a2 * z2 > k, end, np.where(np.sign(y) * a2 * y2 < k, start, side))


def nearest_round_cone(points, a, b, ra, rb) -> tuple[np.ndarray, np.ndarray]:
    """(distance (n,), index (n,) int64): the smallest signed distance from each of ``points``
    (n, 3) to the round cones ``a``-``b`` (m, 3) of radii ``ra``, ``rb`` (m,), and which cone gives it
    (the first on a tie). Zero radii: the nearest segment. Pruned per chunk of points: |p - a| - ra
    bounds a point's distance from above, a cone's bounding sphere from below, so a cone below no
    point's upper bound is never evaluated."""
    flat = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    distance = np.empty(len(flat))
    index = np.empty(len(flat), dtype=np.int64)
    centre = (a + b) / 2
    reach = np.linalg.norm(b - a, axis=1) / 2 + np.maximum(ra, rb)
    chunk = 2048
    for s in range(0, len(flat), chunk):
        block = flat[s:s + chunk]
        bound = np.linalg.norm(block[:, None] - a[None], axis=2) - ra
        upper = bound.min(axis=1)
        lower = np.linalg.norm(block[:, None] - centre[None], axis=2) - reach
        keep = (lower <= upper[:, None]).any(axis=0)
        keep[bound.argmin(axis=1)] = True  # the cones giving the upper bounds, whatever the rounding
        need = np.flatnonzero(keep)
        best = np.full(len(block), np.inf)
        which = np.zeros(len(block), dtype=np.int64)
        rows = np.arange(len(block))
        for t in range(0, len(need), 64):
            use = need[t:t + 64]
            d = round_cone_distance(block[:, None], a[use][None], b[use][None], ra[use][None], rb[use][None])
            j = d.argmin(axis=1)
            dj = d[rows, j]
            better = dj < best
            best[better] = dj[better]
            which[better] = use[j[better]]
        distance[s:s + chunk] = best
        index[s:s + chunk] = which
    return distance, index


# --------------------------------------------------------------------------- the tree of axes

def tree_index(truth) -> np.ndarray:
    """int64 (n,): the index in ``centerline_tree(truth)`` of each truth point. A daughter's first
    point (the truth's copy of the branch point) maps to its parent's last point; the others keep
    their order."""
    n = len(truth.points)
    keep = np.ones(n, dtype=bool)
    starts = truth.branches[truth.parent >= 0, 0]
    keep[starts] = False
    index = np.cumsum(keep) - 1
    for b in np.flatnonzero(truth.parent >= 0):
        index[truth.branches[b, 0]] = index[truth.branches[truth.parent[b], 1] - 1]
    return index


def centerline_tree(truth) -> CenterlineTree:
    """The exact axes as a CenterlineTree: the truth's points without the daughters' copies of
    their branch points (the daughters' runs start at their parent's last index, which keeps the
    parent's radius), the same branches and parents. InputError for a closed ring (the torus): a
    ring is not a tree."""
    if np.any(truth.closed):
        raise InputError(f"a {truth.kind} phantom has a closed ring (branch "
                         f"{int(np.flatnonzero(truth.closed)[0])}): its axes are not a centerline tree")
    index = tree_index(truth)
    keep = np.ones(len(truth.points), dtype=bool)
    keep[truth.branches[truth.parent >= 0, 0]] = False
    branches = [index[start:stop] for start, stop in truth.branches]
    return CenterlineTree(truth.points[keep], truth.radius[keep], branches, truth.parent.copy(),
                          info={"source": "phantom truth", "kind": truth.kind})


def end_points(truth) -> tuple[np.ndarray, np.ndarray]:
    """(positions (k, 3), radii (k,)) of the vessel ends: each root's first point, then the last
    point of each branch without daughters (a closed ring has none)."""
    has_daughter = np.zeros(len(truth.branches), dtype=bool)
    has_daughter[truth.parent[truth.parent >= 0]] = True
    open_ = ~truth.closed
    ends = np.concatenate([truth.branches[(truth.parent < 0) & open_, 0],
                           truth.branches[~has_daughter & open_, 1] - 1])
    return truth.points[ends], truth.radius[ends]


def cut_open(surface: TriangleSurface, truth, depth: int = 3) -> tuple[TriangleSurface, list[tuple]]:
    """A phantom's closed vessel ``surface`` cut open across its true axis at the root's start and
    at each leaf's end, ``depth`` axis points in from the rounded tip (clip_by_plane, within 3
    radii of the axis), as a vessel surface is exported with its inlets and outlets open. Returns
    the surface and the cuts: (point on the axis, unit normal out of the vessel, true radius,
    branch), the root's first."""
    has_daughter = np.zeros(len(truth.branches), dtype=bool)
    has_daughter[truth.parent[truth.parent >= 0]] = True
    cuts = []
    for n, (start, stop) in enumerate(truth.branches):
        if truth.closed[n] or (truth.parent[n] >= 0 and has_daughter[n]):
            continue
        ends = ([(start + depth, start + depth - 1)] if truth.parent[n] < 0 else []) + \
            ([(stop - 1 - depth, stop - depth)] if not has_daughter[n] else [])
        for k, toward in ends:
            normal = truth.points[toward] - truth.points[k]
            cuts.append((truth.points[k], normal / np.linalg.norm(normal), float(truth.radius[k]), n))
    for point, normal, radius, _ in cuts:
        surface = clip_by_plane(surface, point, normal, within=3 * radius)
    return surface, cuts


def _junctions(truth) -> tuple[np.ndarray, np.ndarray]:
    """(positions (k, 3), radii (k,)) of the branch points; the radius is the largest of the
    vessels meeting there (the parent's and each daughter's at that point)."""
    parents = np.unique(truth.parent[truth.parent >= 0])
    last = truth.branches[parents, 1] - 1
    radius = truth.radius[last].copy()
    for n, p in enumerate(parents):
        radius[n] = max(radius[n], truth.radius[truth.branches[truth.parent == p, 0]].max())
    return truth.points[last], radius


# --------------------------------------------------------------------------- distance to the axes

@dataclass
class AxisDistance:
    """The nearest true axis point of each query point (arrays shaped like the queries).

    ``distance`` mm from the query to the axis; ``radius`` mm, the true radius at the nearest axis
    point ``foot`` (the ball of the round cones centred there); ``section_radius`` mm, the radius of
    the vessel's cross-section perpendicular to the axis there (radius / sqrt(1 - slope^2) for a
    radius that changes by ``slope`` mm per mm of axis: equal to ``radius`` where it is constant);
    ``branch`` the truth branch and ``arc`` mm the position along it from its first point; ``away``
    True where the foot is away from branch points, ends and aneurysm sacs (see axis_distance)."""

    distance: np.ndarray
    radius: np.ndarray
    section_radius: np.ndarray
    branch: np.ndarray
    arc: np.ndarray
    foot: np.ndarray
    away: np.ndarray


def axis_distance(truth, points, branch_radii: float = 2.0, end_radii: float = 1.0,
                  sac_radii: float = 1.0) -> AxisDistance:
    """Distance from ``points`` (..., 3) mm to the true axes, with the radius, branch and arc
    position at the nearest axis point (AxisDistance). ``away`` excludes the feet within
    ``branch_radii`` x the largest radius meeting at a branch point of it, within ``end_radii`` x the
    end radius of a vessel end, and those whose ball of ``sac_radii`` x the local radius reaches into an
    aneurysm sac (its surface deforms the cross-section there): the issue's accuracy is measured
    "away from branch points and ends" (defaults 2 radii and 1 radius)."""
    branch_radii = non_negative_number(branch_radii, "branch_radii")
    end_radii = non_negative_number(end_radii, "end_radii")
    sac_radii = non_negative_number(sac_radii, "sac_radii")
    p = real_array(points, "points", last=(3,))
    flat = p.reshape(-1, 3)
    a, b, ra, rb, owner = truth.segments()
    ab = b - a
    length = np.linalg.norm(ab, axis=1)
    before = np.cumsum(length) - length
    arc0 = before - before[np.searchsorted(owner, owner)]  # arc at each segment's start, within its branch
    zero = np.zeros(len(a))
    _, s = nearest_round_cone(flat, a, b, zero, zero)
    t = np.clip(np.einsum("ni,ni->n", flat - a[s], ab[s]) / length[s] ** 2, 0.0, 1.0)
    foot = a[s] + t[:, None] * ab[s]
    radius = ra[s] + t * (rb[s] - ra[s])
    slope = (rb[s] - ra[s]) / length[s]
    away = np.ones(len(flat), dtype=bool)
    for centres, radii, factor in (_junctions(truth) + (branch_radii,), end_points(truth) + (end_radii,)):
        if len(centres):
            near = np.linalg.norm(foot[:, None] - centres[None], axis=2) < factor * radii[None]
            away &= ~near.any(axis=1)
    for sac in truth.sacs:
        away &= sac.signed_distance(foot) >= sac_radii * radius
    shape = p.shape[:-1]
    return AxisDistance(np.linalg.norm(flat - foot, axis=1).reshape(shape), radius.reshape(shape),
                        (radius / np.sqrt(1 - slope ** 2)).reshape(shape), owner[s].reshape(shape),
                        (arc0[s] + t * length[s]).reshape(shape), foot.reshape(shape + (3,)), away.reshape(shape))


# ------------------------------------------------------------------------------ branch points

@dataclass(frozen=True, eq=False)
class TrueBranchPoint:
    """A true branch point: ``point`` its index in centerline_tree() (the shared point of the
    branches), ``position`` (3,) mm, ``radius`` mm the parent's there, ``parent`` and ``daughters``
    the truth branches; ``parent_direction`` (3,) the parent's unit direction arriving (along the
    flow, toward the point) and ``daughter_directions`` (k, 3) the daughters' leaving it;
    ``daughter_angles`` (k, k) degrees between daughters; ``parent_angles`` (k,) degrees between
    each daughter and the parent's direction (0: straight on)."""

    point: int
    position: np.ndarray
    radius: float
    parent: int
    daughters: tuple[int, ...]
    parent_direction: np.ndarray
    daughter_directions: np.ndarray
    daughter_angles: np.ndarray
    parent_angles: np.ndarray


def _angle(u, v):
    """Degrees between unit vectors (broadcasting), accurate at any angle (atan2 of |u x v|, u . v)."""
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), np.einsum("...i,...i->...", u, v)))


def _direction(line, fit_length):
    """Unit vector from ``line[0]`` to the point ``fit_length`` mm along the polyline (the end if it
    is shorter); None: to ``line[1]`` (the tangent)."""
    if fit_length is None:
        target = line[1]
    else:
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
        s = min(fit_length, arc[-1])
        k = min(int(np.searchsorted(arc, s, side="right")), len(line) - 1)
        w = (s - arc[k - 1]) / (arc[k] - arc[k - 1])
        target = line[k - 1] + w * (line[k] - line[k - 1])
    v = target - line[0]
    return v / np.linalg.norm(v)


def branch_points(truth, fit_length: float | None = None) -> tuple[TrueBranchPoint, ...]:
    """The true branch points (one per branch with daughters, ordered by that branch), each with
    the directions of its branches and their angles (TrueBranchPoint). ``fit_length`` None: the
    directions are the axes' tangents at the point (exact for every kind: the polylines are the
    axes); a length in mm: the chords from the point to the axis points that far along each branch,
    as direction vectors fitted over a stated length past the bifurcation measure them."""
    if fit_length is not None:
        fit_length = positive_number(fit_length, "fit_length")
    index = tree_index(truth)
    out = []
    for p in np.unique(truth.parent[truth.parent >= 0]):
        start, stop = truth.branches[p]
        daughters = tuple(int(d) for d in np.flatnonzero(truth.parent == p))
        incoming = -_direction(truth.points[start:stop][::-1], fit_length)
        leaving = np.array([_direction(truth.points[slice(*truth.branches[d])], fit_length) for d in daughters])
        out.append(TrueBranchPoint(int(index[stop - 1]), truth.points[stop - 1].copy(), float(truth.radius[stop - 1]),
                                   int(p), daughters, incoming, leaving,
                                   _angle(leaving[:, None], leaving[None]), _angle(incoming[None], leaving)))
    return tuple(out)


# ------------------------------------------------------------------- scoring extracted centerlines

def _percent(values: np.ndarray) -> dict:
    """mean and RMS of relative errors, in %, and the count (None without values)."""
    if not len(values):
        return {"mean_percent": None, "rms_percent": None, "count": 0}
    return {"mean_percent": float(100 * values.mean()), "rms_percent": float(100 * np.sqrt(np.mean(values ** 2))),
            "count": int(len(values))}


def _angle_pairs(found_directions: np.ndarray, true_directions: np.ndarray) -> list[int]:
    """For each true daughter direction, the found daughter whose direction is nearest (greedy on
    the angles between them, each found daughter used once)."""
    cost = _angle(true_directions[:, None], found_directions[None])
    match, used = [-1] * len(true_directions), set()
    for flat in np.argsort(cost, axis=None):
        t, f = divmod(int(flat), cost.shape[1])
        if match[t] < 0 and f not in used:
            match[t] = f
            used.add(f)
    return match


def compare_centerlines(truth, tree: CenterlineTree, voxel_mm: float, *, branch_radii: float = 2.0,
                        end_radii: float = 1.0, fit_from: float = FIT_FROM, fit_to: float = FIT_TO) -> dict:
    """Score ``tree`` (extracted centerlines) against the phantom's exact axes, as issue 15 states
    its targets, measured at the tree's points away from branch points and ends (axis_distance with
    ``branch_radii``, ``end_radii``): the distance to the true axis in voxels of ``voxel_mm`` (mean,
    p95, max), the radius error against the true cross-section radius in % (mean, RMS; all vessels,
    those >= 6 voxels across and those < 6), the true branch points found (a tree branch point
    within 2 true radii of each, each used once), the tree's branch points that match none
    (spurious), and at each matched bifurcation the errors of the angles between daughters and of each
    daughter to the parent, both sides measured alike: lines fitted from ``fit_from`` to ``fit_to``
    radii past the branch point (meshloom.centerline.bifurcations) on the tree and on the exact axes
    (per match, where the daughters number the same on both; summarized in ``angle_error_deg``).
    JSON-able."""
    voxel_mm = positive_number(voxel_mm, "voxel_mm")
    if not isinstance(tree, CenterlineTree):
        raise InputError(f"tree must be a meshloom.centerline.CenterlineTree, got {type(tree).__name__}")
    d = axis_distance(truth, tree.points, branch_radii, end_radii)
    away = d.away
    dist = d.distance[away] / voxel_mm
    rel = (tree.radius[away] - d.section_radius[away]) / d.section_radius[away]
    wide = 2 * d.section_radius[away] >= 6 * voxel_mm
    out = {
        "voxel_mm": voxel_mm, "points": int(len(tree.points)), "points_measured": int(away.sum()),
        "axis_distance_voxel": {"mean": float(dist.mean()) if len(dist) else None,
                                "p95": float(np.percentile(dist, 95)) if len(dist) else None,
                                "max": float(dist.max()) if len(dist) else None},
        "radius_error": {"all": _percent(rel), "at_least_6_voxels_across": _percent(rel[wide]),
                         "under_6_voxels_across": _percent(rel[~wide])},
    }
    true_tree = centerline_tree(truth)
    true_bifs = true_tree.bifurcations(fit_from, fit_to)
    found_bifs = tree.bifurcations(fit_from, fit_to) if tree.branch_points else []
    found_at = np.array([b.position for b in found_bifs]).reshape(-1, 3)
    used, matches = set(), []
    for tb in true_bifs:
        if not len(found_at):
            break
        gap = np.linalg.norm(found_at - tb.position, axis=1)
        for k in np.argsort(gap):
            if gap[k] > 2 * tb.radius:
                break
            if int(k) not in used:
                used.add(int(k))
                matches.append((tb, found_bifs[int(k)], float(gap[k])))
                break
    angle_errors, parent_errors, records = [], [], []
    for tb, fb, gap in matches:
        record = {"position_mm": tb.position.tolist(), "found_at_mm": fb.position.tolist(), "offset_voxel": gap / voxel_mm,
                  "true_daughters": len(tb.daughters), "found_daughters": len(fb.daughters)}
        if len(fb.daughters) == len(tb.daughters):
            pair = _angle_pairs(np.array([x.direction for x in fb.daughters]), np.array([x.direction for x in tb.daughters]))
            errors = [fb.angle(pair[i], pair[j]) - value for i, j, value in tb.daughter_angles]
            parents = [fb.parent_angles[pair[i]] - value for i, value in enumerate(tb.parent_angles)]
            angle_errors += errors
            parent_errors += parents
            record.update({"daughter_angle_errors_deg": [float(e) for e in errors],
                           "parent_angle_errors_deg": [float(e) for e in parents]})
        records.append(record)
    out["branch_points"] = {"true": len(true_bifs), "found": len(found_bifs), "matched": len(matches),
                            "spurious": len(found_bifs) - len(matches), "matches": records}
    out["angle_error_deg"] = {
        "daughters_mean_abs": float(np.mean(np.abs(angle_errors))) if angle_errors else None,
        "daughters_max_abs": float(np.max(np.abs(angle_errors))) if angle_errors else None,
        "parent_mean_abs": float(np.mean(np.abs(parent_errors))) if parent_errors else None,
        "parent_max_abs": float(np.max(np.abs(parent_errors))) if parent_errors else None,
        # both kinds together, for a one-figure summary
        "median_abs": float(np.median(np.abs(angle_errors + parent_errors))) if angle_errors + parent_errors else None,
        "max_abs": float(np.max(np.abs(angle_errors + parent_errors))) if angle_errors + parent_errors else None}
    return out
