"""The cascade passage run (pipeline/cascade_run.py): built, written with its report and pictures,
what it says, and an unconverged elliptic passage refused before anything is written."""
import json

import pytest

import meshloom
from meshloom import io
from meshloom.airfoil import naca
from meshloom.pipeline.cascade_run import run_cascade

PNG = b"\x89PNG\r\n\x1a\n"
SMALL = dict(stagger=20, ni=61, nj=17)


def test_run_cascade_writes_grid_report_and_pictures(tmp_path):
    said = []
    run = run_cascade(naca("0012", n=1001), 1.0, tmp_path / "row.cgns", "cgns", plot=tmp_path / "row.png",
                      say=said.append, **SMALL)
    assert run.grid_file == tmp_path / "row.cgns" and run.report_file == tmp_path / "row-report.json"
    assert len(io.read_cgns(run.grid_file).connections) == 2  # the periodic pairs
    report = json.loads(run.report_file.read_text())
    assert report["stagger_deg"] == 20 and report["folded_cells"] == 0
    assert run.pictures == [tmp_path / "row.png", tmp_path / "row-wall.png"]
    assert all(p.read_bytes()[:8] == PNG for p in run.pictures)
    wrote = [line for line in said if line.startswith("wrote ")]
    assert wrote[0].startswith(f"wrote {tmp_path / 'row.cgns'}: 1 block(s) (H-grid, algebraic, stagger 20 deg, "
                               "pitch 1 chords, ")
    assert wrote[1:] == [f"wrote {run.report_file}", f"wrote {run.pictures[0]} and {run.pictures[1]}"]
    figures = {line.split()[0] for line in said if line.startswith("  ")}
    assert "periodic_max_mismatch" in figures and all(report[key] is not None for key in figures)


def test_a_blade_by_name_is_drawn_as_blade_and_the_run_is_quiet_by_default(tmp_path, capsys):
    run = run_cascade("0012", 1.0, tmp_path / "r.x", "plot3d", plot=tmp_path / "r.png", **SMALL)
    assert capsys.readouterr().out == "" and run.pictures[1] == tmp_path / "r-wall.png"
    assert io.read_plot3d(run.grid_file)[0].points.shape == (61, 17, 2)


def test_an_unconverged_elliptic_passage_writes_nothing(tmp_path):
    with pytest.raises(meshloom.MeshingError, match="did not converge.*after 2 iterations"):
        run_cascade(naca("0012", n=1001), 1.0, tmp_path / "u.x", "plot3d", method="elliptic", max_iterations=2,
                    **dict(SMALL, nj=21))
    assert list(tmp_path.iterdir()) == []
