"""Vascular phantoms: volume images of tube trees whose exact geometry is known.

A phantom is a union of *round cones* (tapered capsules: the convex hull of two spheres) along
centerline polylines, one polyline per branch. It is rendered as a scanner would see it:

1. partial volume: each voxel's intensity is the fraction of its box inside the vessels, from
   ``supersample``^3 samples per boundary voxel (only voxels within half a voxel diagonal of the
   surface are sampled; the others are 0 or 1 exactly, since the distance tells);
2. background clutter: smooth Gaussian blobs up to ``clutter`` x the contrast, combined with the
   vessels by max, so they never reach the vessel intensity;
3. scanner blur: a Gaussian point-spread function of standard deviation ``blur`` mm;
4. noise: white Gaussian, standard deviation ``noise`` x (vessel - background).

Kinds: ``tree`` (tapered, curved, bifurcating tubes over several generations; Murray's law radii and
branching angles; branches keep clear of each other, so the truth is genus 0), ``tube`` (one curved
tube of constant radius: analytic volume), ``torus`` (a real ring, genus 1) and ``kissing`` (two
branches of one trunk that cross 0.1 mm apart, a third of a 0.3 mm voxel: the loop that
loop removal must cut).

The geometry is in physical mm with the identity direction; the volume's box runs from ``origin``
over ``shape * spacing``. Same seed, same phantom: the geometry, the clutter and the noise draw from
separate streams of one seed, so changing the noise level leaves the vessels and blobs unchanged.
"""
from __future__ import annotations

import json
import math
import operator
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._arrays import integer_at_least, positive_number, real_array
from .._core import InputError
from ..files import atomic_write, read_bytes
from ..image.volume import Volume
from ..io.volumes import volume_format, write_volume
from .centerline_truth import nearest_round_cone, round_cone_distance

__all__ = ["PhantomTruth", "Phantom", "make_phantom", "render_phantom", "phantom_geometry", "write_truth",
           "read_truth", "truth_path", "KINDS"]

KINDS = ("tree", "tube", "torus", "kissing")
KISSING_GAP = 0.1  # mm between the two crossing branches' surfaces


@dataclass
class PhantomTruth:
    """The exact geometry of a phantom, in mm.

    ``points`` (n, 3) centerline points and ``radius`` (n,) the tube radius at each; ``branches``
    (nb, 2) int64 half-open point-index runs [start, stop); ``parent`` (nb,) the parent branch of
    each (-1 for a root): a child's first point is its parent's last point; ``closed`` (nb,) bool,
    True for a ring whose last point joins its first. The surface is the union of round cones
    between consecutive points of each branch.
    """

    points: np.ndarray
    radius: np.ndarray
    branches: np.ndarray
    parent: np.ndarray
    closed: np.ndarray
    kind: str = "tree"
    info: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.points = real_array(self.points, "truth points", ndim=2, last=(3,))
        self.radius = real_array(self.radius, "truth radius", ndim=1)
        if self.radius.shape[0] != self.points.shape[0] or np.any(self.radius <= 0):
            raise InputError("truth radius needs one positive value per centerline point")
        self.branches = np.asarray(self.branches, dtype=np.int64).reshape(-1, 2)
        self.parent = np.asarray(self.parent, dtype=np.int64).reshape(-1)
        self.closed = np.asarray(self.closed, dtype=bool).reshape(-1)
        nb = len(self.branches)
        if len(self.parent) != nb or len(self.closed) != nb or nb == 0:
            raise InputError("truth branches, parent and closed need one entry per branch")
        if np.any(self.branches[:, 1] - self.branches[:, 0] < 2) or self.branches.min() < 0 \
                or self.branches.max() > len(self.points):
            raise InputError("every truth branch needs a run of at least 2 points inside the point array")
        for n, p in enumerate(self.parent):
            if p < -1 or p >= nb or p == n:
                raise InputError(f"truth branch {n} has parent {p}: -1 for a root, else another branch")
            if p >= 0 and not np.array_equal(self.points[self.branches[n, 0]], self.points[self.branches[p, 1] - 1]):
                raise InputError(f"truth branch {n} does not start at the last point of its parent branch {p}")
        a, b, ra, rb, _ = self.segments()
        if np.any(np.linalg.norm(b - a, axis=1) <= np.abs(ra - rb)):
            raise InputError("a truth segment is shorter than its change of radius (one sphere inside the other)")

    def segments(self, branches=None):
        """(a, b, ra, rb, branch) of every round cone, optionally of the listed branches only."""
        idx, owner = [], []
        for n, (start, stop) in enumerate(self.branches):
            if branches is not None and n not in branches:
                continue
            run = np.arange(start, stop)
            pairs = np.stack([run[:-1], run[1:]], axis=1)
            if self.closed[n]:
                pairs = np.vstack([pairs, [[stop - 1, start]]])
            idx.append(pairs)
            owner.append(np.full(len(pairs), n))
        idx = np.vstack(idx)
        return (self.points[idx[:, 0]], self.points[idx[:, 1]], self.radius[idx[:, 0]], self.radius[idx[:, 1]],
                np.concatenate(owner))

    def signed_distance(self, points, branches=None) -> np.ndarray:
        """Signed distance (n,) mm from ``points`` (n, 3) to the vessel surface, negative inside:
        the minimum over the round cones (of ``branches`` only, if given). Exact outside and on the
        surface; inside, near a junction, the depth may be underestimated (the minimum of the
        parts' distances), never its sign."""
        p = real_array(points, "points", last=(3,))
        flat = p.reshape(-1, 3)
        a, b, ra, rb, _ = self.segments(branches)
        out, _ = nearest_round_cone(flat, a, b, ra, rb)
        return out.reshape(p.shape[:-1])

    def cycles(self) -> int:
        """Independent loops of the centerline graph (edges - vertices + components): the genus of
        the vessel surface when the tubes meet only at their junctions."""
        parent = list(range(len(self.points)))

        def find(v):
            while parent[v] != v:
                parent[v] = parent[parent[v]]
                v = parent[v]
            return v

        loops = 0
        pairs = []
        for n, (start, stop) in enumerate(self.branches):
            pairs += [(v, v + 1) for v in range(start, stop - 1)]
            if self.closed[n]:
                pairs.append((stop - 1, start))
            if self.parent[n] >= 0:
                pairs.append((int(self.branches[self.parent[n], 1]) - 1, int(start)))
        for u, v in pairs:
            ru, rv = find(u), find(v)
            if ru == rv:
                loops += 1
            else:
                parent[ru] = rv
        return loops

    @property
    def seed_point(self) -> np.ndarray:
        """The first centerline point of the first root branch (the 'ostium'), mm."""
        return self.points[self.branches[int(np.flatnonzero(self.parent < 0)[0]), 0]].copy()

    def write(self, path) -> Path:
        return write_truth(path, self)

    def __repr__(self) -> str:
        return (f"PhantomTruth(kind={self.kind!r}, {len(self.branches)} branch(es), {len(self.points)} points, "
                f"radius {self.radius.min():.3g}-{self.radius.max():.3g} mm)")


def write_truth(path, truth: PhantomTruth) -> Path:
    """Write the truth as JSON (points, radius, branches, parent, closed, kind, info)."""
    doc = {"format": "meshloom-phantom-truth", "version": 1, "kind": truth.kind, "units": "mm",
           "points": truth.points.tolist(), "radius": truth.radius.tolist(), "branches": truth.branches.tolist(),
           "parent": truth.parent.tolist(), "closed": truth.closed.tolist(), "info": truth.info}
    with atomic_write(path, binary=False) as fh:
        json.dump(doc, fh)
        fh.write("\n")
    return Path(path)


def read_truth(path) -> PhantomTruth:
    try:
        doc = json.loads(read_bytes(path, "phantom truth"))
    except ValueError as exc:
        raise InputError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(doc, dict) or doc.get("format") != "meshloom-phantom-truth":
        raise InputError(f"{path}: not a meshloom phantom truth file")
    try:
        return PhantomTruth(np.array(doc["points"], dtype=np.float64), np.array(doc["radius"], dtype=np.float64),
                            doc["branches"], doc["parent"], doc["closed"], doc.get("kind", "tree"), doc.get("info", {}))
    except (KeyError, TypeError, ValueError) as exc:
        if isinstance(exc, InputError):
            raise InputError(f"{path}: {exc}") from None
        raise InputError(f"{path}: incomplete phantom truth ({exc})") from None


# ------------------------------------------------------------------------------------- geometry

class _Builder:
    """Collects branches as centerline runs."""

    def __init__(self):
        self.points, self.radius, self.branches, self.parent, self.closed = [], [], [], [], []

    def add(self, points, radius, parent=-1, closed=False) -> int:
        start = sum(len(p) for p in self.points)
        self.points.append(np.asarray(points, dtype=np.float64))
        self.radius.append(np.broadcast_to(np.asarray(radius, dtype=np.float64), (len(points),)).copy())
        self.branches.append((start, start + len(points)))
        self.parent.append(parent)
        self.closed.append(closed)
        return len(self.branches) - 1

    def truth(self, kind, info) -> PhantomTruth:
        return PhantomTruth(np.vstack(self.points), np.concatenate(self.radius), self.branches, self.parent,
                            self.closed, kind, info)


def _unit(v):
    return v / np.linalg.norm(v)


def _perpendicular(d, rng):
    v = rng.standard_normal(3)
    v -= d * (v @ d)
    return _unit(v)


def _rotate(v, axis, angle):
    """Rodrigues: ``v`` turned by ``angle`` about unit ``axis``."""
    return (v * math.cos(angle) + np.cross(axis, v) * math.sin(angle)
            + axis * (axis @ v) * (1 - math.cos(angle)))


def _tree(lo, hi, rng, generations: int, root_radius: float, voxel: float, min_radius: float):
    extent = hi - lo
    length0 = 0.32 * extent.min()
    clearance = 3.0 * voxel  # unrelated vessels stay this far apart, so that blur cannot join them
    built = _Builder()
    segs = {"a": [], "b": [], "ra": [], "rb": [], "owner": []}
    down = np.array([0, 0, -1.0])
    start = np.array([lo[0] + extent[0] * rng.uniform(0.4, 0.6), lo[1] + extent[1] * rng.uniform(0.4, 0.6),
                      hi[2] - root_radius - 3 * voxel])
    queue = [(start, _unit(down + 0.2 * _perpendicular(down, rng)), root_radius, 0, -1)]
    while queue:
        p, d, r, gen, parent = queue.pop(0)
        length = length0 * 0.78 ** gen * rng.uniform(0.8, 1.2)
        r_end = r * rng.uniform(0.75, 0.9)
        ds = max(0.7 * r_end, voxel)
        steps = max(3, int(round(length / ds)))
        pts, rad = [p], [r]
        turn = _perpendicular(d, rng)
        near = 4 * (built.radius[parent][-1] if parent >= 0 else r)
        others = None
        if segs["a"]:
            a, b, ra, rb = (np.array(segs[key]) for key in ("a", "b", "ra", "rb"))
            owner = np.array(segs["owner"])
            # at the junction a child overlaps its parent and its sibling: skip them there
            related = (owner == parent) | (np.array(built.parent)[owner] == parent)
            others = (a, b, ra, rb, related)
        complete = True
        for n in range(1, steps + 1):
            r_n = r + (r_end - r) * n / steps
            s = n * ds
            for attempt in range(10):
                # smooth random curvature, bounded so that the tube never folds on itself
                turn = _unit(turn + 0.6 * _perpendicular(d, rng) * (1 + attempt))
                turn = _unit(turn - d * (turn @ d))
                angle = min(ds / (3 * r_n), 0.35) * rng.uniform(0.2, 1.0) * (1 + attempt)
                new_d = _unit(_rotate(d, _unit(np.cross(d, turn)), angle))
                q = pts[-1] + ds * new_d
                margin = r_n + 3 * voxel
                push = (q - lo < margin + 2 * ds).astype(float) - (hi - q < margin + 2 * ds)
                if np.any(push):  # steer away from the box walls
                    new_d = _unit(new_d + 0.5 * push)
                    q = pts[-1] + ds * new_d
                if np.any(q - lo < margin) or np.any(hi - q < margin):
                    continue
                if others is not None:
                    a, b, ra, rb, related = others
                    dist = round_cone_distance(q, a, b, ra, rb)
                    if np.any((dist < r_n + clearance) & ~(related & (s < near))):
                        continue
                back = len(pts) - int(math.ceil(5 * r / ds)) - 1  # own segments far enough back
                if back > 0:
                    own = np.array(pts[:back + 1])
                    radii = np.array(rad[:back + 1])
                    if np.any(round_cone_distance(q, own[:-1], own[1:], radii[:-1], radii[1:]) < r_n + clearance):
                        continue
                break
            else:
                complete = False
                break
            d = new_d
            pts.append(q)
            rad.append(r_n)
        if len(pts) < 3:
            continue
        me = built.add(np.array(pts), np.array(rad), parent)
        for n in range(len(pts) - 1):
            for key, value in (("a", pts[n]), ("b", pts[n + 1]), ("ra", rad[n]), ("rb", rad[n + 1]), ("owner", me)):
                segs[key].append(value)
        if not complete or gen + 1 >= generations:
            continue
        # Murray's law r0^3 = r1^3 + r2^3, and the branching angles that minimise the work (Murray 1926)
        alpha = rng.uniform(0.55, 1.0)
        r0 = rad[-1]
        r1 = r0 / (1 + alpha ** 3) ** (1 / 3)
        r2 = alpha * r1
        if r2 < min_radius:
            continue
        c1 = np.clip((r0 ** 4 + r1 ** 4 - r2 ** 4) / (2 * r0 ** 2 * r1 ** 2), -1, 1)
        c2 = np.clip((r0 ** 4 + r2 ** 4 - r1 ** 4) / (2 * r0 ** 2 * r2 ** 2), -1, 1)
        axis = _unit(np.cross(d, _perpendicular(d, rng)))  # a random branching plane
        queue.append((pts[-1], _unit(_rotate(d, axis, math.acos(c1))), r1, gen + 1, me))
        queue.append((pts[-1], _unit(_rotate(d, axis, -math.acos(c2))), r2, gen + 1, me))
    return built.truth("tree", {"generations": generations, "root_radius_mm": root_radius})


def _tube(lo, hi, radius: float):
    centre, extent = (lo + hi) / 2, hi - lo
    bend = 0.3 * min(extent[0], extent[2])  # radius of curvature of the arc, in the x-z plane
    arc = 2 * math.pi / 3
    t = np.linspace(-arc / 2, arc / 2, 121)
    points = centre + np.stack([bend * np.sin(t), np.zeros_like(t), bend * (np.cos(t) - 1) + bend / 2], axis=1)
    built = _Builder()
    built.add(points, radius)
    # tube formula (the swept ball's volume): pi r^2 L + 4/3 pi r^3, exact for a bend radius > r
    length = bend * arc
    volume = math.pi * radius ** 2 * length + 4 / 3 * math.pi * radius ** 3
    chord = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
    return built.truth("tube", {"radius_mm": radius, "bend_radius_mm": bend, "length_mm": length,
                                "volume_mm3": volume, "polyline_volume_mm3":
                                math.pi * radius ** 2 * chord + 4 / 3 * math.pi * radius ** 3})


def _torus(lo, hi, minor: float):
    centre, extent = (lo + hi) / 2, hi - lo
    major = 0.3 * extent.min()
    t = np.linspace(0, 2 * math.pi, 160, endpoint=False)
    tilt = math.radians(20)  # a tilted ring: not aligned with the voxel grid
    ring = np.stack([major * np.cos(t), major * np.sin(t) * math.cos(tilt), major * np.sin(t) * math.sin(tilt)], axis=1)
    built = _Builder()
    built.add(centre + ring, minor, closed=True)
    return built.truth("torus", {"major_radius_mm": major, "minor_radius_mm": minor,
                                 "volume_mm3": 2 * math.pi ** 2 * major * minor ** 2})


def _bezier(p0, p1, p2, p3, n):
    t = np.linspace(0, 1, n)[:, None]
    return (1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t ** 2 * p2 + t ** 3 * p3


def _kissing(lo, hi, gap: float):
    """A trunk that splits into A and B; A runs along +x, B along +y one tube-diameter-plus-gap
    above it, so that they cross ``gap`` mm apart (straight, constant-radius where they cross)."""
    c, size = (lo + hi) / 2, (hi - lo).min()
    r0, r = 0.05 * size, 0.04 * size
    junction = c + np.array([0, 0, 0.12 * size])
    built = _Builder()
    trunk = np.linspace(c + np.array([0, 0, 0.38 * size]), junction, 12)
    root = built.add(trunk, np.linspace(r0, r, 12))
    z_cross = c[2] - 0.15 * size
    offset = 2 * r + gap  # distance between the two (perpendicular) axes where they cross
    for axis, z in ((0, z_cross), (1, z_cross + offset)):
        e = np.zeros(3)
        e[axis] = 1.0
        approach = c + np.array([0, 0, z - c[2]]) - 0.28 * size * e
        curve = _bezier(junction, junction + 0.12 * size * _unit(-0.5 * e + np.array([0, 0, -1.0])),
                        approach - 0.15 * size * e, approach, 28)
        straight = approach + np.linspace(0, 0.6 * size, 31)[1:, None] * e  # passes the crossing at a vertex
        built.add(np.vstack([curve, straight]), r, parent=root)
    return built.truth("kissing", {"gap_mm": gap, "radius_mm": r, "crossing_mm": (c + [0, 0, z_cross - c[2]]).tolist(),
                                   "branches_that_cross": [1, 2]})


def phantom_geometry(kind: str = "tree", shape=(256, 256, 160), spacing=(0.3, 0.3, 0.4), origin=(0.0, 0.0, 0.0),
                     seed: int = 0, generations: int = 5, radius: float | None = None) -> PhantomTruth:
    """The exact geometry of a phantom fitting the box of ``shape`` (nx, ny, nz) voxels of ``spacing``
    (sx, sy, sz) mm from ``origin``. ``radius`` (mm): the root radius of a tree, the tube's, the
    torus' minor radius (default: a fraction of the box); ``generations``: tree depth."""
    if kind not in KINDS:
        raise InputError(f"unknown phantom kind {kind!r} (one of {', '.join(KINDS)})")
    shape, spacing, origin = _box(shape, spacing, origin)
    lo = origin
    hi = origin + (np.array(shape) - 1) * spacing
    size = (hi - lo).min()
    voxel = float(np.max(spacing))
    if radius is not None:
        radius = positive_number(radius, "radius")
    generations = integer_at_least(generations, "generations", 1)
    if size < 12 * voxel:
        raise InputError(f"the box ({' x '.join(f'{e:.3g}' for e in hi - lo)} mm) is too small for a phantom: "
                         f"it needs at least 12 voxels ({12 * voxel:.3g} mm) along every axis")
    rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[0])
    if kind == "tree":
        truth = _tree(lo, hi, rng, generations, radius or 0.04 * size, voxel, 0.75 * float(np.min(spacing)))
    elif kind == "tube":
        truth = _tube(lo, hi, radius or 0.06 * size)
    elif kind == "torus":
        truth = _torus(lo, hi, radius or 0.07 * size)
    else:
        truth = _kissing(lo, hi, KISSING_GAP)
    truth.info.update({"seed": int(seed), "shape": list(shape), "spacing": spacing.tolist(), "origin": origin.tolist()})
    return truth


def _box(shape, spacing, origin):
    try:
        shape = tuple(operator.index(n) for n in shape)
    except TypeError:
        raise InputError(f"shape must be three voxel counts (nx, ny, nz), got {shape!r}") from None
    if len(shape) != 3 or min(shape) < 1:
        raise InputError(f"shape must be three positive voxel counts (nx, ny, nz), got {shape!r}")
    spacing = real_array(spacing, "spacing").reshape(-1)
    if spacing.size != 3 or np.any(spacing <= 0):
        raise InputError(f"spacing must be three positive lengths (sx, sy, sz) in mm, got {spacing.tolist()}")
    origin = real_array(origin, "origin").reshape(-1)
    if origin.size != 3:
        raise InputError(f"origin must be three numbers, got {origin.tolist()}")
    return shape, spacing, origin


# ------------------------------------------------------------------------------------ rendering

_SLAB_VOXELS = 4_000_000  # voxels per slab of the distance pass: ~16 MB of float32


def render_phantom(truth: PhantomTruth, shape=(256, 256, 160), spacing=(0.3, 0.3, 0.4), origin=(0.0, 0.0, 0.0), *,
                   supersample: int = 3, blur: float = 0.3, noise: float = 0.05, clutter: float = 0.3,
                   background: float = 0.0, vessel: float = 1.0, seed: int = 0) -> Volume:
    """The image of ``truth``: float32 volume of ``shape`` (nx, ny, nz) voxels (data[k, j, i]).

    ``supersample``: samples per axis in each boundary voxel; ``blur``: PSF standard deviation in mm
    (0: none); ``noise``: noise standard deviation as a fraction of ``vessel - background``;
    ``clutter``: the brightest background blob as a fraction of the contrast (0: none)."""
    shape, spacing, origin = _box(shape, spacing, origin)
    supersample = integer_at_least(supersample, "supersample", 1)
    for value, name in ((blur, "blur"), (noise, "noise"), (clutter, "clutter")):
        if not (math.isfinite(value) and value >= 0):
            raise InputError(f"{name} must be a finite number >= 0, got {value!r}")
    if clutter >= 1:
        raise InputError(f"clutter must stay below the vessel intensity (< 1), got {clutter}")
    nx, ny, nz = shape
    image = np.zeros((nz, ny, nx), dtype=np.float32)
    _coverage(truth, image, spacing, origin, supersample)
    streams = np.random.SeedSequence(seed).spawn(3)
    if clutter > 0:
        _clutter(image, spacing, origin, clutter, np.random.default_rng(streams[1]))
    contrast = float(vessel) - float(background)
    image *= contrast
    image += background
    if blur > 0:
        for axis, s in enumerate(spacing[::-1]):
            _blur_axis(image, blur / s, axis)
    if noise > 0:
        rng = np.random.default_rng(streams[2])
        step = max(1, _SLAB_VOXELS // (nx * ny))
        for k in range(0, nz, step):
            block = image[k:k + step]
            block += rng.standard_normal(block.shape, dtype=np.float32) * np.float32(noise * abs(contrast))
    return Volume(image, tuple(spacing), origin)


def _coverage(truth: PhantomTruth, image: np.ndarray, spacing, origin, n: int) -> None:
    """Fill ``image`` with the fraction of each voxel inside the vessels, slab by slab along k,
    evaluating each round cone only in its bounding box (the narrow band)."""
    nz, ny, nx = image.shape
    a, b, ra, rb, _ = truth.segments()
    half = 0.5 * float(np.linalg.norm(spacing))  # a voxel box lies within this of its centre
    h = float(np.prod(spacing)) ** (1 / 3) / n  # sub-sample size: the width of its smooth step
    band = half + h
    lo = np.minimum(a - ra[:, None], b - rb[:, None]) - band
    hi = np.maximum(a + ra[:, None], b + rb[:, None]) + band
    lo_i = np.maximum(np.floor((lo - origin) / spacing).astype(np.int64), 0)
    hi_i = np.minimum(np.ceil((hi - origin) / spacing).astype(np.int64) + 1, [nx, ny, nz])
    keep = np.all(hi_i > lo_i, axis=1)
    offsets = (np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), axis=-1).reshape(-1, 3) + 0.5) / n - 0.5
    offsets = offsets * spacing  # (n^3, 3) mm, x y z
    step = max(1, _SLAB_VOXELS // (nx * ny))
    for k0 in range(0, nz, step):
        k1 = min(nz, k0 + step)
        active = np.flatnonzero(keep & (lo_i[:, 2] < k1) & (hi_i[:, 2] > k0))
        if len(active) == 0:
            continue
        sdf = np.full((k1 - k0, ny, nx), np.inf, dtype=np.float32)
        boxes = []
        for s in active:
            (i0, j0, kk0), (i1, j1, kk1) = lo_i[s], hi_i[s]
            kk0, kk1 = max(kk0, k0), min(kk1, k1)
            p = _grid_points(origin, spacing, i0, i1, j0, j1, kk0, kk1)
            d = round_cone_distance(p, a[s], b[s], ra[s], rb[s]).astype(np.float32)
            view = sdf[kk0 - k0:kk1 - k0, j0:j1, i0:i1]
            np.minimum(view, d, out=view)
            boxes.append((s, i0, i1, j0, j1, kk0, kk1))
        slab = image[k0:k1]
        slab[...] = sdf < 0
        partial = np.abs(sdf) < half
        count = int(np.count_nonzero(partial))
        if count == 0:
            continue
        index = np.full(sdf.shape, -1, dtype=np.int64)
        index[partial] = np.arange(count)
        sub = np.full((count, len(offsets)), np.inf, dtype=np.float32)
        for s, i0, i1, j0, j1, kk0, kk1 in boxes:
            ids = index[kk0 - k0:kk1 - k0, j0:j1, i0:i1]
            where = np.nonzero(ids >= 0)
            if len(where[0]) == 0:
                continue
            ijk = np.stack([where[2] + i0, where[1] + j0, where[0] + kk0], axis=1)
            centres = origin + ijk * spacing
            p = centres[:, None, :] + offsets[None]
            d = round_cone_distance(p, a[s], b[s], ra[s], rb[s]).astype(np.float32)
            rows = ids[where]
            np.minimum(sub[rows], d, out=d)
            sub[rows] = d
        # each sub-sample covers its own small box: a linear step of width h across the surface
        slab[partial] = np.clip(0.5 - sub / h, 0.0, 1.0).mean(axis=1)


def _grid_points(origin, spacing, i0, i1, j0, j1, k0, k1) -> np.ndarray:
    """Voxel centres (nk, nj, ni, 3) mm of the index box [i0, i1) x [j0, j1) x [k0, k1)."""
    x = origin[0] + np.arange(i0, i1) * spacing[0]
    y = origin[1] + np.arange(j0, j1) * spacing[1]
    z = origin[2] + np.arange(k0, k1) * spacing[2]
    p = np.empty((k1 - k0, j1 - j0, i1 - i0, 3))
    p[..., 0] = x[None, None, :]
    p[..., 1] = y[None, :, None]
    p[..., 2] = z[:, None, None]
    return p


def _blur_axis(image: np.ndarray, sigma: float, axis: int) -> None:
    """Gaussian blur of ``sigma`` voxels along one axis, in place, slab by slab across another
    axis so that the temporaries stay small; edges repeat the last voxel (as a scanner's field
    of view continues)."""
    radius = int(math.ceil(3 * sigma))
    if radius == 0:
        return
    weights = np.exp(-0.5 * (np.arange(-radius, radius + 1) / sigma) ** 2)
    weights = (weights / weights.sum()).astype(np.float32)
    across = 1 if axis == 0 else 0
    n = image.shape[axis]
    step = max(1, _SLAB_VOXELS // (image.size // image.shape[across]))
    for start in range(0, image.shape[across], step):
        index = [slice(None)] * 3
        index[across] = slice(start, start + step)
        slab = image[tuple(index)]
        pad = [(0, 0)] * 3
        pad[axis] = (radius, radius)
        padded = np.pad(slab, pad, mode="edge")
        tmp = np.empty_like(slab)
        for t, w in enumerate(weights):
            window = [slice(None)] * 3
            window[axis] = slice(t, t + n)
            if t == 0:
                np.multiply(padded[tuple(window)], w, out=slab)
            else:
                np.multiply(padded[tuple(window)], w, out=tmp)
                slab += tmp


def _clutter(image: np.ndarray, spacing, origin, level: float, rng) -> None:
    """Smooth blobs (Gaussians of 1.5-4 mm) of up to ``level`` of the contrast, max-combined."""
    nz, ny, nx = image.shape
    extent = np.array([nx, ny, nz]) * spacing
    count = max(1, int(np.prod(extent) / 20.0 ** 3 * 2))
    for _ in range(count):
        centre = origin + rng.uniform(0, 1, 3) * extent
        sigma = rng.uniform(1.5, 4.0)
        amp = level * rng.uniform(0.3, 1.0)
        lo = np.maximum(np.floor((centre - 3 * sigma - origin) / spacing).astype(int), 0)
        hi = np.minimum(np.ceil((centre + 3 * sigma - origin) / spacing).astype(int) + 1, [nx, ny, nz])
        if np.any(hi <= lo):
            continue
        x = ((origin[0] + np.arange(lo[0], hi[0]) * spacing[0] - centre[0]) ** 2)[None, None, :]
        y = ((origin[1] + np.arange(lo[1], hi[1]) * spacing[1] - centre[1]) ** 2)[None, :, None]
        z = ((origin[2] + np.arange(lo[2], hi[2]) * spacing[2] - centre[2]) ** 2)[:, None, None]
        blob = (amp * np.exp(-(x + y + z) / (2 * sigma ** 2))).astype(np.float32)
        view = image[lo[2]:hi[2], lo[1]:hi[1], lo[0]:hi[0]]
        np.maximum(view, blob, out=view)


# -------------------------------------------------------------------------------------- phantom

@dataclass
class Phantom:
    """A rendered phantom: the image and its exact geometry."""

    volume: Volume
    truth: PhantomTruth

    def write(self, path) -> tuple[Path, Path]:
        """Write the image (any write_volume format) and the truth beside it as
        ``<name>.truth.json``; returns both paths."""
        image = write_volume(path, self.volume)
        return image, write_truth(truth_path(image), self.truth)


def truth_path(image_path) -> Path:
    """``phantom.nii.gz`` -> ``phantom.truth.json`` (the file beside an image holding its truth)."""
    image_path = Path(image_path)
    ext = volume_format(image_path)
    return image_path.with_name(image_path.name[: -len(ext)] + ".truth.json")


def make_phantom(kind: str = "tree", shape=(256, 256, 160), spacing=(0.3, 0.3, 0.4), origin=(0.0, 0.0, 0.0), *,
                 seed: int = 0, noise: float = 0.05, blur: float = 0.3, clutter: float = 0.3, supersample: int = 3,
                 generations: int = 5, radius: float | None = None, background: float = 0.0,
                 vessel: float = 1.0) -> Phantom:
    """A phantom of ``kind`` (see KINDS) in ``shape`` (nx, ny, nz) voxels of ``spacing`` (sx, sy, sz)
    mm: its geometry (phantom_geometry) rendered with partial volume, clutter, blur and noise
    (render_phantom). ``truth.info["seconds"]`` records the time taken."""
    started = time.perf_counter()
    truth = phantom_geometry(kind, shape, spacing, origin, seed=seed, generations=generations, radius=radius)
    volume = render_phantom(truth, shape, spacing, origin, supersample=supersample, blur=blur, noise=noise,
                            clutter=clutter, background=background, vessel=vessel, seed=seed)
    truth.info.update({"noise": noise, "blur_mm": blur, "clutter": clutter, "supersample": supersample,
                       "background": background, "vessel": vessel, "seconds": time.perf_counter() - started})
    return Phantom(volume, truth)
