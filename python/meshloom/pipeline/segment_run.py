"""A vessel segmented from seeds and its files (``meshloom segment``): connected-threshold region
growing, optionally loop removal, the mask and the loop report written.

    run = run_segment(read_volume("ct.nii.gz"), [(12.5, 30.0, 4.0)], "mask.nii.gz", remove_loops=True)
    run.mask_file, run.loops_file   # mask.nii.gz, mask.loops.json
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._core import InputError
from ..files import atomic_write
from ..image.loop_removal import LoopRemoval
from ..image.loop_removal import remove_loops as cut_loops
from ..image.region_growing import connected_threshold, estimate_thresholds
from ..image.volume import Volume
from ..io.volumes import volume_format, write_volume
from .grid_files import Say, silent

__all__ = ["SegmentRun", "loops_file", "run_segment"]


@dataclass
class SegmentRun:
    """What run_segment grew and wrote."""

    mask: Volume                     # uint8, 1 = vessel: the grown mask, after loop removal if asked
    thresholds: tuple                # (lower, upper) as given or estimated; None for a side not given
    mask_file: Path
    loops: LoopRemoval | None = None  # with remove_loops
    loops_file: Path | None = None


def loops_file(mask_file) -> Path:
    """The loop report beside a mask file: mask.nii.gz -> mask.loops.json."""
    mask_file = Path(mask_file)
    return mask_file.with_name(mask_file.name[: -len(volume_format(mask_file))] + ".loops.json")


def run_segment(volume: Volume, seeds, output, *, seeds_in: str = "physical", lower: float | None = None,
                upper: float | None = None, radius_mm: float = 5.0, remove_loops: bool = False, keep_rings=False,
                say: Say = None) -> SegmentRun:
    """Grow the vessel from ``seeds`` (mm, or voxel indices with ``seeds_in="voxel"``) through
    the voxels of ``volume`` with lower <= value <= upper (both estimated by Otsu's method within
    ``radius_mm`` of the seeds when neither is given, and said) and write the uint8 mask to
    ``output``, a volume file. With ``remove_loops``, the mask's loops are cut first (``keep_rings``:
    True keeps every loop, points in the seeds' units keep the loops nearest them; see
    meshloom.image.remove_loops) and the loop report is written beside it (loops_file). InputError
    for ``keep_rings`` without ``remove_loops``, once the mask is grown."""
    say = say or silent
    if lower is None and upper is None:
        lower, upper = estimate_thresholds(volume, seeds, radius_mm, seeds_in=seeds_in)
        say(f"estimated thresholds: [{lower:g}, {upper:g}] (Otsu within {radius_mm:g} mm of the seeds)")
    mask = connected_threshold(volume, seeds, lower, upper, seeds_in=seeds_in, progress=None)
    out = Path(output)
    out.parent.mkdir(parents=True, exist_ok=True)
    loops = None
    keeps = not (keep_rings is False or keep_rings is None)
    if remove_loops or keeps:
        if not remove_loops:
            raise InputError("--keep-rings and --keep-ring go with --remove-loops")
        loops = cut_loops(mask, seeds, seeds_in=seeds_in, keep_rings=keep_rings, progress=None)
        mask = loops.mask
    write_volume(out, mask)
    count = int(mask.data.sum())
    say(f"wrote {out}: {count} voxels, {count * float(np.prod(volume.spacing)):.1f} mm^3")
    run = SegmentRun(mask, (lower, upper), out, loops)
    if loops is not None:
        run.loops_file = loops_file(out)
        with atomic_write(run.loops_file, binary=False) as fh:
            json.dump(loops.report(), fh, indent=2)
            fh.write("\n")
        say(str(loops))
        say(f"wrote {run.loops_file}")
    return run
