"""meshloom airfoil (cli/airfoil.py)."""

import json

import pytest

from meshloom import io
from meshloom.airfoil import elliptic_smoothing
from meshloom.cli import main

PNG = b"\x89PNG\r\n\x1a\n"


def test_airfoil_command_writes_grid_report_and_pictures(tmp_path, capsys):
    out = tmp_path / "n0012.x"
    png = tmp_path / "n0012.png"
    assert main(["airfoil", "--naca", "0012", "--topology", "C", "--ni", "200", "--nj", "60",
                 "--first-cell", "1e-5", "--farfield", "12", "-o", str(out), "--plot", str(png)]) == 0
    report = json.loads((tmp_path / "n0012-report.json").read_text())
    assert report["folded_cells"] == 0 and report["points"] == [200, 60]
    assert io.read_plot3d(out)[0].points.shape == (200, 60, 2)
    assert png.read_bytes()[:8] == PNG and (tmp_path / "n0012-wall.png").exists()


def test_airfoil_command_from_a_file_and_y_plus(tmp_path, capsys):
    from meshloom.airfoil import naca
    from meshloom.io import write_airfoil

    dat = tmp_path / "foil.dat"
    write_airfoil(dat, naca("2412", n=121))
    out = tmp_path / "foil.x"
    assert main(["airfoil", "--airfoil", str(dat), "--y-plus", "1", "--reynolds", "6e6", "--ni", "200",
                 "--nj", "60", "-o", str(out)]) == 0
    assert "first cell for y+ = 1" in capsys.readouterr().out
    report = json.loads((tmp_path / "foil-report.json").read_text())
    assert 1e-6 < report["first_cell_requested"] < 1e-5


def test_airfoil_command_max_growth_sets_nj(tmp_path, capsys):
    out = tmp_path / "g.x"
    assert main(["airfoil", "--naca", "0012", "--ni", "200", "--first-cell", "1e-5", "--farfield", "12",
                 "--max-growth", "1.2", "-o", str(out)]) == 0
    report = json.loads((tmp_path / "g-report.json").read_text())
    nj = report["points"][1]
    assert f"nj = {nj}" in capsys.readouterr().out and nj < 100
    assert report["max_normal_growth"] <= 0.2


@pytest.mark.parametrize("args,message", [
    (["--naca", "0012", "--airfoil", "x.dat"], "exactly one of"),
    (["--naca", "00x2"], "NACA"),
    (["--naca", "0012", "--y-plus", "1"], "needs --reynolds"),
    (["--naca", "0012", "--blunt-te", "--topology", "H"], "blunt one"),
    (["--naca", "0012", "--farfield", "1e-6"], "farfield 1e-06 chords lies inside or at the body"),
])
def test_airfoil_command_errors(tmp_path, capsys, args, message):
    assert main(["airfoil", *args, "-o", str(tmp_path / "g.x")]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize("args,message", [
    (["--farfield", "inf"], "farfield must be positive, got inf"),  # was "geometric: length must be positive"
    (["--first-cell", "nan"], "first_cell must be positive, got nan"),
])
def test_airfoil_command_names_the_bad_number(tmp_path, capsys, args, message):
    assert main(["airfoil", "--naca", "0012", "--ni", "81", "--nj", "21", *args, "-o", str(tmp_path / "g.x")]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize("args,blocks", [
    (["--topology", "C", "--method", "layers"], 1),
    (["--topology", "O", "--method", "layers"], 1),
    (["--topology", "H"], 2),
    (["--topology", "C", "--blunt-te"], 2),
    (["--topology", "C", "--blunt-te", "--method", "layers"], 2),
])
def test_airfoil_command_new_topologies_and_layers_write_cgns(tmp_path, capsys, args, blocks):
    out = tmp_path / "g.cgns"
    assert main(["airfoil", "--naca", "0012", *args, "--ni", "161", "--nj", "41", "--first-cell", "1e-4",
                 "--farfield", "10", "-o", str(out), "--format", "cgns"]) == 0
    report = json.loads((tmp_path / "g-report.json").read_text())
    assert report["folded_cells"] == 0 and len(report["blocks"]) == blocks
    grid = io.read_cgns(out)
    assert len(grid.blocks) == blocks
    grid.check()  # the cuts and interfaces coincide after the round trip
    assert {"wall", "farfield"} <= {p.kind for p in grid.boundaries}


def test_airfoil_h_grid_as_su2_and_a_single_block_format_refused(tmp_path, capsys):
    out = tmp_path / "h.su2"
    assert main(["airfoil", "--naca", "0012", "--topology", "H", "--ni", "121", "--nj", "31", "--first-cell", "1e-4",
                 "--farfield", "8", "-o", str(out), "--format", "su2"]) == 0
    printed = capsys.readouterr().out
    assert "(H-grid, tfi," in printed and "does not apply" in printed  # not "hyperbolic": the blocks are TFI
    assert json.loads((tmp_path / "h-report.json").read_text())["method"] == "tfi"
    text = out.read_text()
    assert "NZONE" not in text and "MARKER_TAG= wall" in text and "MARKER_TAG= farfield" in text
    assert "2 block(s), 121 x 31 + 121 x 31 points" in printed
    assert main(["airfoil", "--naca", "0012", "--topology", "H", "--ni", "121", "--nj", "31", "--first-cell", "1e-4",
                 "--farfield", "8", "-o", str(tmp_path / "h.vts"), "--format", "vts"]) == 2
    assert ".vts holds one block" in capsys.readouterr().err


def test_airfoil_command_refuses_an_unconverged_elliptic_grid(tmp_path, capsys):
    base = ["airfoil", "--naca", "0012", "--ni", "121", "--nj", "31", "--first-cell", "1e-4", "--farfield", "8",
            "--method", "elliptic"]
    out = tmp_path / "g.x"
    assert main([*base, "--max-iterations", "2", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "did not converge: relative residual" in err and "after 2 iterations" in err
    assert "--max-iterations" in err and "--tolerance" in err
    assert not out.exists() and not (tmp_path / "g-report.json").exists()
    assert main([*base, "--max-iterations", "2", "--tolerance", "0.5", "-o", str(out)]) == 0  # loose enough
    report = json.loads((tmp_path / "g-report.json").read_text())
    assert report["converged"] is True and report["elliptic_residual"] <= 0.5 and out.exists()
    assert main(["airfoil", "--naca", "0012", "--tolerance", "1e-6", "-o", str(out)]) == 2
    assert "--tolerance applies to --method elliptic" in capsys.readouterr().err


def test_airfoil_command_notes_a_first_cell_off_the_request(tmp_path, capsys):
    assert main(["airfoil", "--naca", "0012", "--topology", "O", "--method", "layers", "--ni", "201", "--nj", "60",
                 "--first-cell", "1e-5", "--farfield", "10", "-o", str(tmp_path / "o.x")]) == 0
    report = json.loads((tmp_path / "o-report.json").read_text())
    assert report["first_cell_max"] > 1.01e-5
    assert "note: the first cell misses the requested 1e-05 chords by more than 1 %" in capsys.readouterr().out


def test_an_elliptic_solve_stalled_at_its_round_off_floor_names_a_tolerance_that_can_be_met(tmp_path, capsys):
    out = tmp_path / "o.x"
    assert main(["airfoil", "--naca", "0012", "--topology", "O", "--ni", "176", "--nj", "70", "--first-cell", "1e-9",
                 "--method", "elliptic", "--max-iterations", "150", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "round-off floor" in err and "give --tolerance" in err and "--max-iterations" not in err
    assert not out.exists()


def test_cli_passes_the_interior_control_to_the_elliptic_solve(tmp_path, monkeypatch):
    seen = []
    solve = elliptic_smoothing.elliptic  # C- and O-grids are solved there

    def recording(*args, **kwargs):
        # Records the choice, then solves with the one that works around an airfoil (the
        # other two fold there), so that every run gets to write its grid.
        seen.append(kwargs["interior_control"])
        return solve(*args, **{**kwargs, "interior_control": "initial"})

    monkeypatch.setattr(elliptic_smoothing, "elliptic", recording)
    base = ["airfoil", "--naca", "0012", "--ni", "120", "--nj", "30", "--first-cell", "1e-4", "--farfield", "8",
            "--method", "elliptic"]
    assert main([*base, "-o", str(tmp_path / "a.x")]) == 0
    for choice in ("initial", "thomas-middlecoff", "none"):
        assert main([*base, "--interior-control", choice, "-o", str(tmp_path / f"{choice}.x")]) == 0
    assert seen == ["initial", "initial", "thomas-middlecoff", "none"]


def test_cli_interior_control_errors(tmp_path, capsys):
    out = str(tmp_path / "g.x")
    assert main(["airfoil", "--naca", "0012", "--interior-control", "none", "-o", out]) == 2
    assert "applies to --method elliptic" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["airfoil", "--naca", "0012", "--method", "elliptic", "--interior-control", "tm", "-o", out])
    assert "invalid choice: 'tm'" in capsys.readouterr().err


def test_cli_help_describes_the_interior_control(capsys):
    with pytest.raises(SystemExit):
        main(["airfoil", "--help"])
    out = capsys.readouterr().out
    assert "--interior-control" in out and "thomas-middlecoff" in out
