"""meshloom cascade (cli/cascade.py)."""

import json

import pytest

from meshloom import io
from meshloom.cli import main

PNG = b"\x89PNG\r\n\x1a\n"
CASCADE = ["cascade", "--naca", "0012", "--pitch", "1", "--stagger", "20", "--ni", "61", "--nj", "17"]


def test_cascade_command_writes_cgns_report_and_picture(tmp_path, capsys):
    out = tmp_path / "row.cgns"
    png = tmp_path / "row.png"
    assert main(["cascade", "--naca", "6412", "--pitch", "0.8", "--inlet-angle", "45", "--outlet-angle", "15",
                 "--ni", "121", "--nj", "33", "--first-cell", "2e-3", "-o", str(out), "--format", "cgns",
                 "--plot", str(png)]) == 0
    report = json.loads((tmp_path / "row-report.json").read_text())
    assert report["folded_cells"] == 0 and report["stagger_deg"] == 30 and report["periodic_max_mismatch"] <= 1e-15
    grid = io.read_cgns(out)
    assert grid.blocks[0].points.shape == (121, 33, 2)
    assert len(grid.connections) == 2 and all(c.translation is not None for c in grid.connections)
    assert {p.kind for p in grid.boundaries} == {"wall", "inflow", "outflow", "periodic"}
    assert png.read_bytes()[:8] == PNG
    wall = tmp_path / "row-wall.png"  # the zoom on blade 1's leading edge, as the airfoil command's
    assert wall.read_bytes()[:8] == PNG and wall.read_bytes() != png.read_bytes()
    assert f"wrote {png} and {wall}" in capsys.readouterr().out


def test_cascade_command_elliptic_writes_an_orthogonal_passage(tmp_path, capsys):
    out = tmp_path / "row.cgns"
    assert main(["cascade", "--naca", "6412", "--pitch", "0.8", "--inlet-angle", "45", "--outlet-angle", "15",
                 "--ni", "121", "--nj", "33", "--first-cell", "2e-3", "--method", "elliptic", "-o", str(out),
                 "--format", "cgns"]) == 0
    report = json.loads((tmp_path / "row-report.json").read_text())
    assert report["method"] == "elliptic" and report["converged"] and report["folded_cells"] == 0
    assert report["wall_orthogonality_max_deviation_deg"] < 0.05
    assert "elliptic" in capsys.readouterr().out
    assert io.read_cgns(out).blocks[0].points.shape == (121, 33, 2)


def test_cascade_command_plot3d_and_help(tmp_path, capsys):
    out = tmp_path / "row.x"
    assert main(["cascade", "--naca", "0012", "--pitch", "1", "--stagger", "20", "--ni", "101", "--nj", "25",
                 "-o", str(out)]) == 0
    assert io.read_plot3d(out)[0].points.shape == (101, 25, 2)
    with pytest.raises(SystemExit):
        main(["cascade", "--help"])
    text = capsys.readouterr().out
    for flag in ("--pitch", "--stagger", "--inlet-angle", "--outlet-angle", "--upstream", "--downstream",
                 "--first-cell", "--ni", "--nj", "chords", "deg"):
        assert flag in text


@pytest.mark.parametrize("args,message", [
    (["--naca", "0012", "--pitch", "0.05", "--stagger", "0"], "overlap"),
    (["--naca", "0012", "--pitch", "1"], "give a stagger angle"),
    (["--naca", "0012", "--pitch", "1", "--stagger", "95"], "between -90 and 90"),
    (["--pitch", "1", "--stagger", "0"], "exactly one of"),
    (["--naca", "0012", "--pitch", "0.9", "--stagger", "0", "--first-cell", "2"], "does not fit the passage"),
    (["--naca", "0012", "--pitch", "1", "--stagger", "0", "--tolerance", "1e-6"], "--tolerance applies to --method elliptic"),
    (["--naca", "0012", "--pitch", "1", "--stagger", "0", "--method", "elliptic", "--topology", "O"],
     "for H-type passages, not O"),
    (["--naca", "0012", "--pitch", "1", "--stagger", "0", "--ni", "61", "--nj", "21", "--method", "elliptic",
      "--max-iterations", "2"], "did not converge"),
])
def test_cascade_command_errors(tmp_path, capsys, args, message):
    assert main(["cascade", *args, "-o", str(tmp_path / "g.x")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "g.x").exists()  # nothing written, an unconverged grid included


@pytest.mark.parametrize("topology", ["O", "C"])
def test_cascade_command_o_and_c_topologies(tmp_path, capsys, topology):
    out = tmp_path / "row.cgns"
    assert main(["cascade", "--naca", "6412", "--pitch", "0.8", "--inlet-angle", "45", "--outlet-angle", "15",
                 "--topology", topology, "--ni", "121", "--nj", "33", "--first-cell", "2e-3", "-o", str(out),
                 "--format", "cgns", "--plot", str(tmp_path / "row.png")]) == 0
    report = json.loads((tmp_path / "row-report.json").read_text())
    assert report["folded_cells"] == 0 and report["topology"] == topology and len(report["points"]) == 2
    grid = io.read_cgns(out)
    assert len(grid.blocks) == 2 and {p.kind for p in grid.boundaries} == {"wall", "inflow", "outflow", "periodic"}
    assert (tmp_path / "row.png").read_bytes()[:8] == PNG


def test_negative_values_that_are_valid_build(tmp_path, capsys):
    out = tmp_path / "row.x"
    assert main(["cascade", "--naca", "0012", "--pitch", "1", "--stagger", "-3e1", "--ni", "101", "--nj", "25",
                 "--periodic-shift", "-2,3", "-o", str(out)]) == 0
    report = json.loads((tmp_path / "row-report.json").read_text())
    assert "stagger -30 deg" in capsys.readouterr().out and report["periodic_shift"] == [-2, 3]


def test_cascade_command_first_cell_from_y_plus(tmp_path, capsys):
    from meshloom.airfoil import first_cell_height

    out = tmp_path / "row.x"
    assert main([*CASCADE, "--ni", "101", "--nj", "25", "--y-plus", "5", "--reynolds", "1e6", "-o", str(out)]) == 0
    expected = first_cell_height(5, 1e6)
    assert f"first cell for y+ = 5 at Re = 1e+06: {expected:.3e} chords" in capsys.readouterr().out
    report = json.loads((tmp_path / "row-report.json").read_text())
    assert report["first_cell_requested"] == pytest.approx(expected, rel=1e-12)
    assert 1e-4 < expected < 2e-4 and report["first_cell_min"] == pytest.approx(expected, rel=0.05)
    # Another Reynolds number, another first cell: the option reaches the grid.
    assert main([*CASCADE, "--ni", "101", "--nj", "25", "--y-plus", "5", "--reynolds", "1e5", "-o", str(out)]) == 0
    assert json.loads((tmp_path / "row-report.json").read_text())["first_cell_requested"] == pytest.approx(
        first_cell_height(5, 1e5), rel=1e-12)

