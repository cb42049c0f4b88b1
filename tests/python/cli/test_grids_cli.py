"""meshloom example, build, quality and plot (cli/grids.py)."""

import json
from importlib import resources

import numpy as np
import pytest

from meshloom import io
from meshloom.cli import main

PNG = b"\x89PNG\r\n\x1a\n"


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


def test_build_honours_its_format_against_the_job_output_name(tmp_path, capsys):
    job = resources.files("meshloom") / "data" / "jobs" / "channel.toml"
    with resources.as_file(job) as path:
        assert main(["build", str(path), "-o", str(tmp_path), "--format", "vtm"]) == 0
    assert "note: writing channel.x as vtm" in capsys.readouterr().out
    assert (tmp_path / "channel.x").read_bytes()[:5] == b"<?xml"  # a VTK multiblock file, as asked


def test_a_format_against_the_ending_is_noted_once(tmp_path, capsys):
    assert main(["example", "two-ellipses", "-o", str(tmp_path / "e.x"), "--format", "vts"]) == 0
    out = capsys.readouterr().out
    assert out.count("note: writing e.x as vts") == 1
