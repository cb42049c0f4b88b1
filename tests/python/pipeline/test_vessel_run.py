"""From an image to the vessel surface and its files (pipeline/vessel_run.py): the outputs checked
before the work, the truth found beside the image, the surface, mask, report and pictures written."""
import json

import pytest

import meshloom
from meshloom.examples.phantoms import make_phantom
from meshloom.io import read_surface, read_volume
from meshloom.pipeline.vessel_run import phantom_truth, run_vessel, vessel_files

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def tube():
    return make_phantom("tube", (40, 36, 32), (0.5, 0.5, 0.6), noise=0.02, blur=0.2, clutter=0.2)


def test_vessel_files_are_named_and_checked_before_the_work(tmp_path):
    files = vessel_files(tmp_path / "v.vtp")
    assert (files.surface, files.report, files.mask) == (tmp_path / "v.vtp", tmp_path / "v-report.json", None)
    assert (files.mip, files.picture) == (tmp_path / "v-mip.png", tmp_path / "v.png")
    files = vessel_files("out/v.stl", report="r/report.json", mask="m/tree.nii.gz")
    assert (str(files.report), str(files.mask)) == ("r/report.json", "m/tree.nii.gz")
    with pytest.raises(meshloom.InputError, match="cannot write a surface as '.xyz'"):
        vessel_files(tmp_path / "v.xyz")
    with pytest.raises(meshloom.InputError, match="volume format"):
        vessel_files(tmp_path / "v.vtp", mask=tmp_path / "m.xyz")
    assert list(tmp_path.iterdir()) == []  # nothing made


def test_the_truth_is_the_one_given_or_the_one_beside_the_image(tmp_path, tube):
    image, truth_file = tube.write(tmp_path / "tube.nii.gz")
    assert phantom_truth(image).kind == "tube"
    other = tmp_path / "other.nii.gz"
    other.write_bytes(image.read_bytes())
    assert phantom_truth(other) is None
    assert phantom_truth(other, truth_file).kind == "tube"
    (tmp_path / "bad.truth.json").write_text("{not json")
    assert phantom_truth(tmp_path / "bad.nii.gz") is None  # a file beside it that is no truth: none
    assert phantom_truth(tmp_path / "a-folder") is None    # no volume ending (a DICOM folder): none
    with pytest.raises(meshloom.InputError):
        phantom_truth(other, tmp_path / "bad.truth.json")   # one given must read


def test_run_vessel_writes_surface_mask_report_and_pictures(tmp_path, tube):
    files = vessel_files(tmp_path / "s" / "vessel.vtp", mask=tmp_path / "m" / "tree.nii.gz")
    said = []
    run = run_vessel(tube.volume, tube.truth.seed_point, files, truth=tube.truth, say=said.append)
    surface = read_surface(files.surface)
    assert surface.is_closed_manifold() and surface.genus() == 0
    assert read_volume(files.mask).size == tube.volume.size
    report = json.loads(files.report.read_text())
    assert report["genus"] == 0 and "distance_to_truth" in report and report["loops"] is not None
    assert report["pictures"] == [str(files.mip), str(files.picture)] and run.pictures == [files.mip, files.picture]
    assert all(p.read_bytes()[:8] == PNG for p in run.pictures)
    assert said == [str(run.vessel), f"wrote {files.surface} and {files.report}"]


def test_run_vessel_without_pictures_mask_or_loop_removal(tmp_path, tube, capsys):
    files = vessel_files(tmp_path / "v.stl")
    run = run_vessel(tube.volume, tube.truth.seed_point, files, remove_loops=False, pictures=False)
    assert capsys.readouterr().out == ""  # no say: quiet
    report = json.loads(files.report.read_text())
    assert run.pictures == [] and "pictures" not in report and report["loops"] is None
    assert "distance_to_truth" not in report and not files.mip.exists() and sorted(tmp_path.iterdir()) == [
        files.report, files.surface]
