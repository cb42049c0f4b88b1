"""Loop removal: segmentation under topological control, second step (chapter 7.2.2).

A face-connected segmentation still holds false loops where two vessels touch (partial volume and
blur fill the gap between branches that pass closer than a voxel). Loop removal cuts them so that
the mask becomes a tree, whose Marching Tetrahedra surface is one closed surface of genus 0:

1. skeletonize the mask (curve skeleton by (6, 26) topology-preserving thinning: the skeleton has
   as many loops as the mask);
2. search the skeleton breadth-first from the ostium (the skeleton voxel nearest the first seed);
   every skeleton edge the search does not use closes one loop: the edge plus the two search
   paths back to where they meet;
3. for every skeleton voxel of a loop make a test cut: the mask's cross-section through it,
   perpendicular to the local skeleton direction (a slab one voxel-extent thick, so that no path
   through faces, edges or corners jumps it);
4. cut where the cross-section is smallest and the path from the ostium longest, in that order.
   The score is the section's area times the square of its *neck ratio*: the area over the
   smaller of the widest sections within 2 skeleton steps behind and ahead (at most 1). A uniform
   tube scores its area; a neck between wider parts scores far less. This matters: when two
   vessels pass closer than a voxel, blur and partial volume fill a contact patch that can be
   larger than a vessel's own section, but only a voxel or two thick between two much wider
   parts. Only straight stretches of the skeleton compete when the loop has any (where the
   skeleton turns, the section is ill-defined). Every test cut within 20 % (or two voxels) of the
   lowest score counts as equal (digitisation noise), and among those the one farthest from the
   ostium along the skeleton wins: both search fronts reach a false contact last, while a cut
   near the ostium would sever a trunk. A ring of uniform section is therefore cut opposite the
   ostium;
5. clean up: the region-growing post-check (no edge or corner contact that Marching Tetrahedra
   would join across the cut), keep the seeds' components, fill cavities, and count the loops
   again by Euler characteristic; repeat from 1 while loops remain (loops sharing skeleton voxels
   with one already cut wait for the next round).

Real rings (e.g. the circle of Willis) are kept on request: ``keep_rings=True`` keeps every loop,
a list of points keeps the loop whose skeleton passes nearest to each.
"""
from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field

import numpy as np

from .._core import InputError
from .._core import image as _image
from ..progress import ProgressArg, progress_callback
from .region_growing import seed_voxels
from .topology import MaskTopology, mask_bytes
from .volume import Volume

__all__ = ["LoopRecord", "LoopRemoval", "remove_loops"]


@dataclass(frozen=True)
class LoopRecord:
    """One loop of the mask and where it was cut (or, when ``kept``, where it would be cut).

    ``skeleton_voxels``/``length_mm``: the loop's skeleton cycle; ``cut_voxel`` (i, j, k) and
    ``cut_point_mm`` (x, y, z): the skeleton voxel the cut passes through; ``cut_normal``: the unit
    skeleton direction there (physical); ``cut_voxels``/``cut_area_mm2``: the removed cross-section;
    ``neck_ratio``: that area over the wider sections on both sides of it (about 1 in a uniform
    tube, well below 1 at a neck); ``ostium_distance_mm``: from the ostium to the cut along the skeleton; ``round``: the
    skeletonize-and-cut round that found it."""

    index: int
    round: int
    kept: bool
    skeleton_voxels: int
    length_mm: float
    cut_voxel: tuple
    cut_point_mm: tuple
    cut_normal: tuple
    cut_voxels: int
    cut_area_mm2: float
    neck_ratio: float
    ostium_distance_mm: float

    def as_dict(self) -> dict:
        d = asdict(self)
        for key in ("cut_voxel", "cut_point_mm", "cut_normal"):
            d[key] = list(d[key])
        return d


@dataclass
class LoopRemoval:
    """The result of :func:`remove_loops`: ``mask`` (uint8 Volume, the tree), ``loops`` (one
    :class:`LoopRecord` per loop found), ``skeleton`` (uint8 Volume of the first round's skeleton,
    or None), the topology ``before`` and ``after``, and the clean-up counts."""

    mask: Volume
    loops: list
    before: MaskTopology
    after: MaskTopology
    skeleton: Volume | None = None
    detached_voxels: int = 0
    cavities_filled: int = 0
    contacts_removed: int = 0
    rounds: int = 0
    seconds: float = 0.0
    voxels_removed: int = 0
    kept_rings: list = field(default_factory=list)

    @property
    def cuts(self) -> list:
        """The loops that were cut (not kept)."""
        return [loop for loop in self.loops if not loop.kept]

    def report(self) -> dict:
        """A JSON-able summary: topology before/after, every loop and its cut, clean-up counts."""
        return {"format": "meshloom-loop-removal", "version": 1,
                "before": self.before.as_dict(), "after": self.after.as_dict(),
                "loops_found": len(self.loops), "loops_cut": len(self.cuts),
                "loops_kept": len(self.loops) - len(self.cuts),
                "loops": [loop.as_dict() for loop in self.loops],
                "voxels_removed": self.voxels_removed, "detached_voxels": self.detached_voxels,
                "cavities_filled": self.cavities_filled, "contacts_removed": self.contacts_removed,
                "rounds": self.rounds, "seconds": self.seconds}

    def __str__(self) -> str:
        def topo(t: MaskTopology) -> str:
            return (f"{t.components} component(s), {t.loops} loop(s), {t.cavities} "
                    f"{'cavity' if t.cavities == 1 else 'cavities'}")

        lines = [f"loop removal: {len(self.loops)} loop(s) found, {len(self.cuts)} cut, "
                 f"{len(self.loops) - len(self.cuts)} kept ({self.rounds} round(s), {self.seconds:.2f} s)",
                 f"  before: {topo(self.before)}",
                 f"  after:  {topo(self.after)}",
                 f"  clean-up: {self.detached_voxels} detached voxel(s) removed, {self.cavities_filled} cavity "
                 f"voxel(s) filled, {self.contacts_removed} contact voxel(s) changed"]
        if self.loops:
            header = (f"  {'loop':>4} {'action':6} {'skeleton':>8} {'length':>9} {'cut voxel (i, j, k)':>20} "
                      f"{'cut point (x, y, z) mm':>28} {'area':>9} {'voxels':>6} {'neck':>5} {'from ostium':>11}")
            lines += [header, f"  {'':4} {'':6} {'voxels':>8} {'mm':>9} {'':>20} {'':>28} {'mm^2':>9} {'':>6} "
                              f"{'':>5} {'mm':>11}"]
            for loop in self.loops:
                voxel = "(" + ", ".join(str(v) for v in loop.cut_voxel) + ")"
                point = "(" + ", ".join(f"{v:.2f}" for v in loop.cut_point_mm) + ")"
                lines.append(f"  {loop.index:>4} {'kept' if loop.kept else 'cut':6} {loop.skeleton_voxels:>8} "
                             f"{loop.length_mm:>9.2f} {voxel:>20} {point:>28} {loop.cut_area_mm2:>9.3f} "
                             f"{loop.cut_voxels:>6} {loop.neck_ratio:>5.2f} {loop.ostium_distance_mm:>11.2f}")
        return "\n".join(lines)


def _as_volume(mask) -> Volume:
    if isinstance(mask, Volume):
        return mask
    data = np.asarray(mask)
    if data.ndim != 3:
        raise InputError(f"the mask must be a 3-D Volume or array (indexed [k, j, i]), got shape {data.shape}")
    return Volume(data, (1.0, 1.0, 1.0))


def remove_loops(mask, seeds, *, seeds_in: str = "physical", keep_rings=False, skeleton: bool = False,
                 progress: ProgressArg = None) -> LoopRemoval:
    """Cut the loops of a binary mask so that it becomes a tree (see the module docstring).

    ``mask``: a uint8/bool Volume of 0 and 1 (e.g. from :func:`connected_threshold`); a 3-D array
    [k, j, i] is taken with 1 mm voxels. ``seeds``: one point (3,) or points (n, 3), in mm
    (``seeds_in="physical"``) or voxel indices (``"voxel"``); the first is the ostium, and the
    components holding a seed are kept. ``keep_rings``: False (cut every loop), True (cut none:
    just report them), or points (same units as the seeds) each keeping the loop whose skeleton
    passes nearest to it. ``skeleton=True`` also returns the first round's skeleton.

    InputError for a 2-D or empty array, a mask that is all background, values other than 0
    and 1, a seed outside the volume or on a background voxel, a ring point outside the volume.
    """
    started = time.perf_counter()
    volume = _as_volume(mask)
    data = mask_bytes(volume, binary=True)
    if not data.any():
        raise InputError("the mask is empty: no object voxel (nothing was segmented)")
    ijk = seed_voxels(volume, seeds, seeds_in)
    _check_inside(ijk, volume, "seed")
    keep_all = keep_rings is True
    if keep_rings is False or keep_rings is None or keep_all:
        ring_ijk = np.zeros((0, 3), np.int64)
    else:
        ring_ijk = seed_voxels(volume, keep_rings, seeds_in)
        _check_inside(ring_ijk, volume, "ring to keep")
    with progress_callback(progress, data.size) as callback:
        out = _image.remove_loops(data, [float(s) for s in volume.spacing], ijk, keep_all, ring_ijk,
                                  bool(skeleton), callback)
    loops = []
    for d in out["loops"]:
        voxel = tuple(int(v) for v in d["cut_voxel"])
        point = volume.index_to_physical(np.array(voxel, dtype=np.float64))
        normal = volume.direction @ np.asarray(d["cut_normal"], dtype=np.float64)
        loops.append(LoopRecord(index=int(d["index"]), round=int(d["round"]), kept=bool(d["kept"]),
                                skeleton_voxels=int(d["skeleton_voxels"]), length_mm=float(d["length_mm"]),
                                cut_voxel=voxel, cut_point_mm=tuple(float(v) for v in point),
                                cut_normal=tuple(float(v) for v in normal), cut_voxels=int(d["cut_voxels"]),
                                cut_area_mm2=float(d["cut_area_mm2"]), neck_ratio=float(d["neck_ratio"]),
                                ostium_distance_mm=float(d["ostium_distance_mm"])))
    result_mask = volume.with_data(out["mask"])
    removed = int(np.count_nonzero(data > out["mask"]))
    return LoopRemoval(mask=result_mask, loops=loops, before=MaskTopology(**out["before"]),
                       after=MaskTopology(**out["after"]),
                       skeleton=None if out["skeleton"] is None else volume.with_data(out["skeleton"]),
                       detached_voxels=int(out["detached_voxels"]), cavities_filled=int(out["cavities_filled"]),
                       contacts_removed=int(out["contacts_removed"]), rounds=int(out["rounds"]),
                       seconds=time.perf_counter() - started, voxels_removed=removed,
                       kept_rings=ring_ijk.tolist())


def _check_inside(ijk: np.ndarray, volume: Volume, what: str) -> None:
    size = np.asarray(volume.size)
    for n, v in enumerate(ijk):
        if np.any(v < 0) or np.any(v >= size):
            raise InputError(f"{what} {n} at voxel {tuple(int(c) for c in v)} is outside the volume of "
                             f"{' x '.join(str(s) for s in volume.size)} voxels")
