"""Saccular aneurysms on a centerline tree: the centerlines pass a sac, they do not branch into it,
and the report marks it (issue 15).

1. Sac branches. A leaf branch that ends blind (not at an open end) and is wider than its parent
   (mean radius above SAC_WIDTH times the parent's radius at the branch point) and shorter than
   SAC_LENGTH of its own mean radii is the line the extraction drew into a sac, not a vessel: it is
   removed, and a branch point left with one daughter joins the two branches.
2. Sac walls. The wall points farther than FAR local radii from every centerline point are grouped
   (neighbours within GROUP_SPACINGS median point spacings). A group of at least MIN_POINTS points
   that lies on a sphere (least-squares fit, RMS residual under SPHERE_RMS of its radius) at least
   as wide as the vessel there is a sac. A vessel the extraction missed is a tube, not a sphere: its
   group is counted in ``unexplained_points``, not marked.

    tree, report = find_sacs(tree, points, open_ends=())

Each sac: ``centre_mm`` and ``radius_mm`` of the fitted sphere, ``depth_mm`` (how far its farthest
wall point lies beyond the vessel's radius), ``points``, the ``branch`` its nearest centerline
point belongs to, the nearest branch point and the distance to it (``branch_point_mm``,
``distance_to_branch_point_mm``; None without branch points), and ``from_branch`` (True when a sac
branch was removed for it).
"""
from __future__ import annotations

import numpy as np

from .._core import InputError
from .tree import CenterlineTree

__all__ = ["FAR", "GROUP_SPACINGS", "MIN_POINTS", "SAC_LENGTH", "SAC_WIDTH", "SPHERE_RMS", "find_sacs"]

SAC_WIDTH = 1.3       # a sac branch's mean radius over its parent's at the branch point
SAC_LENGTH = 3.0      # ... and its length in its own mean radii, at most
FAR = 2.0             # wall points farther than this many local radii from the centerlines
GROUP_SPACINGS = 3.0  # neighbours of a group: within this many median point spacings
MIN_POINTS = 100      # the least group that can be a sac
SPHERE_RMS = 0.12     # a sac's points lie on a sphere to this share of its radius (RMS)


def _children(tree: CenterlineTree) -> dict[int, list[int]]:
    out: dict[int, list[int]] = {}
    for b, p in enumerate(tree.parent):
        if p >= 0:
            out.setdefault(int(p), []).append(b)
    return out


def _without_branch(tree: CenterlineTree, gone: int) -> CenterlineTree:
    """``tree`` without the leaf branch ``gone``; a parent left with one daughter absorbs it."""
    runs = [list(map(int, b)) for b in tree.branches]
    parent = [int(p) for p in tree.parent]
    up = parent[gone]
    runs[gone], parent[gone] = None, -2  # marked, dropped below
    left = [b for b, p in enumerate(parent) if p == up]
    if up >= 0 and len(left) == 1:
        only = left[0]
        runs[up] = runs[up] + runs[only][1:]
        for b, p in enumerate(parent):
            if p == only:
                parent[b] = up
        runs[only], parent[only] = None, -2
    keep = [b for b in range(len(runs)) if runs[b] is not None]
    renumber = {old: new for new, old in enumerate(keep)}
    used = sorted({i for b in keep for i in runs[b]})
    index = {old: new for new, old in enumerate(used)}
    return CenterlineTree(tree.points[used], tree.radius[used], [[index[i] for i in runs[b]] for b in keep],
                          [renumber[parent[b]] if parent[b] >= 0 else -1 for b in keep], info=dict(tree.info))


def _sac_branches(tree: CenterlineTree, open_ends: np.ndarray) -> tuple[CenterlineTree, list[dict]]:
    removed = []
    while True:
        children = _children(tree)
        for b, run in enumerate(tree.branches):
            up = int(tree.parent[b])
            tip = tree.points[run[-1]]
            if up < 0 or b in children or (len(open_ends) and np.min(np.linalg.norm(open_ends - tip, axis=1)) < 1e-9):
                continue
            mean = float(np.mean(tree.radius[run]))
            length = float(np.sum(np.linalg.norm(np.diff(tree.points[run], axis=0), axis=1)))
            if mean > SAC_WIDTH * float(np.median(tree.radius[tree.branches[up]])) and length < SAC_LENGTH * mean:
                removed.append({"length_mm": length, "mean_radius_mm": mean, "tip_mm": tip.tolist()})
                tree = _without_branch(tree, b)
                break
        else:
            return tree, removed


def _fit_sphere(points: np.ndarray) -> tuple[np.ndarray, float, float]:
    """(centre, radius, RMS residual) of the least-squares sphere |p - c|^2 = r^2 (algebraic fit)."""
    a = np.hstack([2 * points, np.ones((len(points), 1))])
    b = np.sum(points ** 2, axis=1)
    solution = np.linalg.lstsq(a, b, rcond=None)[0]
    centre = solution[:3]
    radius = float(np.sqrt(max(solution[3] + centre @ centre, 0.0)))
    residual = float(np.sqrt(np.mean((np.linalg.norm(points - centre, axis=1) - radius) ** 2)))
    return centre, radius, residual


def find_sacs(tree: CenterlineTree, points, open_ends=(), blur_mm: float | None = None) -> tuple[CenterlineTree, dict]:
    """The tree without its sac branches and the report of the sacs on the wall ``points`` (n, 3)
    mm (see the module documentation). ``open_ends``: the centres (k, 3) mm of the open ends joined
    to the tree (a branch ending there is a vessel, never a sac branch). ``blur_mm``: an image's
    blur, when the points are magnitude peaks: a blurred sphere's peak lies blur^2 / R inside its
    wall, which the sac's radius gets back."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    if not isinstance(tree, CenterlineTree):
        raise InputError(f"tree must be a meshloom.centerline.CenterlineTree, got {type(tree).__name__}")
    wall = np.asarray(points, dtype=np.float64)
    if wall.ndim != 2 or wall.shape[1] != 3:
        raise InputError(f"points must be (n, 3) mm, got shape {wall.shape}")
    tree, removed = _sac_branches(tree, np.asarray(open_ends, dtype=np.float64).reshape(-1, 3))
    report = {"sacs": [], "sac_branches_removed": removed, "unexplained_points": 0}
    if len(wall) < MIN_POINTS:
        return tree, report
    distance, nearest = cKDTree(tree.points).query(wall)
    far = np.flatnonzero(distance > FAR * tree.radius[nearest])
    if len(far) < MIN_POINTS:
        report["unexplained_points"] = int(len(far))
        return tree, report
    spacing = float(np.median(cKDTree(wall).query(wall, k=2)[0][:, 1]))
    pairs = cKDTree(wall[far]).query_pairs(GROUP_SPACINGS * spacing, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(far), len(far)))
    count, label = connected_components(graph, directed=False)
    owner = np.concatenate([np.full(len(run), b) for b, run in enumerate(tree.branches)])
    at = np.concatenate(tree.branches)
    branch_of = dict(zip(at.tolist(), owner.tolist()))
    joints = np.array([tree.points[bp.point] for bp in tree.branch_points]).reshape(-1, 3)
    for group in range(count):
        members = far[label == group]
        if len(members) < MIN_POINTS:
            report["unexplained_points"] += int(len(members))
            continue
        centre, radius, residual = _fit_sphere(wall[members])
        local = float(np.median(tree.radius[nearest[members]]))
        if residual > SPHERE_RMS * radius or radius < local:
            report["unexplained_points"] += int(len(members))
            continue
        if blur_mm:
            radius += blur_mm ** 2 / radius
        sac = {"centre_mm": centre.tolist(), "radius_mm": radius, "fit_rms_mm": residual,
               "depth_mm": float(np.max(distance[members] - tree.radius[nearest[members]])),
               "points": int(len(members)), "vessel_radius_mm": local,
               "branch": int(branch_of[int(np.bincount(nearest[members]).argmax())]),
               "branch_point_mm": None, "distance_to_branch_point_mm": None,
               "from_branch": any(np.linalg.norm(np.asarray(r["tip_mm"]) - centre) < radius for r in removed)}
        if len(joints):
            gap = np.linalg.norm(joints - centre, axis=1)
            sac.update(branch_point_mm=joints[np.argmin(gap)].tolist(), distance_to_branch_point_mm=float(gap.min()))
        report["sacs"].append(sac)
    return tree, report
