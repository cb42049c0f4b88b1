"""meshloom centerlines (cli/centerlines.py): --help with units, an image run from a phantom file
with its truth beside it, a surface run, and the bad inputs as exit code 2 with the problem named."""
import json
import subprocess
import sys

import pytest

from meshloom.cli import main
from meshloom.examples.centerline_truth import cut_open
from meshloom.examples.phantoms import make_phantom, write_truth
from meshloom.io import read_surface, write_surface, write_volume
from meshloom.io.centerlines import read_centerlines
from meshloom.pipeline.vessel_surface import extract_vessel_surface


@pytest.fixture(scope="module")
def y_files(tmp_path_factory):
    """The Y phantom as an image with its truth beside it, and its surface opened at the three ends."""
    folder = tmp_path_factory.mktemp("y")
    phantom = make_phantom("y", (64, 64, 80), (0.4, 0.4, 0.4))
    truth = phantom.truth
    write_volume(folder / "y.nii.gz", phantom.volume)
    write_truth(folder / "y.truth.json", truth)
    surface, _ = cut_open(extract_vessel_surface(phantom.volume, truth.seed_point, lower=0.5).surface, truth)
    write_surface(folder / "y-open.stl", surface)
    return folder, truth


def test_help_explains_the_parameters_with_units():
    out = subprocess.run([sys.executable, "-m", "meshloom.cli", "centerlines", "--help"], capture_output=True,
                         text=True, check=True).stdout
    for words in ("--seed", "--seed-voxel", "--reconstruction", "--table", "--fit", "--cross-section-threshold",
                  "--min-directions", "--units", "Radius", "BranchId", "mm", "degrees", "radii"):
        assert words in out, words


def test_an_image_run_writes_the_centerlines_and_scores_them_against_the_truth_beside_it(y_files, capsys):
    folder, truth = y_files
    out = folder / "image" / "cl.vtp"
    seed = [f"{x:.4f}" for x in truth.seed_point]
    assert main(["centerlines", str(folder / "y.nii.gz"), "--seed", *seed, "--lower", "0.5", "-o", str(out),
                 "--reconstruction", str(folder / "image" / "recon.stl"), "--table", str(folder / "image" / "s.csv"),
                 "--fit", "1", "4"]) == 0
    text = capsys.readouterr().out
    assert "against the exact axes" in text and "branch point" in text
    tree = read_centerlines(out)
    assert len(tree.branches) == 3 and len(tree.branch_points) == 1
    report = json.loads((folder / "image" / "cl-report.json").read_text())
    assert report["truth"]["axis_distance_voxel"]["mean"] < 0.15
    assert report["bifurcations"][0]["fit_mm"][1] == pytest.approx(4 * report["bifurcations"][0]["radius_mm"], rel=0.3)
    assert read_surface(folder / "image" / "recon.stl").is_closed_manifold()
    assert (folder / "image" / "s.csv").read_text().count("\n") == 4  # header and three branches
    assert (folder / "image" / "cl-mip.png").exists() and (folder / "image" / "cl.png").exists()


def test_a_surface_run_needs_no_seed(y_files, capsys):
    folder, _truth = y_files
    out = folder / "surface" / "cl.vtp"
    assert main(["centerlines", str(folder / "y-open.stl"), "-o", str(out), "--no-pictures",
                 "--truth", str(folder / "y.truth.json"), "--spacing", "0.3"]) == 0
    report = json.loads((folder / "surface" / "cl-report.json").read_text())
    assert report["input"] == "surface" and report["ends"] == 3
    assert report["truth"]["branch_points"]["matched"] == 1
    assert not (folder / "surface" / "cl.png").exists()
    assert "wrote" in capsys.readouterr().out


@pytest.mark.parametrize("args, words", [
    (["y-open.stl", "--seed", "1", "2", "3"], "takes no seed"),
    (["y.nii.gz", "--seed", "-90", "-90", "-90", "--lower", "0.5"], "outside"),
    (["y.nii.gz", "--lower", "0.5"], "seed"),
    (["missing.nii.gz", "--seed", "1", "2", "3"], "not found"),
    (["y-open.stl", "--units", "m"], "larger than a body"),
])
def test_bad_inputs_exit_2_naming_the_problem(y_files, capsys, args, words):
    folder, _ = y_files
    args = [str(folder / args[0]), *args[1:]]
    assert main(["centerlines", *args, "-o", str(folder / "bad" / "cl.vtp"), "--no-pictures"]) == 2
    assert words in capsys.readouterr().err


def test_a_bad_output_name_is_refused_before_the_work(y_files, capsys):
    folder, _ = y_files
    assert main(["centerlines", str(folder / "y-open.stl"), "-o", str(folder / "cl.vtk")]) == 2
    assert ".vtp" in capsys.readouterr().err
