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

Kinds (``radius``, the root vessel's radius in mm, and the parameters in PARAMETERS, lengths in mm
and angles in degrees; every default fits the box, and a value that does not raises InputError):

- ``tree``: tapered, curved, bifurcating tubes over ``generations``; Murray's law radii and
  branching angles; branches keep clear of each other, so the truth is genus 0. ``diameters``
  (smallest, largest) in voxels of the coarsest spacing, e.g. (2, 12): the root starts at the
  largest and no vessel narrows below the smallest (the smallest come within a few percent of it).
- ``tube``: one tube of constant radius along an arc of ``arc`` degrees (120; 0: straight) in the
  x-z plane: analytic volume.
- ``torus``: a real ring, genus 1. ``kissing``: two branches of one trunk that cross 0.1 mm apart,
  a third of a 0.3 mm voxel: the loop that loop removal must cut.
- ``y``: a parent splitting into two straight daughters ``angle`` degrees apart (60, in (0, 180));
  radii by Murray's law r0^3 = r1^3 + r2^3 with r2 = ``asymmetry`` x r1 (1, in (0, 1]) or the
  daughters' ``radii`` (r1, r2) given; the daughters share the angle so that r1^2 sin b1 = r2^2 sin b2
  (the wider turns less from the parent; equal daughters split it evenly).
- ``trifurcation``: three daughters (Murray: r0 / 3^(1/3) each, or ``radii`` given) spread evenly
  around the parent's direction, ``angle`` degrees apart pairwise (60, in (0, 120]).
- ``tapered``: a tube whose radius falls linearly with arc length from ``radius`` to
  ``radius_end`` (half of it; larger is a negative taper: InputError), straight or bent along a
  circular arc of ``bend`` degrees (0, in [0, 180]); straight, its volume is analytic.
- ``aneurysm``: a ``y`` (``angle`` 120 here) with a saccular aneurysm on its apex: a spheroid of
  equatorial radius ``sac_radius`` (1.5 x the parent's) and ``sac_elongation`` x that along its axis
  (1: a sphere), the axis along the daughters' bisector, its centre ``sac_offset`` x its half-length
  (0.8, in [0, 1)) beyond the apex (where the bisector leaves the vessels), so that the neck is
  narrower than the sac. It keeps off the vessels' axes (else InputError); ``truth.sacs`` holds
  it and ``truth.info["aneurysm"]`` its centre, radius, half-length, volume, apex and clearance.

The junction kinds and the tapered tube are turned ``tilt`` degrees (20) about x and then z from
their upright pose (parent along -z, branching in the x-z plane), so that no branch lies along the
grid, and their branches are as long as the box allows (at least 6 radii).

The truth measures for centerlines (meshloom.examples.centerline_truth): ``truth.centerline_tree()``,
``truth.axis_distance(points)`` and ``truth.branch_points()``.

The geometry is in physical mm with the identity direction; the volume's box runs from ``origin``
over ``shape * spacing``. Same seed, same phantom: the geometry, the clutter and the noise draw from
separate streams of one seed, so changing the noise level leaves the vessels and blobs unchanged
(only the tree's geometry is random; the other kinds' follows from their parameters and the box).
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
from ..centerline.tree import CenterlineTree
from ..files import atomic_write, read_bytes
from ..image.volume import Volume
from ..io.volumes import volume_format, write_volume
from . import centerline_truth
from .centerline_truth import nearest_round_cone, round_cone_distance

__all__ = ["PhantomTruth", "Phantom", "Sac", "make_phantom", "render_phantom", "phantom_geometry", "write_truth",
           "read_truth", "truth_path", "KINDS", "PARAMETERS"]

KINDS = ("tree", "tube", "torus", "kissing", "y", "trifurcation", "tapered", "aneurysm")
KISSING_GAP = 0.1  # mm between the two crossing branches' surfaces


# ---------------------------------------------------------------------------------- aneurysm sacs

def _ellipse_distance(y0, y1, e0: float, e1: float) -> np.ndarray:
    """Unsigned distance from points (y0, y1), both >= 0, to the ellipse (x0/e0)^2 + (x1/e1)^2 = 1
    with e0 > e1 > 0: Eberly's robust bisection ("Distance from a point to an ellipse, an
    ellipsoid, or a hyperellipsoid"), vectorised; exact to rounding."""
    y0, y1 = np.broadcast_arrays(np.asarray(y0, dtype=np.float64), np.asarray(y1, dtype=np.float64))
    out = np.empty(y0.shape)
    on_major = y1 <= 1e-12 * e1  # on the major axis: the nearest point is off it when inside near it
    x = e0 * y0 / (e0 * e0 - e1 * e1)
    off = on_major & (x < 1)
    out[off] = np.hypot(e0 * x[off] - y0[off], e1 * np.sqrt(1 - x[off] ** 2))
    out[on_major & ~off] = np.abs(y0[on_major & ~off] - e0)
    on_minor = ~on_major & (y0 <= 1e-12 * e0)
    out[on_minor] = np.abs(y1[on_minor] - e1)
    rest = ~on_major & ~on_minor
    z0, z1 = y0[rest] / e0, y1[rest] / e1
    ratio = (e0 / e1) ** 2
    n0 = ratio * z0
    s0 = z1 - 1
    s1 = np.where(z0 ** 2 + z1 ** 2 < 1, 0.0, np.hypot(n0, z1) - 1)
    for _ in range(1100):  # halves [s0, s1] until it holds one double; ~60 steps in practice
        s = (s0 + s1) / 2
        if np.all((s == s0) | (s == s1)):
            break
        g = (n0 / (s + ratio)) ** 2 + (z1 / (s + 1)) ** 2 - 1
        s0 = np.where(g >= 0, s, s0)
        s1 = np.where(g <= 0, s, s1)
    out[rest] = np.hypot(ratio * y0[rest] / (s + ratio) - y0[rest], y1[rest] / (s + 1) - y1[rest])
    return out


@dataclass(frozen=True, eq=False)
class Sac:
    """An aneurysm sac: the spheroid of ``centre`` (3,) mm, unit ``axis`` (3,), equatorial ``radius``
    mm and polar semi-axis ``half_length`` mm along the axis (equal to ``radius``: a sphere). Part of
    the vessel surface (PhantomTruth.sacs), not of the axes."""

    centre: np.ndarray
    axis: np.ndarray
    radius: float
    half_length: float

    def __post_init__(self) -> None:
        centre = real_array(self.centre, "sac centre").reshape(-1)
        axis = real_array(self.axis, "sac axis").reshape(-1)
        if centre.size != 3 or axis.size != 3 or not np.linalg.norm(axis) > 0:
            raise InputError("a sac needs a centre of 3 numbers and a non-zero axis of 3 numbers")
        object.__setattr__(self, "centre", centre)
        object.__setattr__(self, "axis", axis / np.linalg.norm(axis))
        object.__setattr__(self, "radius", positive_number(self.radius, "sac radius"))
        object.__setattr__(self, "half_length", positive_number(self.half_length, "sac half_length"))

    @property
    def volume(self) -> float:
        """4/3 pi radius^2 half_length, mm^3."""
        return 4 / 3 * math.pi * self.radius ** 2 * self.half_length

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The axis-aligned box (lo, hi) mm around the spheroid, tight."""
        half = np.sqrt(self.half_length ** 2 * self.axis ** 2 + self.radius ** 2 * (1 - self.axis ** 2))
        return self.centre - half, self.centre + half

    def signed_distance(self, points) -> np.ndarray:
        """Exact signed distance (...) mm from ``points`` (..., 3) to the sac's surface, negative inside."""
        v = np.asarray(points, dtype=np.float64) - self.centre
        if self.half_length == self.radius:
            return np.linalg.norm(v, axis=-1) - self.radius
        t = v @ self.axis
        along, across = np.abs(t), np.linalg.norm(v - t[..., None] * self.axis, axis=-1)
        if self.half_length > self.radius:
            y0, y1, e0, e1 = along, across, self.half_length, self.radius
        else:
            y0, y1, e0, e1 = across, along, self.radius, self.half_length
        d = _ellipse_distance(y0, y1, e0, e1)
        return np.where((y0 / e0) ** 2 + (y1 / e1) ** 2 < 1, -d, d)

    def to_dict(self) -> dict:
        return {"centre": self.centre.tolist(), "axis": self.axis.tolist(), "radius": self.radius,
                "half_length": self.half_length}

    @classmethod
    def from_dict(cls, doc) -> "Sac":
        return cls(doc["centre"], doc["axis"], doc["radius"], doc["half_length"])


@dataclass
class PhantomTruth:
    """The exact geometry of a phantom, in mm.

    ``points`` (n, 3) centerline points and ``radius`` (n,) the tube radius at each; ``branches``
    (nb, 2) int64 half-open point-index runs [start, stop); ``parent`` (nb,) the parent branch of
    each (-1 for a root): a child's first point is its parent's last point (repeated in the child's
    run); ``closed`` (nb,) bool, True for a ring whose last point joins its first; ``sacs`` the
    aneurysm sacs (Sac), part of the surface but not of the axes. The surface is the union of round
    cones between consecutive points of each branch and the sacs; the axes are the polylines.

    The measures against extracted centerlines (meshloom.examples.centerline_truth):
    ``centerline_tree()``, ``axis_distance(points)`` and ``branch_points()``.
    """

    points: np.ndarray
    radius: np.ndarray
    branches: np.ndarray
    parent: np.ndarray
    closed: np.ndarray
    kind: str = "tree"
    info: dict = field(default_factory=dict)
    sacs: tuple = ()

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
        self.sacs = tuple(self.sacs)
        if not all(isinstance(sac, Sac) for sac in self.sacs):
            raise InputError("truth sacs must be Sac objects")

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
        the minimum over the round cones and the sacs (over the round cones of ``branches`` only,
        if given). Exact outside and on the surface; inside, near a junction, the depth may be
        underestimated (the minimum of the parts' distances), never its sign."""
        p = real_array(points, "points", last=(3,))
        flat = p.reshape(-1, 3)
        a, b, ra, rb, _ = self.segments(branches)
        out, _ = nearest_round_cone(flat, a, b, ra, rb)
        for sac in self.sacs if branches is None else ():
            out = np.minimum(out, sac.signed_distance(flat))
        return out.reshape(p.shape[:-1])

    def centerline_tree(self) -> CenterlineTree:
        """The exact axes as a meshloom.centerline.CenterlineTree (centerline_truth.centerline_tree):
        the daughters' runs start at their parent's last index. InputError for a ring."""
        return centerline_truth.centerline_tree(self)

    def axis_distance(self, points, branch_radii: float = 2.0, end_radii: float = 1.0,
                      sac_radii: float = 1.0) -> centerline_truth.AxisDistance:
        """Distance mm from ``points`` (..., 3) to the true axes with the true radius, branch and arc
        position at the nearest axis point, and ``away``: not within ``branch_radii`` radii of a
        branch point, ``end_radii`` radii of an end, or ``sac_radii`` radii of a sac
        (centerline_truth.axis_distance)."""
        return centerline_truth.axis_distance(self, points, branch_radii, end_radii, sac_radii)

    def branch_points(self, fit_length: float | None = None) -> tuple[centerline_truth.TrueBranchPoint, ...]:
        """The true branch points with the unit directions of the parent and daughters there and the
        angles between them: the axes' tangents, or chords over ``fit_length`` mm
        (centerline_truth.branch_points)."""
        return centerline_truth.branch_points(self, fit_length)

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
        sacs = f", {len(self.sacs)} sac(s)" if self.sacs else ""
        return (f"PhantomTruth(kind={self.kind!r}, {len(self.branches)} branch(es), {len(self.points)} points, "
                f"radius {self.radius.min():.3g}-{self.radius.max():.3g} mm{sacs})")


def write_truth(path, truth: PhantomTruth) -> Path:
    """Write the truth as JSON (points, radius, branches, parent, closed, sacs, kind, info)."""
    doc = {"format": "meshloom-phantom-truth", "version": 1, "kind": truth.kind, "units": "mm",
           "points": truth.points.tolist(), "radius": truth.radius.tolist(), "branches": truth.branches.tolist(),
           "parent": truth.parent.tolist(), "closed": truth.closed.tolist(),
           "sacs": [sac.to_dict() for sac in truth.sacs], "info": truth.info}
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
                            doc["branches"], doc["parent"], doc["closed"], doc.get("kind", "tree"), doc.get("info", {}),
                            [Sac.from_dict(sac) for sac in doc.get("sacs", [])])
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

    def truth(self, kind, info, sacs=()) -> PhantomTruth:
        return PhantomTruth(np.vstack(self.points), np.concatenate(self.radius), self.branches, self.parent,
                            self.closed, kind, info, sacs)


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


def _tree(lo, hi, rng, generations: int, root_radius: float, voxel: float, min_radius: float, floor: float = 0.0):
    """The tree kind; ``floor`` mm: no vessel's radius falls below it (branches stop tapering there)."""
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
        r_end = max(r * rng.uniform(0.75, 0.9), floor)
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


def _tube(lo, hi, radius: float, arc_degrees: float):
    """An arc of ``arc_degrees`` in the x-z plane, always as long as the default 120-degree arc of
    bend radius 0.3 x the box (0: a straight tube along x)."""
    centre, extent = (lo + hi) / 2, hi - lo
    full = 2 * math.pi / 3
    length = 0.3 * min(extent[0], extent[2]) * full
    if arc_degrees == 0:
        bend = None
        t = np.linspace(-length / 2, length / 2, 121)
        points = centre + np.stack([t, np.zeros_like(t), np.zeros_like(t)], axis=1)
    else:
        arc = math.radians(arc_degrees)
        bend = 0.3 * min(extent[0], extent[2]) * (full / arc)  # radius of curvature of the arc, in the x-z plane
        if bend <= radius:
            raise InputError(f"the tube folds on itself: its bend radius ({bend:.3g} mm for an arc of "
                             f"{arc_degrees:g} degrees) must exceed its radius ({radius:.3g} mm)")
        t = np.linspace(-arc / 2, arc / 2, 121)
        points = centre + np.stack([bend * np.sin(t), np.zeros_like(t), bend * (np.cos(t) - 1) + bend / 2], axis=1)
        length = bend * arc
    _check_fits("tube", points, radius, lo, hi)
    built = _Builder()
    built.add(points, radius)
    # tube formula (the swept ball's volume): pi r^2 L + 4/3 pi r^3, exact for a bend radius > r
    volume = math.pi * radius ** 2 * length + 4 / 3 * math.pi * radius ** 3
    chord = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
    return built.truth("tube", {"radius_mm": radius, "bend_radius_mm": bend, "arc_degrees": arc_degrees,
                                "length_mm": length, "volume_mm3": volume, "polyline_volume_mm3":
                                math.pi * radius ** 2 * chord + 4 / 3 * math.pi * radius ** 3})


def _check_fits(what, points, radius, lo, hi) -> None:
    """InputError unless the balls of ``radius`` (mm, scalar or per point) around ``points`` lie in the box."""
    r = np.broadcast_to(radius, (len(points),))[:, None]
    if np.any(points - r < lo) or np.any(points + r > hi):
        raise InputError(f"radii do not fit the box: the {what} of radius up to {float(np.max(r)):.3g} mm reaches "
                         f"outside the {' x '.join(f'{e:.3g}' for e in hi - lo)} mm box: choose a smaller radius "
                         f"or a larger box")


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


# ----------------------------------------------------------- junctions and tapered tubes

def _pose(tilt_degrees: float) -> np.ndarray:
    """Rz(tilt) Rx(tilt): turns a junction or tapered tube off the grid from its upright pose
    (parent or tube running along -z, branching in the x-z plane)."""
    t = math.radians(tilt_degrees)
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]) @ np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _samples(length: float, step: float) -> np.ndarray:
    """Arc positions from 0 to ``length`` mm: at least 8 segments, none longer than ``step``."""
    return np.linspace(0.0, length, max(8, math.ceil(length / step)) + 1)


def _junction(parent_length, lengths, directions, radii, voxel):
    """The straight constant-radius branches of a junction at the origin: the parent arriving along
    ``directions[0]`` over ``parent_length`` mm and ending exactly at the origin, the daughters
    leaving along ``directions[1:]`` over ``lengths``; [(points, radius, parent)]."""
    s = _samples(parent_length, max(radii[0], voxel))[::-1]
    branches = [(-s[:, None] * directions[0], radii[0], -1)]
    for d, length, r in zip(directions[1:], lengths, radii[1:]):
        branches.append((_samples(length, max(r, voxel))[:, None] * d, r, 0))
    return branches


def _extent(branches, sacs):
    """The box (lo, hi) mm around the balls of the branches and the sacs."""
    boxes = [(p - np.broadcast_to(r, (len(p),))[:, None], p + np.broadcast_to(r, (len(p),))[:, None])
             for p, r, _ in branches] + [sac.bounds() for sac in sacs]
    return (np.min([box[0].reshape(-1, 3).min(axis=0) for box in boxes], axis=0),
            np.max([box[1].reshape(-1, 3).max(axis=0) for box in boxes], axis=0))


def _fit(what, build, shortest, lo, hi, margin):
    """Scale the lengths of ``build(scale) -> (branches, sacs)`` (its radii stay) to the largest scale
    from ``shortest`` (the scale below which a branch gets too short to measure) to 1 at which it
    fits the box inside ``margin`` mm, and move it to the box centre: (_Builder, sacs, scale, shift).
    InputError naming the radii when even the shortest branches do not fit."""
    room = (hi - lo) - 2 * margin

    def fits(scale):
        a, b = _extent(*build(scale))
        return bool(np.all(b - a <= room)), b - a

    top = max(1.0, shortest)
    ok, _ = fits(top)
    if ok:
        scale = top
    else:
        ok, need = fits(shortest)
        if not ok:
            raise InputError(f"radii do not fit the box: the {what} needs {' x '.join(f'{e:.3g}' for e in need)} mm "
                             f"with its branches as short as they may be (about 6 radii), the box holds "
                             f"{' x '.join(f'{e:.3g}' for e in room)} mm inside a margin of {margin:.3g} mm: "
                             f"choose smaller radii or a larger box")
        low, high = shortest, top
        for _ in range(40):
            mid = (low + high) / 2
            low, high = (mid, high) if fits(mid)[0] else (low, mid)
        scale = low
    branches, sacs = build(scale)
    a, b = _extent(branches, sacs)
    shift = (lo + hi) / 2 - (a + b) / 2
    built = _Builder()
    for points, radius, parent in branches:
        built.add(points + shift, radius, parent)
    return built, [Sac(sac.centre + shift, sac.axis, sac.radius, sac.half_length) for sac in sacs], scale, shift


def _murray(r0: float, count: int, asymmetry: float = 1.0) -> tuple[float, ...]:
    """Daughter radii by Murray's law r0^3 = sum r_i^3: equal daughters, or for two, r2 = asymmetry r1."""
    if count == 2:
        r1 = r0 / (1 + asymmetry ** 3) ** (1 / 3)
        return r1, asymmetry * r1
    return (r0 / count ** (1 / 3),) * count


def _bifurcation(kind, lo, hi, voxel, r0, radii, angle, tilt, sac=None):
    """The y kind (and the aneurysm kind's vessels, with ``sac`` = (radius, elongation, offset))."""
    size = float((hi - lo).min())
    r1, r2 = radii
    a = math.radians(angle)
    # the daughters share the angle so that r1^2 sin(b1) = r2^2 sin(b2): the wider one turns less
    b1 = math.atan2(r2 ** 2 * math.sin(a), r1 ** 2 + r2 ** 2 * math.cos(a))
    b2 = a - b1
    pose = _pose(tilt)
    directions = [pose @ np.array(v) for v in ((0, 0, -1.0), (math.sin(b1), 0, -math.cos(b1)),
                                                (-math.sin(b2), 0, -math.cos(b2)))]
    parent_length, length = 0.4 * size, 0.45 * size
    sacs, clear = [], 2 * r0  # the daughters run on past this distance from the branch point (and the sac)
    if sac is not None:
        sac_radius, elongation, offset = sac
        u = _unit(directions[1] + directions[2])
        # the apex: where the bisector of the daughters leaves the vessels (the parent's end ball, the daughters)
        apex = max(r0, max(radii) / math.sin(a / 2)) * u
        half = sac_radius * elongation
        sacs = [Sac(apex + offset * half * u, u, sac_radius, half)]
        clear = float(np.linalg.norm(sacs[0].centre)) + max(sac_radius, half)
    shortest = max(6 * r0 / parent_length, max((clear + 4 * r) / length for r in radii))
    built, sacs, scale, shift = _fit(kind, lambda s: (_junction(s * parent_length, [s * length] * 2, directions,
                                                                (r0, r1, r2), voxel), sacs),
                                     shortest, lo, hi, 3 * voxel)
    info = {"angle_degrees": angle, "parent_angles_degrees": [math.degrees(b1), math.degrees(b2)],
            "radii_mm": [r0, r1, r2], "tilt_degrees": tilt,
            "lengths_mm": [scale * parent_length, scale * length, scale * length], "branch_point_mm": shift.tolist()}
    if not sacs:
        return built.truth(kind, info)
    (sac,) = sacs
    clearance = float(sac.signed_distance(_dense(built.points)).min())
    if clearance <= 0:
        raise InputError(f"the aneurysm sac (radius {sac.radius:.3g} mm, half-length {sac.half_length:.3g} mm) reaches "
                         f"the vessels' axes: choose a smaller sac_radius, a larger sac_offset or a wider angle")
    info["aneurysm"] = {"centre_mm": sac.centre.tolist(), "radius_mm": sac.radius, "half_length_mm": sac.half_length,
                        "axis": sac.axis.tolist(), "volume_mm3": sac.volume, "offset": offset,
                        "apex_mm": (apex + shift).tolist(), "axis_clearance_mm": clearance}
    return built.truth(kind, info, sacs)


def _dense(lines, per_segment: int = 200) -> np.ndarray:
    """Points along polylines (a list of (m, 3) arrays), ``per_segment`` to a segment."""
    t = np.linspace(0, 1, per_segment)[None, :, None]
    return np.vstack([(line[:-1, None] + t * np.diff(line, axis=0)[:, None]).reshape(-1, 3) for line in lines])


def _trifurcation(lo, hi, voxel, r0, radii, angle, tilt):
    """Three daughters spread evenly around the parent's direction, ``angle`` degrees apart pairwise."""
    size = float((hi - lo).min())
    g = math.radians(angle)
    # unit vectors at b from the axis, 120 degrees apart around it: cos(angle) = cos^2 b - sin^2 b / 2
    b = math.asin(min(1.0, math.sqrt((1 - math.cos(g)) / 1.5)))
    pose = _pose(tilt)
    directions = [pose @ np.array([0, 0, -1.0])]
    directions += [pose @ np.array([math.sin(b) * math.cos(f), math.sin(b) * math.sin(f), -math.cos(b)])
                   for f in (0, 2 * math.pi / 3, 4 * math.pi / 3)]
    parent_length, length = 0.4 * size, 0.45 * size
    shortest = max(6 * r0 / parent_length, max((2 * r0 + 4 * r) / length for r in radii))
    built, _, scale, shift = _fit("trifurcation", lambda s: (_junction(s * parent_length, [s * length] * 3, directions,
                                                                       (r0,) + tuple(radii), voxel), []),
                                  shortest, lo, hi, 3 * voxel)
    return built.truth("trifurcation", {"angle_degrees": angle, "parent_angles_degrees": [math.degrees(b)] * 3,
                                        "radii_mm": [r0, *radii], "tilt_degrees": tilt,
                                        "lengths_mm": [scale * parent_length] + [scale * length] * 3,
                                        "branch_point_mm": shift.tolist()})


def _round_cone_volume(length: float, r0: float, r1: float) -> float:
    """The volume of the convex hull of two balls ``length`` mm apart: the frustum between the
    circles where the cone touches them plus the two caps outside it."""
    sin = (r0 - r1) / length
    cos2 = 1 - sin * sin
    frustum = math.pi * length * cos2 / 3 * cos2 * (r0 * r0 + r0 * r1 + r1 * r1)
    cap0, cap1 = r0 * (1 + sin), r1 * (1 - sin)
    return frustum + math.pi / 3 * (cap0 ** 2 * (3 * r0 - cap0) + cap1 ** 2 * (3 * r1 - cap1))


def _tapered(lo, hi, voxel, r0, r1, bend, tilt):
    """A tube whose radius falls linearly with arc length from r0 to r1, straight or bent by
    ``bend`` degrees along a circular arc."""
    size = float((hi - lo).min())
    full = 0.8 * size
    phi = math.radians(bend)
    pose = _pose(tilt)

    def build(scale):
        length = scale * full
        u = np.linspace(0, 1, max(8, math.ceil(length / max(r1, voxel)), math.ceil(bend)) + 1)
        if phi == 0:
            local = np.stack([0 * u, 0 * u, -length * u], axis=1)
        else:
            rho = length / phi
            local = np.stack([rho * (1 - np.cos(phi * u)), 0 * u, -rho * np.sin(phi * u)], axis=1)
        return [(local @ pose.T, r0 + (r1 - r0) * u, -1)], []

    built, _, scale, _ = _fit("tapered tube", build, max(6 * r0, 2 * r0 * phi) / full, lo, hi, 3 * voxel)
    points = built.points[0]
    length = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
    return built.truth("tapered", {
        "radius_mm": r0, "radius_end_mm": r1, "slope": (r1 - r0) / length, "length_mm": length, "bend_degrees": bend,
        "bend_radius_mm": scale * full / phi if phi else None, "tilt_degrees": tilt,
        "volume_mm3": _round_cone_volume(float(np.linalg.norm(points[-1] - points[0])), r0, r1) if phi == 0 else None})


# Each kind's own parameters (phantom_geometry / make_phantom keywords) and their defaults; None: from
# the box or the other parameters (see the module documentation).
PARAMETERS = {
    "tree": {"diameters": None},
    "tube": {"arc": 120.0},
    "torus": {},
    "kissing": {},
    "y": {"angle": 60.0, "asymmetry": 1.0, "radii": None, "tilt": 20.0},
    "trifurcation": {"angle": 60.0, "radii": None, "tilt": 20.0},
    "tapered": {"radius_end": None, "bend": 0.0, "tilt": 20.0},
    "aneurysm": {"angle": 120.0, "asymmetry": 1.0, "radii": None, "tilt": 20.0, "sac_radius": None,
                 "sac_elongation": 1.0, "sac_offset": 0.8},
}


def _number(value, name: str, low: float, high: float, *, open_low: bool = False, open_high: bool = False,
            unit: str = "") -> float:
    """``value`` as a float in [low, high] (open at either end if asked); InputError naming it."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v) or v < low or v > high or (open_low and v == low) or (open_high and v == high):
        span = f"{'(' if open_low else '['}{low:g}, {high:g}{')' if open_high else ']'}"
        raise InputError(f"{name} must be in {span}{unit}, got {value!r}")
    return v


def _radii(value, count: int, name: str = "radii") -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        values = ()
    if len(values) != count or not all(math.isfinite(v) and v > 0 for v in values):
        raise InputError(f"{name} must be {count} positive daughter radii in mm, got {value!r}")
    return values


def phantom_geometry(kind: str = "tree", shape=(256, 256, 160), spacing=(0.3, 0.3, 0.4), origin=(0.0, 0.0, 0.0),
                     seed: int = 0, generations: int = 5, radius: float | None = None, **params) -> PhantomTruth:
    """The exact geometry of a phantom fitting the box of ``shape`` (nx, ny, nz) voxels of ``spacing``
    (sx, sy, sz) mm from ``origin``. ``radius`` (mm): the radius of the root vessel (the tree's root,
    the tube, the torus' minor radius, the parent of a junction, the start of the tapered tube;
    default: a fraction of the box); ``generations``: tree depth; ``params``: the kind's own
    parameters (PARAMETERS; the module documentation gives their meaning). InputError naming the
    problem for a parameter out of range or radii that do not fit the box."""
    if kind not in KINDS:
        raise InputError(f"unknown phantom kind {kind!r} (one of {', '.join(KINDS)})")
    unknown = sorted(set(params) - set(PARAMETERS[kind]))
    if unknown:
        raise InputError(f"phantom kind {kind!r} has no parameter {unknown[0]!r} "
                         f"(its parameters: {', '.join(PARAMETERS[kind]) or 'none'})")
    params = {**PARAMETERS[kind], **{k: v for k, v in params.items() if v is not None}}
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
    tilt = _number(params.get("tilt", 0.0), "tilt", -360, 360, unit=" degrees")
    if kind == "tree":
        truth = _tree_kind(lo, hi, rng, generations, radius, voxel, spacing, params["diameters"])
    elif kind == "tube":
        truth = _tube(lo, hi, radius or 0.06 * size, _number(params["arc"], "arc", 0, 180, unit=" degrees"))
    elif kind == "torus":
        truth = _torus(lo, hi, radius or 0.07 * size)
    elif kind == "kissing":
        truth = _kissing(lo, hi, KISSING_GAP)
    elif kind in ("y", "aneurysm"):
        r0 = radius or 0.05 * size
        angle = _number(params["angle"], "angle", 0, 180, open_low=True, open_high=True, unit=" degrees")
        asymmetry = _number(params["asymmetry"], "asymmetry", 0, 1, open_low=True)
        radii = _murray(r0, 2, asymmetry) if params.get("radii") is None else _radii(params["radii"], 2)
        sac = None
        if kind == "aneurysm":
            sac_radius = 1.5 * r0 if params["sac_radius"] is None else params["sac_radius"]
            sac = (positive_number(sac_radius, "sac_radius"),
                   positive_number(params["sac_elongation"], "sac_elongation"),
                   _number(params["sac_offset"], "sac_offset", 0, 1, open_high=True))
        truth = _bifurcation(kind, lo, hi, voxel, r0, radii, angle, tilt, sac)
        truth.info.update({"asymmetry": asymmetry, "murray": params.get("radii") is None})
    elif kind == "trifurcation":
        r0 = radius or 0.05 * size
        angle = _number(params["angle"], "angle", 0, 120, open_low=True, unit=" degrees (three daughters evenly "
                        "spread around the parent are at most 120 degrees apart)")
        radii = _murray(r0, 3) if params.get("radii") is None else _radii(params["radii"], 3)
        truth = _trifurcation(lo, hi, voxel, r0, radii, angle, tilt)
        truth.info["murray"] = params.get("radii") is None
    else:
        r0 = radius or 0.08 * size
        r1 = positive_number(r0 / 2 if params["radius_end"] is None else params["radius_end"], "radius_end")
        if r1 > r0:
            raise InputError(f"a negative taper: radius_end ({r1:.3g} mm) exceeds the starting radius ({r0:.3g} mm); "
                             f"the tapered tube's radius falls from radius to radius_end")
        truth = _tapered(lo, hi, voxel, r0, r1, _number(params["bend"], "bend", 0, 180, unit=" degrees"), tilt)
    truth.info.update({"seed": int(seed), "shape": list(shape), "spacing": spacing.tolist(), "origin": origin.tolist()})
    return truth


def _tree_kind(lo, hi, rng, generations, radius, voxel, spacing, diameters):
    """The tree kind: the default radii, or ``diameters`` (smallest, largest) in voxels of the
    coarsest spacing: the root starts at the largest, no vessel narrows below the smallest."""
    size = float((hi - lo).min())
    floor = 0.0
    min_radius = 0.75 * float(np.min(spacing))
    if diameters is not None:
        if radius is not None:
            raise InputError("give the tree's radius or its diameters, not both")
        try:
            small, large = (float(v) for v in diameters)
        except (TypeError, ValueError):
            raise InputError(f"diameters must be two numbers (smallest, largest) of voxels, "
                             f"got {diameters!r}") from None
        if not (math.isfinite(large) and 0 < small <= large):
            raise InputError(f"diameters must be 0 < smallest <= largest voxels, got {diameters!r}")
        radius, floor = large / 2 * voxel, small / 2 * voxel
        min_radius = floor
    radius = radius or 0.04 * size
    if radius > 0.15 * size:
        raise InputError(f"radii do not fit the box: a tree root of radius {radius:.3g} mm needs a box of at least "
                         f"{radius / 0.15:.3g} mm along every axis, the box is "
                         f"{' x '.join(f'{e:.3g}' for e in hi - lo)} mm")
    truth = _tree(lo, hi, rng, generations, radius, voxel, min_radius, floor)
    if diameters is not None:
        truth.info["diameters_voxels"] = [small, large]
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
    # the parts: the round cones, then the sacs
    boxes = [(np.minimum(a - ra[:, None], b - rb[:, None]), np.maximum(a + ra[:, None], b + rb[:, None]))]
    boxes += [tuple(box[None] for box in sac.bounds()) for sac in truth.sacs]
    lo = np.vstack([box[0] for box in boxes]) - band
    hi = np.vstack([box[1] for box in boxes]) + band

    def part_distance(s, p):
        if s < len(a):
            return round_cone_distance(p, a[s], b[s], ra[s], rb[s])
        return truth.sacs[s - len(a)].signed_distance(p)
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
            d = part_distance(s, p).astype(np.float32)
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
            d = part_distance(s, p).astype(np.float32)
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
                 vessel: float = 1.0, **params) -> Phantom:
    """A phantom of ``kind`` (see KINDS) in ``shape`` (nx, ny, nz) voxels of ``spacing`` (sx, sy, sz)
    mm: its geometry (phantom_geometry, with the kind's own ``params``: PARAMETERS) rendered with
    partial volume, clutter, blur and noise (render_phantom). ``truth.info["seconds"]`` records the
    time taken."""
    started = time.perf_counter()
    truth = phantom_geometry(kind, shape, spacing, origin, seed=seed, generations=generations, radius=radius,
                             **params)
    volume = render_phantom(truth, shape, spacing, origin, supersample=supersample, blur=blur, noise=noise,
                            clutter=clutter, background=background, vessel=vessel, seed=seed)
    truth.info.update({"noise": noise, "blur_mm": blur, "clutter": clutter, "supersample": supersample,
                       "background": background, "vessel": vessel, "seconds": time.perf_counter() - started})
    return Phantom(volume, truth)
