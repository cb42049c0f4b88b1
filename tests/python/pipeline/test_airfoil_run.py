"""The airfoil grid run (pipeline/airfoil_run.py): built, written with its report and pictures,
what it says, and an unconverged elliptic grid refused before anything is written."""
import json

import pytest

import meshloom
from meshloom import io
from meshloom.airfoil import naca
from meshloom.pipeline.airfoil_run import FIGURES, run_airfoil

PNG = b"\x89PNG\r\n\x1a\n"
SMALL = dict(topology="O", ni=81, nj=21, first_cell=1e-4, farfield=5)


def test_run_airfoil_writes_grid_report_and_pictures(tmp_path):
    said = []
    run = run_airfoil(naca("0012"), tmp_path / "o.cgns", "cgns", plot=tmp_path / "o.png", say=said.append, **SMALL)
    assert run.grid_file == tmp_path / "o.cgns" and run.report_file == tmp_path / "o-report.json"
    assert io.read_cgns(run.grid_file).blocks[0].points.shape == (81, 21, 2)
    report = json.loads(run.report_file.read_text())
    assert report["topology"] == "O" and report["points"] == [81, 21] and report["folded_cells"] == 0
    assert run.pictures == [tmp_path / "o.png", tmp_path / "o-wall.png"]
    assert all(p.read_bytes()[:8] == PNG for p in run.pictures)
    wrote = [line for line in said if line.startswith("wrote ")]
    assert wrote[0].startswith(f"wrote {tmp_path / 'o.cgns'}: 1 block(s), 81 x 21 points (O-grid, hyperbolic, ")
    assert wrote[1:] == [f"wrote {run.report_file}", f"wrote {tmp_path / 'o.png'} and {tmp_path / 'o-wall.png'}"]
    figures = [line.split()[0] for line in said if line.startswith("  ")]
    assert figures == list(FIGURES)
    assert [line for line in said if line.startswith("note: ")] == [f"note: {n}" for n in report["notes"]]


def test_max_growth_is_said_with_the_nj_it_set_and_quiet_by_default(tmp_path, capsys):
    said = []
    run = run_airfoil(naca("0012"), tmp_path / "g.x", "plot3d", max_growth=1.3, say=said.append,
                      **dict(SMALL, nj=None))
    nj = run.result.grid.index_shape[1]
    assert said[0] == f"--max-growth 1.3: nj = {nj}" and nj < 100
    run_airfoil(naca("0012"), tmp_path / "q.x", "plot3d-ascii", **SMALL)
    assert capsys.readouterr().out == ""  # no say: nothing printed
    assert (tmp_path / "q.x").exists() and (tmp_path / "q-report.json").exists()


def test_an_unconverged_elliptic_grid_writes_nothing(tmp_path):
    with pytest.raises(meshloom.MeshingError, match="did not converge.*after 2 iterations"):
        run_airfoil(naca("0012"), tmp_path / "u.x", "plot3d", method="elliptic", max_iterations=2, **SMALL)
    assert list(tmp_path.iterdir()) == []
