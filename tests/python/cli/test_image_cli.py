"""meshloom phantom, volume-info, segment and surface (cli/image.py)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from meshloom.cli import main
from meshloom.examples.phantoms import make_phantom
from meshloom.image import mask_topology
from meshloom.io import read_surface, read_volume

# The surface commands' tube (as tests/python/pipeline/test_vessel_surface.py's): radius 2.3 mm, 7.6 voxels.
SHAPE, SPACING = (128, 128, 96), (0.3, 0.3, 0.4)


@pytest.fixture(scope="module")
def tube():
    return make_phantom("tube", SHAPE, SPACING)


def test_phantom_command_writes_image_and_truth(tmp_path, capsys):
    from meshloom.examples.phantoms import read_truth

    out = tmp_path / "phantom.nii.gz"
    assert main(["phantom", "--kind", "kissing", "--shape", "64", "72", "56", "--spacing", "0.4", "0.4", "0.5",
                 "--noise", "0.02", "--blur", "0.2", "--seed", "3", "-o", str(out)]) == 0
    volume = read_volume(out)
    assert volume.size == (64, 72, 56) and volume.spacing == pytest.approx((0.4, 0.4, 0.5))
    truth = read_truth(tmp_path / "phantom.truth.json")
    assert truth.kind == "kissing" and truth.info["seed"] == 3 and truth.info["noise"] == 0.02
    out_text = capsys.readouterr().out
    assert "phantom.truth.json" in out_text
    x, y, z = (float(v) for v in out_text.split("--seed ")[1].split()[:3])
    assert np.allclose([x, y, z], truth.seed_point, atol=1e-4)  # printed for the segment/surface commands
    assert main(["volume-info", str(out), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["size_ijk"] == [64, 72, 56] and info["spacing_mm"] == pytest.approx([0.4, 0.4, 0.5])
    assert info["value_range"][1] > 0.9
    assert main(["volume-info", str(out)]) == 0
    text = capsys.readouterr().out
    assert "0.4 x 0.4 x 0.5 mm" in text and "64 x 72 x 56 voxels" in text


def test_phantom_help_and_errors(tmp_path, capsys):
    out = subprocess.run([sys.executable, "-m", "meshloom.cli", "phantom", "--help"], capture_output=True, text=True,
                         check=True)
    for word in ("--kind", "--shape", "--spacing", "--noise", "--blur", "--seed", "mm", "contrast"):
        assert word in out.stdout
    assert main(["phantom", "--shape", "4", "4", "4", "-o", str(tmp_path / "p.nii.gz")]) == 2
    assert "too small" in capsys.readouterr().err
    assert main(["volume-info", str(tmp_path / "none.nii")]) == 2
    assert "not found" in capsys.readouterr().err


def test_segment_command_writes_the_grown_mask(tmp_path, capsys):
    from meshloom.image import connected_threshold

    ph = make_phantom("tube", (40, 36, 32), (0.5, 0.5, 0.6), noise=0.02, blur=0.2, clutter=0.2)
    image, _ = ph.write(tmp_path / "tube.nii.gz")
    seed = ph.truth.seed_point
    out = tmp_path / "mask.nii.gz"
    assert main(["segment", str(image), "--seed", *map(str, seed), "-o", str(out)]) == 0
    assert "estimated thresholds" in capsys.readouterr().out
    mask = read_volume(out)
    assert mask.size == ph.volume.size and mask.spacing == pytest.approx(ph.volume.spacing)
    expected = connected_threshold(read_volume(image), seed)
    assert np.array_equal(mask.data != 0, expected.data != 0) and expected.data.sum() > 100
    # Voxel seeds and given thresholds.
    i, j, k = np.rint(ph.volume.physical_to_index(seed)).astype(int)
    out2 = tmp_path / "mask2.nii.gz"
    assert main(["segment", str(image), "--seed-voxel", str(i), str(j), str(k), "--lower", "0.5",
                 "-o", str(out2)]) == 0
    assert np.array_equal(read_volume(out2).data != 0,
                          connected_threshold(read_volume(image), [i, j, k], 0.5, seeds_in="voxel").data != 0)


def test_segment_help_and_errors(tmp_path, capsys):
    out = subprocess.run([sys.executable, "-m", "meshloom.cli", "segment", "--help"], capture_output=True, text=True,
                         check=True)
    for word in ("--seed", "--seed-voxel", "--lower", "--upper", "mm", "i, j, k"):
        assert word in out.stdout
    image, _ = make_phantom("tube", (24, 24, 20), (0.5, 0.5, 0.5), noise=0, blur=0, clutter=0).write(
        tmp_path / "t.nii.gz")
    assert main(["segment", str(image), "--seed-voxel", "50", "0", "0", "-o", str(tmp_path / "m.nii.gz")]) == 2
    assert "outside the volume" in capsys.readouterr().err
    assert main(["segment", str(image), "--seed-voxel", "0", "0", "0", "--lower", "0.5",
                 "-o", str(tmp_path / "m.nii.gz")]) == 2
    assert "empty" in capsys.readouterr().err
    assert main(["segment", str(image), "-o", str(tmp_path / "m.nii.gz")]) == 2
    assert "give a seed" in capsys.readouterr().err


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


def test_surface_command_writes_surface_report_and_pictures(tmp_path, capsys):
    image = tmp_path / "kissing.nii.gz"
    assert main(["phantom", "--kind", "kissing", "--shape", "80", "88", "64", "--spacing", "0.3", "0.3", "0.4",
                 "-o", str(image)]) == 0
    seed = json.loads((tmp_path / "kissing.truth.json").read_text())
    from meshloom.examples.phantoms import read_truth
    x, y, z = read_truth(tmp_path / "kissing.truth.json").seed_point
    out = tmp_path / "vessel.vtp"
    assert main(["surface", str(image), "--seed", str(x), str(y), str(z), "-o", str(out),
                 "--mask", str(tmp_path / "tree.nii.gz")]) == 0
    s = read_surface(out)
    assert s.is_closed_manifold() and s.genus() == 0
    report = json.loads((tmp_path / "vessel-report.json").read_text())
    assert report["genus"] == 0 and report["components"] == 1 and report["loops"]["loops"]
    assert "distance_to_truth" in report  # the truth beside the image was found
    for png in ("vessel-mip.png", "vessel.png"):
        assert (tmp_path / png).stat().st_size > 10_000
    assert (tmp_path / "tree.nii.gz").exists()
    assert "genus 0" in capsys.readouterr().out
    assert seed["kind"] == "kissing"


@pytest.mark.parametrize("ext", [".stl", ".ply"])
def test_surface_command_formats(tmp_path, ext, tube):
    image = tmp_path / "tube.nii.gz"
    tube.write(image)
    x, y, z = tube.truth.seed_point
    out = tmp_path / f"tube{ext}"
    assert main(["surface", str(image), "--seed", str(x), str(y), str(z), "-o", str(out), "--no-pictures"]) == 0
    s = read_surface(out)
    assert s.is_closed_manifold() and s.euler_characteristic() == 2


def test_surface_command_checks_its_outputs_before_the_work(tmp_path, capsys, tube):
    image = tmp_path / "tube.nii.gz"
    tube.write(image)
    x, y, z = (str(v) for v in tube.truth.seed_point)
    out = tmp_path / "s.vtp"
    assert main(["surface", str(image), "--seed", x, y, z, "-o", str(out), "--mask", str(tmp_path / "m.xyz")]) == 2
    assert "volume format" in capsys.readouterr().err and not out.exists()  # refused before segmenting
    assert main(["surface", str(image), "--seed", x, y, z, "-o", str(out), "--no-loop-removal", "--keep-rings"]) == 2
    assert "--no-loop-removal" in capsys.readouterr().err and not out.exists()
    report = tmp_path / "new" / "folder" / "r.json"
    assert main(["surface", str(image), "--seed", x, y, z, "-o", str(out), "--report", str(report),
                 "--no-pictures"]) == 0
    assert json.loads(report.read_text())["genus"] == 0


def test_surface_command_errors(tmp_path, capsys, tube):
    image = tmp_path / "tube.nii.gz"
    tube.write(image)
    assert main(["surface", str(image), "-o", str(tmp_path / "s.vtp")]) == 2
    assert "seed" in capsys.readouterr().err
    assert main(["surface", str(image), "--seed-voxel", "0", "0", "0", "-o", str(tmp_path / "s.vtp")]) == 2
    assert "the seed is probably in the background" in capsys.readouterr().err
    x, y, z = tube.truth.seed_point
    assert main(["surface", str(image), "--seed", str(x), str(y), str(z), "-o", str(tmp_path / "s.xyz")]) == 2
    assert ".xyz" in capsys.readouterr().err
