"""meshloom segment --remove-loops / --keep-rings / --keep-ring."""
import json

import numpy as np

from meshloom.cli import main
from meshloom.examples.phantoms import make_phantom
from meshloom.image import mask_topology
from meshloom.io import read_volume


def test_segment_removes_loops_and_writes_the_report(tmp_path, capsys):
    ph = make_phantom("kissing", (96, 96, 80), (0.3, 0.3, 0.3), seed=1)
    image, _ = ph.write(tmp_path / "kiss.nii.gz")
    seed = [str(v) for v in ph.truth.seed_point]
    out = tmp_path / "mask.nii.gz"
    assert main(["segment", str(image), "--seed", *seed, "--remove-loops", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "1 loop(s) found, 1 cut" in text
    assert mask_topology(read_volume(out)).is_tree
    report = json.loads((tmp_path / "mask.loops.json").read_text())
    assert report["loops_cut"] == 1 and report["before"]["loops"] == 1 and report["after"]["loops"] == 0
    # Kept: the mask keeps its loop, the report lists it.
    kept = tmp_path / "kept.nii.gz"
    assert main(["segment", str(image), "--seed", *seed, "--remove-loops", "--keep-rings", "-o", str(kept)]) == 0
    assert mask_topology(read_volume(kept)).loops == 1
    report = json.loads((tmp_path / "kept.loops.json").read_text())
    assert report["loops_kept"] == 1 and report["loops_cut"] == 0
    near = [str(v) for v in np.asarray(report["loops"][0]["cut_point_mm"])]
    one = tmp_path / "one.nii.gz"
    assert main(["segment", str(image), "--seed", *seed, "--remove-loops", "--keep-ring", *near, "-o", str(one)]) == 0
    assert mask_topology(read_volume(one)).loops == 1


def test_keep_rings_needs_remove_loops(tmp_path, capsys):
    ph = make_phantom("tube", (24, 24, 20), (0.5, 0.5, 0.5), noise=0, blur=0, clutter=0)
    image, _ = ph.write(tmp_path / "t.nii.gz")
    seed = [str(v) for v in ph.truth.seed_point]
    assert main(["segment", str(image), "--seed", *seed, "--keep-rings", "-o", str(tmp_path / "m.nii.gz")]) == 2
    assert "--remove-loops" in capsys.readouterr().err
