"""The segmentation run (pipeline/segment_run.py): the grown mask written, the loops cut and their
report beside it, and keep_rings without loop removal refused."""
import json

import numpy as np
import pytest

import meshloom
from meshloom.examples.phantoms import make_phantom
from meshloom.image import connected_threshold, mask_topology
from meshloom.io import read_volume
from meshloom.pipeline.segment_run import loops_file, run_segment


@pytest.fixture(scope="module")
def kissing():
    return make_phantom("kissing", (64, 72, 56), (0.4, 0.4, 0.5), noise=0.02, blur=0.2, seed=3)


def test_the_grown_mask_is_written_with_the_estimated_thresholds_said(tmp_path, kissing):
    said = []
    seed = kissing.truth.seed_point
    run = run_segment(kissing.volume, seed, tmp_path / "new" / "m.nii.gz", say=said.append)
    lower, upper = run.thresholds
    assert said[0] == f"estimated thresholds: [{lower:g}, {upper:g}] (Otsu within 5 mm of the seeds)"
    expected = connected_threshold(kissing.volume, seed, lower, upper)
    assert np.array_equal(read_volume(run.mask_file).data != 0, expected.data != 0)
    count = int(expected.data.sum())
    volume = count * float(np.prod(kissing.volume.spacing))
    assert said[1] == f"wrote {run.mask_file}: {count} voxels, {volume:.1f} mm^3"
    assert run.loops is None and run.loops_file is None and len(said) == 2


def test_loops_are_cut_and_reported_beside_the_mask(tmp_path, kissing):
    said = []
    i, j, k = np.rint(kissing.volume.physical_to_index(kissing.truth.seed_point)).astype(int)
    run = run_segment(kissing.volume, [i, j, k], tmp_path / "m.nrrd", seeds_in="voxel", remove_loops=True,
                      say=said.append)
    assert run.loops_file == loops_file(tmp_path / "m.nrrd") == tmp_path / "m.loops.json"
    report = json.loads(run.loops_file.read_text())
    assert report["format"] == "meshloom-loop-removal" and report["loops_cut"] == len(run.loops.cuts) >= 1
    assert mask_topology(read_volume(run.mask_file)).is_tree
    assert said[-2:] == [str(run.loops), f"wrote {run.loops_file}"]


def test_keep_rings_goes_with_loop_removal(tmp_path, kissing):
    with pytest.raises(meshloom.InputError, match="--keep-rings and --keep-ring go with --remove-loops"):
        run_segment(kissing.volume, kissing.truth.seed_point, tmp_path / "m.nii.gz", keep_rings=True)
    assert not (tmp_path / "m.nii.gz").exists()
    kept = run_segment(kissing.volume, kissing.truth.seed_point, tmp_path / "k.nii.gz", remove_loops=True,
                       keep_rings=True)
    assert kept.loops.cuts == [] and mask_topology(kept.mask).loops == len(kept.loops.loops)
