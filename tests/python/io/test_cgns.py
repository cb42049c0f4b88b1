"""CGNS round trips through Debian's libcgns, and cgnscheck's verdict on the files we write."""
import os
import re

import numpy as np
import pytest

import meshloom
from meshloom import _core
from meshloom.examples import tfi as examples
from meshloom.io import cgns_boundary_names, read_cgns, read_grid, write_cgns, write_grid
from meshloom.structured import BoundaryPatch, Connection, MultiBlockGrid, StructuredGrid, find_connections


def two_blocks():
    g = examples.two_ellipses(21, 11).points
    a, b = StructuredGrid(g[:9].copy(), name="upstream"), StructuredGrid(g[8:, ::-1].copy(), name="downstream")
    [cut] = [c for c in find_connections([a, b]) if c.face_a == "imax"]
    cut.name = "interface"
    patches = [BoundaryPatch(0, "jmin", "wall", "body"), BoundaryPatch(1, "jmax", "wall", "body"),
               BoundaryPatch(0, "imin", "inflow"), BoundaryPatch(1, "imax", "outflow", "exit", range=(2, 8)),
               BoundaryPatch(0, "jmax", "farfield", range=(0, 4)), BoundaryPatch(0, "jmax", "symmetry", range=(4, 8))]
    return MultiBlockGrid([a, b], [cut], patches)


def same_patches(written: MultiBlockGrid, read):
    """The patches come back where they were, of their kind and with their own labels (not the
    BC_t names, which only the raw records hold), zone by zone in the written order."""
    key = lambda p: (p.block, p.face, p.kind, p.label, p.range)  # noqa: E731
    assert [key(p) for p in read] == sorted(map(key, written.boundaries), key=lambda k: k[0])


def test_two_blocks_round_trip(tmp_path, cgnscheck):
    grid = two_blocks()
    assert grid.connections[0].transform == (-1,)  # the second block runs backwards along the cut
    path = tmp_path / "two.cgns"
    write_cgns(path, grid)
    assert os.listdir(tmp_path) == ["two.cgns"]  # the temporary file was renamed
    back = read_cgns(path)
    assert [b.name for b in back.blocks] == ["upstream", "downstream"]
    for a, b in zip(grid.blocks, back.blocks):
        assert b.points.shape == a.points.shape
        np.testing.assert_array_equal(b.points, a.points)
    assert back.connections == grid.connections
    same_patches(grid, back.boundaries)
    back.check()
    out = cgnscheck(path)
    assert 'checking 1to1 connectivity "interface"' in out and 'checking family "wall"' in out
    assert 'checking family "body"' not in out  # the families are the kinds, not the patch names


def test_o_grid_branch_cut_connects_a_zone_to_itself(tmp_path, cgnscheck):
    ring = examples.annulus(33, 9)
    cuts = [c for c in find_connections([ring]) if {c.face_a, c.face_b} == {"imin", "imax"}]
    grid = MultiBlockGrid([ring], cuts, [BoundaryPatch(0, "jmin", "wall"), BoundaryPatch(0, "jmax", "farfield")])
    path = tmp_path / "ring.cgns"
    write_cgns(path, grid)
    back = read_cgns(path)
    np.testing.assert_array_equal(back.blocks[0].points, ring.points)
    [cut] = back.connections  # the second record of the same cut is not a second connection
    assert (cut.block_a, cut.face_a, cut.block_b, cut.face_b, cut.transform) == (0, "imin", 0, "imax", (1,))
    same_patches(grid, back.boundaries)
    assert back.mismatch(cut) < 1e-12
    assert "conn1_rev" in cgnscheck(path)


def c_grid(ni=13, nj=5, wake=3):
    """A block whose jmin edge folds back on itself for `wake` points at each end (a wake cut)."""
    m = (ni - 1) / 2
    i, j = np.meshgrid(np.arange(ni, dtype=float), np.linspace(0, 1, nj), indexing="ij")
    x = np.abs(i - m) * (1 - j) + (i - m) * j
    return StructuredGrid(np.stack([x, 2 * j + 0.01 * i * j], axis=-1), name="c-grid")


def test_c_grid_wake_cut_and_wall_share_a_face(tmp_path, cgnscheck):
    block, ni = c_grid(), 13
    wake = Connection(0, "jmin", 0, "jmin", (-1,), "wake", range_a=(0, 2), range_b=(ni - 3, ni - 1))
    wall = BoundaryPatch(0, "jmin", "wall", "airfoil", range=(2, ni - 3))
    grid = MultiBlockGrid([block], [wake], [wall, BoundaryPatch(0, "jmax", "farfield")])
    grid.check()
    path = tmp_path / "c.cgns"
    write_cgns(path, grid)
    back = read_cgns(path)
    assert back.connections == [wake]
    same_patches(grid, back.boundaries)
    cgnscheck(path)


def test_periodic_pair_keeps_its_translation(tmp_path, cgnscheck):
    pitch = 0.7  # not exact in float32, which is how CGNS stores the translation
    i, j = np.meshgrid(np.linspace(0, 1, 6), np.linspace(0, 1, 4), indexing="ij")
    block = StructuredGrid(np.stack([2 * j + 0.3 * np.sin(np.pi * i), pitch * i], axis=-1), name="passage")
    link = Connection(0, "imin", 0, "imax", (1,), "periodic", translation=(0.0, pitch))
    patches = [BoundaryPatch(0, "imin", "periodic", "periodic_lower"),
               BoundaryPatch(0, "imax", "periodic", "periodic_upper"),
               BoundaryPatch(0, "jmin", "inflow"), BoundaryPatch(0, "jmax", "outflow")]
    grid = MultiBlockGrid([block], [link], patches)
    path = tmp_path / "cascade.cgns"
    write_cgns(path, grid)
    back = read_cgns(path)
    [got] = back.connections
    assert got.translation is not None and abs(float(np.float32(pitch)) - pitch) > 1e-9
    np.testing.assert_allclose(got.translation, (0.0, pitch), rtol=0, atol=1e-14)
    back.check()
    same_patches(grid, back.boundaries)
    assert len(back.merged().points) == 6 * 4  # periodic sides stay separate points
    cgnscheck(path)


def test_3d_blocks_round_trip(tmp_path, cgnscheck):
    box = examples.curved_box(9, 7, 5).points
    a, b = StructuredGrid(box[:5], name="a"), StructuredGrid(box[4:, ::-1].copy(), name="b")
    cuts = [c for c in find_connections([a, b]) if c.face_a == "imax"]
    patch = BoundaryPatch(1, "kmin", "wall", "floor", range=((1, 3), (2, 6)))
    grid = MultiBlockGrid([a, b], cuts, [patch, BoundaryPatch(0, "imin", "inflow")])
    path = tmp_path / "box.cgns"
    write_cgns(path, grid)
    back = read_cgns(path)
    for x, y in zip(grid.blocks, back.blocks):
        np.testing.assert_array_equal(y.points, x.points)
    assert [(c.face_a, c.face_b, c.transform) for c in back.connections] == [("imax", "imin", (-1, 2))]
    same_patches(grid, back.boundaries)
    back.check()
    cgnscheck(path)


def test_registry_and_plain_blocks(tmp_path):
    blocks = [examples.triangle(9, 7), examples.triangle(9, 7)]  # same names are made unique
    path = tmp_path / "plain.cgns"
    write_grid(path, blocks)
    back = read_grid(path)
    assert [b.name for b in back] == ["triangle", "triangle_1"]
    np.testing.assert_array_equal(back[1].points, blocks[1].points)
    surface = StructuredGrid(np.concatenate([blocks[0].points, np.ones((9, 7, 1))], axis=-1), name="lifted")
    write_cgns(path, [blocks[0], surface])  # planar beside surface: z = 0 for the planar block
    back = read_cgns(path)
    assert back.blocks[0].dim == 3 and np.all(back.blocks[0].points[..., 2] == 0)


def test_bad_inputs_raise_input_error(tmp_path):
    grid = two_blocks()
    with pytest.raises(meshloom.InputError, match="unknown boundary kind 'wal'"):
        BoundaryPatch(0, "jmin", "wal")
    with pytest.raises(meshloom.InputError, match=r"range \(3, 12\) along index i is outside face jmin"):
        write_cgns(tmp_path / "x.cgns", grid, boundaries=[BoundaryPatch(0, "jmin", "wall", range=(3, 12))])
    with pytest.raises(meshloom.InputError, match="no face 'kmin'"):
        write_cgns(tmp_path / "x.cgns", grid, boundaries=[BoundaryPatch(0, "kmin", "wall")])
    with pytest.raises(meshloom.InputError, match="longer than 32"):  # zone names are not cut
        write_cgns(tmp_path / "x.cgns", MultiBlockGrid([StructuredGrid(grid.blocks[0].points, name="z" * 33)]))
    with pytest.raises(meshloom.InputError, match="cannot write CGNS file .*No such file or directory"):
        write_cgns(tmp_path / "missing" / "x.cgns", grid)
    moved = MultiBlockGrid([b for b in grid.blocks], grid.connections)
    moved.blocks[1] = StructuredGrid(moved.blocks[1].points + [0.0, 0.01], name="moved")
    with pytest.raises(meshloom.InputError, match="faces do not coincide"):
        write_cgns(tmp_path / "x.cgns", moved)
    assert list(tmp_path.iterdir()) == []  # nothing half-written left behind
    text = tmp_path / "notes.cgns"
    text.write_text("not a CGNS file\n")
    with pytest.raises(meshloom.InputError, match="not a CGNS file"):
        read_cgns(text)
    with pytest.raises(meshloom.InputError, match="No such file"):
        read_cgns(tmp_path / "absent.cgns")
    with pytest.raises(meshloom.InputError, match="folder"):
        read_cgns(tmp_path)


def test_a_label_beyond_32_characters_is_kept_whole(tmp_path, cgnscheck):
    grid = two_blocks()  # beside "body", the BC is "wall_www...", cut to fit; the label is the descriptor's
    path = tmp_path / "long.cgns"
    write_cgns(path, grid, boundaries=[BoundaryPatch(0, "jmin", "wall", "w" * 40, range=(0, 4))])
    records = [r for r in _core.io.read_cgns(str(path))["boundaries"] if r["label"] == "w" * 40]
    assert [r["name"] for r in records] == ["wall_" + "w" * 24]
    assert sorted(p.label for p in read_cgns(path).boundaries if p.range == (0, 4)) == ["farfield", "w" * 40]
    cgnscheck(path)


def test_families_are_the_kinds_and_bc_names_unique_per_zone(tmp_path, cgnscheck):
    grid = two_blocks()
    extra = [BoundaryPatch(1, "jmin", "wall", "wall-tip", range=(0, 4)), BoundaryPatch(1, "jmin", "wall", range=(4, 8)),
             BoundaryPatch(1, "jmax", "outflow", "exit", range=(0, 2))]
    grid = MultiBlockGrid(grid.blocks, grid.connections, grid.boundaries + extra)
    names = cgns_boundary_names(grid)
    # Zone 0 has one patch of each kind; zone 1 three walls ("body", "wall-tip", unnamed: its face) and two
    # outflows both named "exit" (their faces).
    assert names == ["wall", "wall_body", "inflow", "outflow_imax", "farfield", "symmetry", "wall_tip", "wall_jmin",
                     "outflow_jmax"]
    path = tmp_path / "two.cgns"
    write_cgns(path, grid)
    records = _core.io.read_cgns(str(path))["boundaries"]  # zone by zone
    assert {(r["zone"], r["name"]): r["family"] for r in records} == \
        {(p.block, n): p.kind for p, n in zip(grid.boundaries, names)}
    families = set(re.findall(r'checking family "([^"]+)"', cgnscheck(path)))
    assert families == {"wall", "inflow", "outflow", "farfield", "symmetry"}
    same_patches(grid, read_cgns(path).boundaries)
    write_cgns(tmp_path / "again.cgns", read_cgns(path))  # names read back are written again as they were
    again = _core.io.read_cgns(str(tmp_path / "again.cgns"))["boundaries"]
    assert sorted((r["zone"], r["name"]) for r in again) == sorted((r["zone"], r["name"]) for r in records)


def test_files_with_families_named_by_patch_read_back(tmp_path):
    # As meshloom wrote CGNS before the families were the kinds: family = patch label, BC = label (made unique).
    i, j = np.meshgrid(np.linspace(0, 1, 6), np.linspace(0, 1, 4), indexing="ij")
    points = np.stack([2 * j, 0.7 * i], axis=-1)
    zone = np.ascontiguousarray(points)
    old = [("airfoil", "jmin", "BCWall", "airfoil", [0, 0], [5, 0]),
           ("outflow-lower", "imin", "BCOutflow", "outflow-lower", [0, 0], [0, 3]),
           ("outflow-upper", "imax", "BCOutflow", "outflow-upper", [5, 0], [5, 3]),
           ("periodic_upper", "jmax", "UserDefined", "periodic_upper", [0, 3], [5, 3])]
    patches = [dict(name=n, zone=0, begin=b, end=e, type=t, family=f) for n, _, t, f, b, e in old]
    path = tmp_path / "old.cgns"
    _core.io.write_cgns(str(path), 2, 2, [("passage", zone)], [], patches)
    back = read_cgns(path)
    assert [(p.face, p.kind, p.label) for p in back.boundaries] == \
        [("jmin", "wall", "airfoil"), ("imin", "outflow", "outflow-lower"), ("imax", "outflow", "outflow-upper"),
         ("jmax", "periodic", "periodic_upper")]
    write_cgns(tmp_path / "new.cgns", back)  # and they are written the new way
    records = _core.io.read_cgns(str(tmp_path / "new.cgns"))["boundaries"]
    assert [(r["name"], r["family"]) for r in records] == [("wall", "wall"), ("outflow_lower", "outflow"),
                                                           ("outflow_upper", "outflow"), ("periodic", "periodic")]
