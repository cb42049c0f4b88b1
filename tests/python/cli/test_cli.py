import json
import subprocess
import sys
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from meshloom import io
from meshloom.cli import main

PNG = b"\x89PNG\r\n\x1a\n"


def test_help_lists_the_commands():
    out = subprocess.run([sys.executable, "-m", "meshloom.cli", "--help"], capture_output=True, text=True, check=True)
    for command in ("build", "quality", "plot", "example", "demo"):
        assert command in out.stdout
    out = subprocess.run([sys.executable, "-m", "meshloom.cli", "plot", "--help"], capture_output=True, text=True,
                         check=True)
    assert "--metric" in out.stdout and "coordinate units" in out.stdout


def test_example_quality_and_plot(tmp_path, capsys):
    grid = tmp_path / "ellipses.x"
    assert main(["example", "two-ellipses", "-o", str(grid)]) == 0
    assert io.read_plot3d(grid)[0].points.shape == (41, 41, 2)
    capsys.readouterr()
    assert main(["quality", str(grid), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["block0"]["folded"] == 0
    assert main(["quality", str(grid)]) == 0
    assert "skew" in capsys.readouterr().out.lower()
    png = tmp_path / "ellipses.png"
    assert main(["plot", str(grid), "-o", str(png)]) == 0
    assert png.read_bytes()[:8] == PNG and png.stat().st_size > 20_000


def test_build_the_bundled_job(tmp_path, capsys):
    job = resources.files("meshloom") / "data" / "jobs" / "channel.toml"
    with resources.as_file(job) as path:
        assert main(["build", str(path), "-o", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "2 block(s), 1 connection(s)" in out
    blocks = io.read_plot3d(tmp_path / "channel.x")
    assert [b.points.shape for b in blocks] == [(61, 41, 2), (31, 41, 2)]
    # The bump block's wall grid: first cell 2e-3 high and orthogonal to the wall.
    wall, first = blocks[0].points[:, 0], blocks[0].points[:, 1]
    assert np.allclose(np.linalg.norm(first - wall, axis=1)[1:-1], 2e-3, rtol=1e-6)
    report = (tmp_path / "channel-quality.txt").read_text()
    assert "block 'bump'" in report and "block 'outlet'" in report
    assert (tmp_path / "channel.png").read_bytes()[:8] == PNG


@pytest.mark.parametrize("body,message", [
    ("[[block]]\nname='a'\nni=5\nnj=5\n[block.bottom]\ntype='line'\nfrom=[0,0]\nto=[1,0]\n", "missing side \\[right\\]"),
    ("[[block]]\nni=5\nnj=5\n[block.bottom]\ntype='parametric'\nx='__import__(\"os\")'\ny='t'\n"
     "[block.right]\n[block.top]\n[block.left]\n", "unknown name '__import__'"),
    ("[[block]]\nni=5\nnj=5\n[block.bottom]\ntype='helix'\n[block.right]\n[block.top]\n[block.left]\n", "unknown side type"),
    ("[[block]]\nmethod='example'\nexample='torus'\n", "unknown example 'torus'"),
    ("this is = = not toml", "not valid TOML"),
    ("[output]\nfile='x.x'\n", "no \\[\\[block\\]\\]"),
])
def test_bad_job_files_are_reported(tmp_path, capsys, body, message):
    job = tmp_path / "job.toml"
    job.write_text(body)
    assert main(["build", str(job), "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "error:" in err
    import re
    assert re.search(message, err), err


def test_quality_of_a_truncated_file_is_an_error(tmp_path, capsys):
    grid = tmp_path / "g.x"
    assert main(["example", "triangle", "-o", str(grid)]) == 0
    text = grid.read_text()
    grid.write_text(text[: len(text) // 2])
    assert main(["quality", str(grid)]) == 2
    assert "error" in capsys.readouterr().err


def test_demo_writes_every_case(tmp_path):
    assert main(["demo", "-o", str(tmp_path)]) == 0
    summary = (tmp_path / "summary.md").read_text()
    airfoils = ("naca0012-C", "naca0012-C-elliptic", "naca0012-C-layers", "naca4415-O", "naca0012-blunt-C",
                "naca0012-O", "naca0012-O-elliptic", "naca2412-H", "naca2412-H-elliptic", "naca23012-dat")
    cascades = ("cascade-6412", "cascade-6412-elliptic", "cascade-6412-axial", "cascade-6412-O", "cascade-6412-C",
                "cascade-6412-blunt-C", "cascade-6412-blunt-O", "cascade-6412-stagger30")
    layers = ("layers-ellipse", "layers-ellipse-eps0.25-undamped", "layers-ellipse-eps0", "layers-ellipse-eps1",
              "layers-corner", "layers-cavity-corner", "layers-naca0012")
    cuts = ("annulus-cut-dirichlet", "annulus-cut-periodic")
    grids = ("two-ellipses", "triangle", "annulus", "pseudo-rectangular", "curved-box", "sphere", "sphere-band",
             "ogive-body", "wing", "elliptic-cube", "elliptic-cylinder", "elliptic-sphere", "elliptic-annulus-2d",
             "elliptic-annulus-3d", "channel", *cuts, *airfoils, *cascades, *layers)
    for case in grids:
        assert f"| {case} |" in summary
        assert (tmp_path / f"{case}.png").read_bytes()[:8] == PNG
        assert (tmp_path / f"{case}.x").exists()
    # What the summary (and the README) says each kind of case writes.
    for case in airfoils + cascades:
        report = json.loads((tmp_path / f"{case}-report.json").read_text())
        assert report["folded_cells"] == 0, case
        assert (tmp_path / f"{case}-wall.png").read_bytes()[:8] == PNG
        assert io.read_cgns(tmp_path / f"{case}.cgns").blocks
    for case in layers + cuts + ("annulus",):
        assert (tmp_path / f"{case}-quality.txt").read_text().startswith(f"# {case}: ")
        assert io.read_grid(tmp_path / f"{case}.vts")[0].num_points > 0
    for case in layers + ("annulus",):
        assert (tmp_path / f"{case}-wall.png").read_bytes()[:8] == PNG
    ellipse = io.read_plot3d(tmp_path / "layers-ellipse.x")[0].points
    np.testing.assert_array_equal(ellipse[0], ellipse[-1])  # closed: the seam line repeated, as O-grids are
    assert json.loads((tmp_path / "cascade-6412-stagger30-report.json").read_text())["stagger_deg"] == 30
    for case in ("naca0012-O-elliptic", "naca2412-H-elliptic"):
        report = json.loads((tmp_path / f"{case}-report.json").read_text())
        assert report["method"] == "elliptic" and report["converged"] is True
        assert report["wall_orthogonality_max_deviation_deg"] < 0.5
    # The five-digit section through a Selig file, its first cell from y+ = 1 at Re = 6e6.
    from meshloom.airfoil import first_cell_height, naca
    from meshloom.io import read_airfoil

    foil = read_airfoil(tmp_path / "naca23012.dat")
    np.testing.assert_allclose(foil.points, naca("23012", n=161).points, atol=1e-11)
    assert (tmp_path / "naca23012.dat").read_text().splitlines()[1].split()[0].startswith("1.0")  # Selig: TE first
    report = json.loads((tmp_path / "naca23012-dat-report.json").read_text())
    first = first_cell_height(1.0, 6e6)
    assert report["first_cell_requested"] == pytest.approx(first, rel=1e-12)
    assert abs(report["first_cell_min"] / first - 1) < 0.01 and abs(report["first_cell_max"] / first - 1) < 0.01
    assert f"{first:.3g} chords, is first_cell_height(1, 6e+06)" in summary
    # Lecture 3.4: the held (Dirichlet) cut kinks the lines, the periodic one does not.
    held, periodic = (json.loads((tmp_path / f"{case}-report.json").read_text()) for case in cuts)
    assert held["converged"] and periodic["converged"]
    assert held["periodic_cut"] is False and periodic["periodic_cut"] is True
    assert periodic["kink_at_cut_deg"] < 1.5 * periodic["median_turn_elsewhere_deg"]
    assert held["kink_at_cut_deg"] > 3 * periodic["kink_at_cut_deg"]
    assert f"turn {held['kink_at_cut_deg']:.2f} deg where they cross it" in summary
    for case in cuts:
        assert (tmp_path / f"{case}-cut.png").read_bytes()[:8] == PNG
    for case in ("two-ellipses", "triangle", "annulus", "pseudo-rectangular", "curved-box", "channel"):
        assert (tmp_path / f"{case}-quality.txt").exists()
    grid_table, vessel_table = summary.split("| vessel case |")
    rows = [line.split("|") for line in grid_table.splitlines() if line.startswith("| ") and "points" not in line]
    assert len(rows) == len(grids) and all(int(r[3]) == 0 for r in rows)  # no folded cells anywhere
    vessels = [line.split("|") for line in vessel_table.splitlines()[2:] if line.startswith("| ")]
    assert [r[1].strip() for r in vessels] == ["vessel-tree", "vessel-kissing"]
    assert all(int(r[3]) == 0 for r in vessels)  # genus 0: the kissing branches were separated
    for case in ("vessel-tree", "vessel-kissing"):
        assert (tmp_path / f"{case}.png").read_bytes()[:8] == PNG
        assert (tmp_path / f"{case}-mip.png").read_bytes()[:8] == PNG
        report = json.loads((tmp_path / f"{case}-report.json").read_text())
        assert report["closed_manifold"] and report["genus"] == 0 and report["components"] == 1
        assert report["distance_to_truth"]["rms_voxel"] < 0.3
        assert (tmp_path / f"{case}.vtp").exists() and (tmp_path / f"{case}-image.truth.json").exists()
    assert Path(tmp_path / "curved-box.vts").exists() and Path(tmp_path / "channel.vtm").exists()
    report = json.loads((tmp_path / "naca0012-C-report.json").read_text())
    assert report["wall_orthogonality_max_deviation_deg"] < 0.5 and report["max_skew_deg"] < 8
    assert io.read_cgns(tmp_path / "naca0012-C.cgns").connections[0].name == "wake-cut"
    assert len(io.read_cgns(tmp_path / "cascade-6412.cgns").connections) == 2  # the periodic pairs
    shifted, axial = (json.loads((tmp_path / f"{case}-report.json").read_text())
                      for case in ("cascade-6412", "cascade-6412-axial"))
    assert shifted["periodic_shift"] != [0, 0] and axial["periodic_shift"] == [0, 0]
    assert shifted["max_skew_deg_outflow"] < axial["max_skew_deg_outflow"]
    smoothed = json.loads((tmp_path / "cascade-6412-elliptic-report.json").read_text())
    assert smoothed["converged"] and smoothed["wall_orthogonality_max_deviation_deg"] < 0.05
    assert (tmp_path / "elliptic-3d-wall.png").read_bytes()[:8] == PNG
    assert (tmp_path / "elliptic-3d-sliding.png").read_bytes()[:8] == PNG
    assert (tmp_path / "elliptic-3d-hold.png").read_bytes()[:8] == PNG
    assert (tmp_path / "elliptic-3d-mixed.png").read_bytes()[:8] == PNG
    for case in ("naca0012-C", "naca0012-C-elliptic"):  # boundary-layer close-ups
        for edge in ("le", "te"):
            assert (tmp_path / f"{case}-{edge}.png").read_bytes()[:8] == PNG
    su2 = (tmp_path / "naca0012-C.su2").read_text()
    assert su2.startswith("NDIME= 2") and "MARKER_TAG" in su2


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


@pytest.mark.parametrize("command", [["airfoil", "--naca", "0012", "--ni", "81", "--nj", "21"],
                                     ["cascade", "--naca", "0012", "--pitch", "1", "--stagger", "20", "--ni", "61",
                                      "--nj", "17"]])
@pytest.mark.parametrize("where", ["output", "plot"])
def test_an_unwritable_output_is_an_error_message_not_a_traceback(tmp_path, capsys, command, where):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder\n")
    out, png = tmp_path / "g.x", tmp_path / "g.png"
    if where == "output":
        out = blocker / "g.x"
    else:
        png = blocker / "g.png"
    assert main([*command, "-o", str(out), "--plot", str(png)]) == 2
    err = capsys.readouterr().err
    assert f"meshloom {command[0]}: error:" in err and "a-file" in err and "Traceback" not in err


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


def test_phantom_command_writes_image_and_truth(tmp_path, capsys):
    from meshloom.examples.phantoms import read_truth
    from meshloom.io import read_volume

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
    from meshloom.examples.phantoms import make_phantom
    from meshloom.image import connected_threshold
    from meshloom.io import read_volume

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
    from meshloom.examples.phantoms import make_phantom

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


@pytest.mark.parametrize("command,message", [
    (["airfoil", "--naca", "0012", "--first-cell", "-1e-5"], "first_cell must be positive, got -1e-05"),
    (["airfoil", "--naca", "0012", "--farfield", "-1.5e1"], "farfield must be positive, got -15"),
    (["airfoil", "--naca", "0012", "--first-cell", "-inf"], "first_cell must be positive, got -inf"),
    (["cascade", "--naca", "0012", "--stagger", "0", "--pitch", "-9e-1"], "pitch must be positive, got -0.9"),
    (["cascade", "--naca", "0012", "--stagger", "0", "--pitch", "1", "--first-cell", "-2E-3"],
     "first_cell must be positive, got -0.002"),
])
def test_negative_numbers_in_exponent_form_reach_the_commands_checks(tmp_path, capsys, command, message):
    # argparse alone takes "-1e-5" for an option: "expected one argument".
    assert main([*command, "-o", str(tmp_path / "g.x")]) == 2
    err = capsys.readouterr().err
    assert message in err and "expected one argument" not in err


def test_negative_values_that_are_valid_build(tmp_path, capsys):
    out = tmp_path / "row.x"
    assert main(["cascade", "--naca", "0012", "--pitch", "1", "--stagger", "-3e1", "--ni", "101", "--nj", "25",
                 "--periodic-shift", "-2,3", "-o", str(out)]) == 0
    report = json.loads((tmp_path / "row-report.json").read_text())
    assert "stagger -30 deg" in capsys.readouterr().out and report["periodic_shift"] == [-2, 3]


def test_negative_rewriting_follows_the_named_command_only():
    # phantom --seed takes one integer, segment and surface --seed three coordinates (mm, often
    # negative): the latter must reach argparse as given.
    from meshloom.cli import _negative_values, build_parser

    parser = build_parser()
    argv = ["segment", "img.nii", "--seed", "-12.5", "30", "4", "-o", "m.nii.gz"]
    assert _negative_values(parser, argv) == argv
    assert parser.parse_args(argv).seed == [[-12.5, 30.0, 4.0]]
    assert _negative_values(parser, ["phantom", "--seed", "-1e3", "-o", "p.nii"])[1] == "--seed=-1e3"
    assert _negative_values(parser, ["airfoil", "--first-cell", "-1e-5"])[1:] == ["--first-cell=-1e-5"]


def test_an_elliptic_solve_stalled_at_its_round_off_floor_names_a_tolerance_that_can_be_met(tmp_path, capsys):
    out = tmp_path / "o.x"
    assert main(["airfoil", "--naca", "0012", "--topology", "O", "--ni", "176", "--nj", "70", "--first-cell", "1e-9",
                 "--method", "elliptic", "--max-iterations", "150", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "round-off floor" in err and "give --tolerance" in err and "--max-iterations" not in err
    assert not out.exists()


def test_python_dash_m_meshloom_runs_the_command(tmp_path):
    run = [sys.executable, "-m", "meshloom"]
    version = subprocess.run([*run, "--version"], capture_output=True, text=True)
    assert version.returncode == 0 and version.stdout.startswith("meshloom ")
    helped = subprocess.run([*run, "cascade", "--help"], capture_output=True, text=True)
    assert helped.returncode == 0 and "usage: meshloom cascade" in helped.stdout and "--y-plus" in helped.stdout
    out = tmp_path / "e.x"
    built = subprocess.run([*run, "example", "triangle", "-o", str(out)], capture_output=True, text=True)
    assert built.returncode == 0 and io.read_plot3d(out)[0].num_points > 0
    failed = subprocess.run([*run, "airfoil", "--naca", "00x2", "-o", str(tmp_path / "g.x")], capture_output=True,
                            text=True)
    assert failed.returncode == 2 and "meshloom airfoil: error:" in failed.stderr and "NACA" in failed.stderr
    refused = subprocess.run([*run, "airfoil", "--topology", "Q"], capture_output=True, text=True)
    assert refused.returncode == 2 and "invalid choice" in refused.stderr  # argparse's exit code passes too


AIRFOIL = ["airfoil", "--naca", "0012", "--topology", "O", "--ni", "81", "--nj", "21", "--first-cell", "1e-4",
           "--farfield", "5"]
CASCADE = ["cascade", "--naca", "0012", "--pitch", "1", "--stagger", "20", "--ni", "61", "--nj", "17"]


def _is_text(path) -> bool:
    return all(c in b"0123456789+-.eE \t\r\n" for c in path.read_bytes()[:2000])


@pytest.mark.parametrize("command,name,check", [
    (AIRFOIL, "g.cgns", lambda p: io.read_cgns(p).blocks[0].points.shape == (81, 21, 2)),
    (AIRFOIL, "g.CGNS", lambda p: io.read_cgns(p).blocks[0].points.shape == (81, 21, 2)),
    (AIRFOIL, "g.su2", lambda p: p.read_text().startswith("NDIME= 2")),
    (AIRFOIL, "g.vts", lambda p: io.read_grid(p)[0].points.shape == (81, 21, 2)),
    (AIRFOIL, "g.xyz", lambda p: _is_text(p) and io.read_plot3d(p)[0].points.shape == (81, 21, 2)),
    (AIRFOIL, "g.grid", lambda p: _is_text(p) and io.read_plot3d(p)[0].points.shape == (81, 21, 2)),
    (CASCADE, "row.cgns", lambda p: len(io.read_cgns(p).connections) == 2),
    (CASCADE, "row.su2", lambda p: p.read_text().startswith("NDIME= 2") and "MARKER_TAG= periodic_upper" in p.read_text()),
    (CASCADE, "row.p3d", lambda p: _is_text(p) and io.read_plot3d(p)[0].points.shape == (61, 17, 2)),
    (["example", "triangle"], "t.vtm", lambda p: len(io.read_grid(p)) == 1),
    (["example", "triangle"], "t.g", lambda p: _is_text(p) and len(io.read_plot3d(p)) == 1),
])
def test_the_file_name_sets_the_format(tmp_path, capsys, command, name, check):
    out = tmp_path / name
    assert main([*command, "-o", str(out)]) == 0
    assert check(out)


@pytest.mark.parametrize("command,name,fmt", [(AIRFOIL, "g.x", "plot3d"), (AIRFOIL, "g.p3d", "plot3d"),
                                              (CASCADE, "row.x", "plot3d"), (AIRFOIL, "g.grid", "cgns"),
                                              (["example", "triangle"], "t.xyz", "plot3d")])
def test_a_format_that_fits_the_name_is_used(tmp_path, capsys, command, name, fmt):
    out = tmp_path / name
    assert main([*command, "-o", str(out), "--format", fmt]) == 0
    if fmt == "plot3d":
        assert not _is_text(out) and io.read_plot3d(out)[0].num_points > 0  # unformatted, as asked
    else:
        assert io.read_cgns(out).blocks[0].points.shape == (81, 21, 2)  # an unknown ending: --format says


@pytest.mark.parametrize("command,name,message", [
    (CASCADE, "row.vts", "cannot write row.vts: .vts is vts, which this command does not write"),
    (["example", "triangle"], "t.cgns", "cannot write t.cgns: .cgns is cgns"),
])
def test_an_ending_the_command_cannot_write_is_refused_before_the_work(tmp_path, capsys, command, name, message):
    out = tmp_path / name
    assert main([*command, "-o", str(out)]) == 2
    captured = capsys.readouterr()
    assert message in captured.err
    assert "wrote" not in captured.out and not list(tmp_path.iterdir())  # nothing built, nothing written


@pytest.mark.parametrize("command,name,fmt,check", [
    # The issue's own command: -o grid.x --format plot3d-ascii|plot3d|cgns|su2.
    (AIRFOIL, "grid.x", "cgns", lambda p: io.read_cgns(p).blocks[0].points.shape == (81, 21, 2)),
    (AIRFOIL, "grid.x", "su2", lambda p: p.read_text().startswith("NDIME= 2")),
    (AIRFOIL, "g.cgns", "plot3d-ascii", lambda p: _is_text(p) and io.read_plot3d(p)[0].points.shape == (81, 21, 2)),
    (CASCADE, "row.cgns", "su2", lambda p: p.read_text().startswith("NDIME= 2")),
])
def test_a_format_given_is_used_with_a_note_when_the_ending_says_otherwise(tmp_path, capsys, command, name, fmt,
                                                                           check):
    out = tmp_path / name
    assert main([*command, "-o", str(out), "--format", fmt]) == 0
    assert f"note: writing {name} as {fmt}, as --format says" in capsys.readouterr().out
    assert check(out)


def test_build_honours_its_format_against_the_job_output_name(tmp_path, capsys):
    job = resources.files("meshloom") / "data" / "jobs" / "channel.toml"
    with resources.as_file(job) as path:
        assert main(["build", str(path), "-o", str(tmp_path), "--format", "vtm"]) == 0
    assert "note: writing channel.x as vtm" in capsys.readouterr().out
    assert (tmp_path / "channel.x").read_bytes()[:5] == b"<?xml"  # a VTK multiblock file, as asked


def test_formats_and_help_name_the_same_choices(capsys):
    from meshloom.cli import AIRFOIL_FORMATS, CASCADE_FORMATS, build_parser

    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command").choices
    for name, formats in (("airfoil", AIRFOIL_FORMATS), ("cascade", CASCADE_FORMATS)):
        action = next(a for a in commands[name]._actions if a.dest == "format")
        assert tuple(action.choices) == formats and action.default is None  # the name decides by default
        assert ".cgns cgns" in action.help and "used as given" in action.help
    # The --format names are a contract: scripts pass them.
    assert AIRFOIL_FORMATS == ("plot3d-ascii", "plot3d", "vts", "cgns", "su2")
    assert CASCADE_FORMATS == ("plot3d-ascii", "plot3d", "cgns", "su2")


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


@pytest.mark.parametrize("command", [AIRFOIL, CASCADE])
@pytest.mark.parametrize("args,message", [
    (["--y-plus", "1"], "--y-plus needs --reynolds"),
    (["--reynolds", "1e6"], "--reynolds goes with --y-plus"),
    (["--y-plus", "1", "--reynolds", "1e6", "--first-cell", "1e-4"], "give --first-cell or --y-plus"),
    (["--y-plus", "-1", "--reynolds", "1e6"], "y_plus must be positive, got -1"),
    (["--y-plus", "1", "--reynolds", "0"], "reynolds must be positive, got 0"),
])
def test_y_plus_errors(tmp_path, capsys, command, args, message):
    base = [a for a in command if a not in ("--first-cell", "1e-4")]
    assert main([*base, *args, "-o", str(tmp_path / "g.x")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "g.x").exists()


def test_cut_kink_measures_the_turn_across_an_o_grid_cut():
    from meshloom.examples import tfi as examples
    from meshloom.structured.quality import cut_kink

    ring = examples.annulus(65, 9).points
    kink, typical = cut_kink(ring)
    assert kink == pytest.approx(360 / 64, rel=1e-6) and typical == pytest.approx(360 / 64, rel=1e-6)
    bent = ring.copy()
    bent[0, 1:-1] = bent[-1, 1:-1] = 1.03 * bent[0, 1:-1]  # the cut points moved outward: a kink there only
    kink, typical = cut_kink(bent)
    assert kink > 3 * typical and typical == pytest.approx(360 / 64, rel=1e-6)
