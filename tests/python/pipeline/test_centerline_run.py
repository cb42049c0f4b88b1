"""pipeline.centerline_run: from a phantom image or its surface to the centerline files, each read
back and checked against the tree and the phantom's exact axes; every output named badly refused
before the work."""
import csv
import json

import numpy as np
import pytest

import meshloom
from meshloom.examples.centerline_truth import cut_open
from meshloom.examples.phantoms import make_phantom
from meshloom.io import read_surface
from meshloom.io.centerlines import read_centerlines
from meshloom.pipeline.centerline_run import centerline_files, run_centerlines
from meshloom.pipeline.vessel_surface import extract_vessel_surface

VOXEL = 0.4


@pytest.fixture(scope="module")
def y_phantom():
    return make_phantom("y", (64, 64, 80), (VOXEL,) * 3)


def test_an_image_run_writes_every_file_and_scores_against_the_truth(y_phantom, tmp_path):
    truth = y_phantom.truth
    files = centerline_files(tmp_path / "out" / "cl.vtp", reconstruction=tmp_path / "recon.vtp",
                             table=tmp_path / "segments.csv")
    heard = []
    run = run_centerlines(y_phantom.volume, files, seeds=[truth.seed_point], lower=0.5, truth=truth,
                          say=heard.append, progress=False)
    tree = run.tree
    assert len(tree.branches) == 3 and len(tree.branch_points) == 1
    # the .vtp holds the same tree
    back = read_centerlines(files.centerlines)
    assert np.allclose(back.points, tree.points) and np.allclose(back.radius, tree.radius)
    assert [list(b) for b in back.branches] == [list(b) for b in tree.branches]
    # the report: branches, the bifurcation with its angles, timings, the truth's scores
    report = json.loads(files.report.read_text())
    assert report == run.report and report["input"] == "image" and report["sacs"] == []
    assert report["branches"] == 3 and len(report["branch_table"]) == 3
    (bif,) = report["bifurcations"]
    assert len(bif["daughters"]) == 2 and len(bif["parent_angles_deg"]) == 2
    true_angles = truth.info["parent_angles_degrees"]
    assert sorted(bif["parent_angles_deg"]) == pytest.approx(sorted(true_angles), abs=5)
    assert bif["fit_mm"][1] > bif["fit_mm"][0] > 0
    assert report["seconds"]["total"] >= report["seconds"]["extraction"] > 0
    assert report["truth"]["axis_distance_voxel"]["mean"] < 0.15
    assert report["truth"]["branch_points"]["matched"] == 1
    # the table, the reconstruction, the pictures
    with open(files.table, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 3
    for row, own in zip(rows, tree.segments().rows()):
        assert float(row["length"]) == pytest.approx(own["length"], rel=1e-6)
    recon = read_surface(files.reconstruction)
    assert recon.is_closed_manifold()
    assert [p.name for p in run.pictures] == ["cl-mip.png", "cl.png"] and all(p.stat().st_size > 10_000
                                                                              for p in run.pictures)
    assert any("branch point" in line for line in heard) and any("against the exact axes" in line for line in heard)


def test_a_surface_run_takes_its_open_ends_as_branch_ends(y_phantom, tmp_path):
    truth = y_phantom.truth
    surface, _ = cut_open(extract_vessel_surface(y_phantom.volume, truth.seed_point, lower=0.5).surface, truth)
    files = centerline_files(tmp_path / "cl.vtp", pictures=False)
    run = run_centerlines(surface, files, truth=truth, progress=False)
    assert run.report["input"] == "surface" and run.pictures == []
    assert run.report["ends"] == 3 and all(e["joined"] for e in run.report["extraction"]["ends"])
    assert run.report["truth"]["branch_points"]["matched"] == 1
    assert not (tmp_path / "cl.png").exists()


@pytest.mark.parametrize("kwargs, words", [
    ({"centerlines": "cl.vtk"}, "must end in .vtp"),
    ({"centerlines": "cl.vtp", "reconstruction": "recon.xyz"}, "reconstruction"),
    ({"centerlines": "cl.vtp", "table": "segments.txt"}, ".csv"),
])
def test_bad_output_names_are_refused_before_the_work(tmp_path, kwargs, words):
    kwargs = {k: tmp_path / v for k, v in kwargs.items()}
    with pytest.raises(meshloom.InputError, match=words):
        centerline_files(**kwargs)


def test_a_surface_with_a_seed_is_refused(y_phantom, tmp_path):
    surface = extract_vessel_surface(y_phantom.volume, y_phantom.truth.seed_point, lower=0.5).surface
    with pytest.raises(meshloom.InputError, match="no seed"):
        run_centerlines(surface, centerline_files(tmp_path / "cl.vtp"), seeds=[y_phantom.truth.seed_point])
