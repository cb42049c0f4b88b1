"""Round cones, the parts of a phantom's vessels: the exact signed distance to one and the nearest
of many, pruned. Home of the truth measures for centerlines (issue 15) next."""
from __future__ import annotations

import numpy as np

__all__ = ["nearest_round_cone", "round_cone_distance"]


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
