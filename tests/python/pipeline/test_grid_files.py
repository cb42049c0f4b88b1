"""Structured grids to files (pipeline/grid_files.py): every format, the quality report, the JSON
report, the refusal of an unconverged elliptic grid, and what ``meshloom example`` writes."""
import json

import numpy as np
import pytest

import meshloom
from meshloom import io
from meshloom.examples import tfi
from meshloom.pipeline.grid_files import (GridRun, quality_text, refuse_unconverged, say_figures, write_example,
                                          write_grid_file, write_report, write_with_report)
from meshloom.structured.multiblock import MultiBlockGrid

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def two_blocks():
    left = tfi.triangle(11, 9)
    right = tfi.triangle(11, 9, vertices=((1.0, 0.0), (2.0, 0.0), (1.4, 0.8)))
    left.name, right.name = "left", "right"
    return [left, right]


@pytest.mark.parametrize("fmt,name", [("plot3d-ascii", "g.x"), ("plot3d", "g.x"), ("vtm", "g.vtm")])
def test_blocks_round_trip_through_the_point_formats(tmp_path, two_blocks, fmt, name):
    path = write_grid_file(two_blocks, tmp_path / "sub" / name, fmt)  # the folder is made
    assert path == tmp_path / "sub" / name
    back = io.read_grid(path)
    assert len(back) == 2
    for a, b in zip(back, two_blocks):
        np.testing.assert_allclose(a.points, b.points, atol=1e-12 if fmt != "plot3d-ascii" else 1e-9)
    head = path.read_bytes()[:2000]
    if fmt == "vtm":
        assert head.startswith(b"<?xml")
    else:  # formatted or unformatted, as named
        assert all(c in b"0123456789+-.eE \t\r\n" for c in head) == (fmt == "plot3d-ascii")


def test_a_single_block_as_vts_and_several_refused(tmp_path, two_blocks):
    path = write_grid_file(two_blocks[:1], tmp_path / "g.vts", "vts")
    assert io.read_grid(path)[0].points.shape == two_blocks[0].points.shape
    with pytest.raises(meshloom.InputError, match=".vts holds one block, this grid has 2: use cgns, su2 or plot3d"):
        write_grid_file(MultiBlockGrid(two_blocks), tmp_path / "h.vts", "vts")
    with pytest.raises(meshloom.InputError, match="unknown format 'stl'"):
        write_grid_file(two_blocks, tmp_path / "g.stl", "stl")


def test_a_list_of_blocks_is_written_as_cgns_and_su2(tmp_path, two_blocks):
    cgns = write_grid_file(two_blocks, tmp_path / "g.cgns", "cgns")
    assert [b.name for b in io.read_cgns(cgns).blocks] == ["left", "right"]
    su2 = write_grid_file(MultiBlockGrid(two_blocks), tmp_path / "g.su2", "su2")
    assert su2.read_text().startswith("NDIME= 2")


def test_quality_text_has_a_table_per_block(two_blocks):
    text = quality_text(two_blocks, "g.x")
    assert text.startswith("# quality of g.x\n") and text.endswith("\n")
    assert "## block 'left' (11 x 9 points)" in text and "## block 'right' (11 x 9 points)" in text


def test_an_unconverged_elliptic_grid_is_refused_with_what_to_change():
    refuse_unconverged({"converged": None}, 1e-8)  # no elliptic solve
    refuse_unconverged({"converged": True}, 1e-8)
    stalled = {"converged": False, "elliptic_residual": 3e-3, "elliptic_iterations": 2, "elliptic_residual_floor": None}
    with pytest.raises(meshloom.MeshingError, match="after 2 iterations .tolerance 1e-08.; nothing written: give more "
                                                    "--max-iterations or a looser --tolerance"):
        refuse_unconverged(stalled, 1e-8)
    at_floor = dict(stalled, elliptic_residual=2e-8, elliptic_residual_floor=1.5e-8)
    with pytest.raises(meshloom.MeshingError, match="below this grid's round-off floor .1.5e-08.: give --tolerance"):
        refuse_unconverged(at_floor, 1e-9)


def test_figures_and_the_json_report(tmp_path):
    said = []
    say_figures({"a": 1.23456, "b": None, "c": 7}, ("a", "b", "c"), 4, said.append)
    assert said == ["  a    1.235", "  c    7"]  # no line for a figure the grid does not have
    path = write_report({"x": [1, 2], "note": "n"}, tmp_path / "grid.cgns")
    assert path == tmp_path / "grid-report.json"
    assert json.loads(path.read_text()) == {"x": [1, 2], "note": "n"} and path.read_text().endswith("}\n")


def test_write_with_report_says_notes_writes_and_says_figures_in_order(tmp_path, two_blocks):
    said = []
    report = {"notes": ["first", "second"], "converged": None, "folded_cells": 0, "max_skew_deg": None}
    out, report_file = write_with_report(two_blocks, report, tmp_path / "g.x", "plot3d-ascii", tolerance=1e-8,
                                         headline="wrote it", figures=("folded_cells", "max_skew_deg"), width=12,
                                         say=said.append)
    assert (out, report_file) == (tmp_path / "g.x", tmp_path / "g-report.json")
    assert said == ["note: first", "note: second", "wrote it", "  folded_cells 0", f"wrote {report_file}"]
    unconverged = dict(report, converged=False, elliptic_residual=1e-2, elliptic_iterations=3)
    said.clear()
    with pytest.raises(meshloom.MeshingError, match="nothing written"):
        write_with_report(two_blocks, unconverged, tmp_path / "u.x", "plot3d", tolerance=1e-8, headline="no",
                          figures=(), width=1, say=said.append)
    assert said == ["note: first", "note: second"] and not (tmp_path / "u.x").exists()


def test_write_example_writes_the_grid_and_its_picture(tmp_path):
    grid = tfi.triangle(11, 9)
    said = []
    run = write_example(grid, tmp_path / "t.vts", "vts", plot=tmp_path / "t.png", say=said.append)
    assert isinstance(run, GridRun) and run.result is grid and run.report_file is None
    assert run.grid_file == tmp_path / "t.vts" and run.pictures == [tmp_path / "t.png"]
    assert run.pictures[0].read_bytes()[:8] == PNG
    assert said == [f"wrote {tmp_path / 't.vts'}: {grid}", f"wrote {tmp_path / 't.png'}"]
    quiet = write_example(grid, tmp_path / "q.x", "plot3d-ascii")  # say: None keeps it quiet
    assert quiet.pictures == [] and io.read_plot3d(quiet.grid_file)[0].points.shape == (11, 9, 2)
