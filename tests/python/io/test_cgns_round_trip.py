"""Airfoil and cascade grids through CGNS and back: every block, connection and boundary patch as it
was written (the patch labels from their PatchLabel descriptors, the connections in order and from
the side they were given for), in files that cgnscheck accepts."""
import numpy as np
import pytest

from meshloom import _core
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.cascade.cascade_grid import cascade_grid
from meshloom.io import cgns_boundary_names, read_cgns, write_cgns
from meshloom.structured.multiblock import face_range


def build(case):
    if case == "airfoil C blunt":  # the C block and the base block behind the blunt trailing edge
        return airfoil_grid(naca("0012", sharp_te=False), "C", ni=161, nj=31, first_cell=1e-4, farfield=8).multiblock()
    if case == "cascade H blunt":
        return cascade_grid(naca("6412", sharp_te=False), 1.0, stagger=30, topology="H").multiblock
    return cascade_grid("6412", 1.0, stagger=30, topology=case[-1]).multiblock


def patch_key(grid, p):
    ranges = face_range(grid.blocks[p.block], p.face, p.range, p.label)  # None and the whole face alike
    return p.block, p.face, ranges, p.kind, p.label


def connection_key(grid, c):
    return (c.name, c.block_a, c.face_a, c.block_b, c.face_b, tuple(c.transform), c.ranges(grid.blocks),
            c.translation is None)


@pytest.mark.parametrize("case", ["airfoil C blunt", "cascade H", "cascade O", "cascade H blunt"])
def test_blocks_patches_and_connections_come_back_as_written(case, tmp_path, cgnscheck):
    grid = build(case)
    assert len(grid.blocks) > 1 or case == "cascade H"
    path = tmp_path / "g.cgns"
    write_cgns(path, grid)
    cgnscheck(path)
    back = read_cgns(path)
    assert [b.name for b in back.blocks] == [b.name for b in grid.blocks]
    for a, b in zip(grid.blocks, back.blocks):
        np.testing.assert_array_equal(b.points, a.points)
    # Patches: zone by zone, each in the order written, with block, face, range, kind and label.
    expected = sorted((patch_key(grid, p) for p in grid.boundaries), key=lambda k: k[0])
    assert [patch_key(back, p) for p in back.boundaries] == expected
    labels = {p.label for p in grid.boundaries}
    assert labels & {"blade", "airfoil"} and labels - {p.kind for p in grid.boundaries}  # labels, not just kinds
    # The BC names are not the labels ("wall_jmin", "periodic_lower_2", ...): the labels came back
    # from the descriptors.
    records = _core.io.read_cgns(str(path))["boundaries"]
    assert sorted(r["name"] for r in records) == sorted(cgns_boundary_names(grid))
    assert {r["name"] for r in records} != {r["label"] for r in records}
    # Connections: same order, names, sides, transforms, ranges; periodic translations to 1e-14.
    assert [connection_key(back, c) for c in back.connections] == [connection_key(grid, c) for c in grid.connections]
    for a, b in zip(grid.connections, back.connections):
        if a.translation is not None:
            np.testing.assert_allclose(b.translation, a.translation, rtol=0, atol=1e-14)
    back.check()
    # What was read writes the same file contents again.
    write_cgns(tmp_path / "again.cgns", back)
    again = read_cgns(tmp_path / "again.cgns")
    assert [patch_key(again, p) for p in again.boundaries] == expected
    assert [connection_key(again, c) for c in again.connections] == [connection_key(grid, c) for c in grid.connections]


def test_connections_keep_their_side_and_order(tmp_path):
    # The O passage's "o-upper" is given from the passage block (1) to the O block (0): the file
    # lists it in both zones, and the zone 0 record comes first when reading; it must come back as
    # given, and the connections in the order given, not zone by zone.
    grid = build("cascade O")
    assert any(c.block_a > c.block_b for c in grid.connections)
    flipped = type(grid)(grid.blocks, grid.connections[::-1], grid.boundaries)
    write_cgns(tmp_path / "o.cgns", flipped)
    back = read_cgns(tmp_path / "o.cgns")
    assert [connection_key(back, c) for c in back.connections] == \
        [connection_key(flipped, c) for c in flipped.connections]


def test_unnamed_and_long_labels_come_back(tmp_path, cgnscheck):
    from dataclasses import replace

    grid = build("cascade H")
    # Unnamed patches come back unnamed (their label is their kind); a label beyond CGNS's 32
    # characters for node names is kept whole, while its BC name is the kind (the zone's only inflow).
    long = "inlet_plane_one_chord_upstream_of_the_leading_edge"
    boundaries = [replace(p, name="") if p.kind == "wall" else replace(p, name=long) if p.face == "imin" else p
                  for p in grid.boundaries]
    grid = replace(grid, boundaries=boundaries)
    write_cgns(tmp_path / "h.cgns", grid)
    cgnscheck(tmp_path / "h.cgns")
    back = read_cgns(tmp_path / "h.cgns")
    expected = sorted((patch_key(grid, p) for p in grid.boundaries), key=lambda k: k[0])
    assert [patch_key(back, p) for p in back.boundaries] == expected
    assert [p.name for p in back.boundaries if p.kind == "wall"] == ["", ""]
    assert long in {p.label for p in back.boundaries}
    records = _core.io.read_cgns(str(tmp_path / "h.cgns"))["boundaries"]
    assert sorted(r["name"] for r in records if r["family"] == "wall") == ["wall_jmax", "wall_jmin"]


def test_files_without_label_descriptors_give_the_bc_names(tmp_path):
    # As meshloom wrote CGNS before the PatchLabel descriptors (families the kinds, BC names from
    # cgns_boundary_names): the BC names are the labels.
    i, j = np.meshgrid(np.linspace(0, 1, 6), np.linspace(0, 1, 4), indexing="ij")
    zone = np.ascontiguousarray(np.stack([2 * j, 0.7 * i], axis=-1))
    old = [("wall_suction", "BCWall", "wall", [0, 0], [2, 0]), ("wall_pressure", "BCWall", "wall", [2, 0], [5, 0]),
           ("periodic", "UserDefined", "periodic", [0, 0], [0, 3])]
    patches = [dict(name=n, zone=0, begin=b, end=e, type=t, family=f) for n, t, f, b, e in old]
    _core.io.write_cgns(str(tmp_path / "old.cgns"), 2, 2, [("passage", zone)], [], patches)
    back = read_cgns(tmp_path / "old.cgns")
    assert [(p.kind, p.name, p.label) for p in back.boundaries] == \
        [("wall", "wall_suction", "wall_suction"), ("wall", "wall_pressure", "wall_pressure"),
         ("periodic", "", "periodic")]
