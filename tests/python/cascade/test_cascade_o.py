"""O- and C-type cascade passage grids: an O block around the blade, or a C block around the blade
and its wake, inside an H block of the passage."""

import numpy as np
import pytest

import meshloom
from meshloom.cascade.cascade_grid import cascade_grid

from conftest import corner_cross_products


@pytest.fixture(scope="module")
def o_row():
    return cascade_grid("6412", 0.8, inlet_angle=45, outlet_angle=15, topology="O", ni=161, nj=49,
                        first_cell=1e-3, o_thickness=0.1)


@pytest.fixture(scope="module")
def o_row_axial():
    """The same row with the axial (unshifted) periodic matching, point i <-> point i."""
    return cascade_grid("6412", 0.8, inlet_angle=45, outlet_angle=15, topology="O", ni=161, nj=49,
                        first_cell=1e-3, o_thickness=0.1, periodic_shift="none")


def test_blocks_do_not_fold(o_row):
    o, h = (b.points for b in o_row.multiblock.blocks)
    assert o.shape == (159, 24, 2) and h.shape == (161, 49, 2)
    for p in (o, h):
        assert corner_cross_products(p).min() > 0
    assert o_row.report()["folded_cells"] == 0


def test_o_block_meets_the_wall_orthogonally_with_the_first_cell(o_row):
    o = o_row.multiblock.blocks[0].points
    assert np.array_equal(o[0], o[-1])  # the O block's branch cut
    wall, first = o[:, 0], o[:, 1]
    tangent = np.gradient(wall, axis=0)
    off = first - wall
    cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
    angle = np.degrees(np.arctan2(np.abs(np.einsum("ij,ij->i", tangent, off)), np.abs(cross)))
    height = np.abs(cross) / np.linalg.norm(tangent, axis=1)
    inner = slice(5, -5)  # away from the sharp trailing edge (a singular corner of an O block)
    assert angle[inner].max() < 3.0
    assert np.allclose(height[inner], 1e-3, rtol=0.01)
    # The blade is the O block's wall line.
    assert np.allclose(np.sort(wall[:-1, 0]), np.sort(o_row.blade[:-1, 0]))


def test_o_block_outer_line_is_shared_with_the_passage_block(o_row_axial):
    o_row = o_row_axial
    o, h = (b.points for b in o_row.multiblock.blocks)
    n = (o.shape[0] + 1) // 2
    by_name = {c.name: c for c in o_row.multiblock.connections}
    a0, a1 = by_name["o-upper"].range_a
    # The passage's j = 0 line holds the upper half of the O block's outer line, point for point;
    # its j = nj - 1 line the lower half of the next blade's (one pitch up).
    assert np.array_equal(h[a0:a1 + 1, 0], o[n - 1:, -1])
    assert np.allclose(h[a0:a1 + 1, -1] - [0.0, o_row.pitch], o[:n, -1][::-1], rtol=0, atol=1e-12)
    for c in o_row.multiblock.connections:
        assert o_row.multiblock.mismatch(c) <= 1e-12


def test_periodic_lines_are_one_pitch_apart(o_row_axial):
    o_row = o_row_axial
    h = o_row.multiblock.blocks[1].points
    for name in ("periodic_upstream", "periodic_downstream"):
        c = next(c for c in o_row.multiblock.connections if c.name == name)
        a, b = c.range_a
        assert np.allclose(h[a:b + 1, -1] - h[a:b + 1, 0], [0.0, o_row.pitch], rtol=0, atol=1e-12)
    assert o_row.report()["periodic_max_mismatch"] <= 1e-12


def test_cgns_round_trip_keeps_blocks_connections_and_boundaries(tmp_path, o_row, cgnscheck):
    from meshloom.io import read_cgns, write_cgns

    path = tmp_path / "o.cgns"
    write_cgns(path, o_row.multiblock)
    back = read_cgns(path)
    assert [b.points.shape for b in back.blocks] == [(159, 24, 2), (161, 49, 2)]
    assert sorted(c.name for c in back.connections) == sorted(c.name for c in o_row.multiblock.connections)
    assert {p.kind for p in back.boundaries} == {"wall", "inflow", "outflow", "periodic"}
    back.check(1e-6)
    cgnscheck(path)


@pytest.fixture(scope="module")
def c_row():
    return cascade_grid("6412", 0.8, inlet_angle=45, outlet_angle=15, topology="C", ni=161, nj=49,
                        first_cell=1e-3, o_thickness=0.1)


@pytest.fixture(scope="module")
def c_row_axial():
    """The same row with the axial (unshifted) periodic matching, point i <-> point i."""
    return cascade_grid("6412", 0.8, inlet_angle=45, outlet_angle=15, topology="C", ni=161, nj=49,
                        first_cell=1e-3, o_thickness=0.1, periodic_shift="none")


def test_c_type_blocks_do_not_fold_and_the_wall_is_orthogonal(c_row):
    c, h = (b.points for b in c_row.multiblock.blocks)
    assert h.shape == (161, 49, 2)
    for p in (c, h):
        assert corner_cross_products(p).min() > 0
    r = c_row.report()
    assert r["folded_cells"] == 0
    assert r["wall_orthogonality_max_deviation_deg"] < 1.0
    assert abs(r["first_cell_min"] / 1e-3 - 1) < 0.01 and abs(r["first_cell_max"] / 1e-3 - 1) < 0.01


def test_c_type_wake_cut_and_interfaces_coincide(c_row_axial):
    c_row = c_row_axial
    c, h = (b.points for b in c_row.multiblock.blocks)
    cut = next(x for x in c_row.multiblock.connections if x.name == "wake-cut")
    (a0, a1), (b0, b1) = cut.range_a, cut.range_b
    assert np.array_equal(c[a0:a1 + 1, 0], c[b0:b1 + 1, 0][::-1])
    # The wake leaves the trailing edge along the outlet angle and both C ends lie on the outlet plane.
    d = c[0, 0] - c[a1, 0]
    assert np.degrees(np.arctan2(d[1], d[0])) == pytest.approx(15.0, abs=1e-9)
    assert c[0, :, 0] == pytest.approx(c[0, 0, 0]) and c[-1, :, 0] == pytest.approx(c[0, 0, 0])
    assert h[-1, :, 0] == pytest.approx(c[0, 0, 0])
    for x in c_row.multiblock.connections:
        assert c_row.multiblock.mismatch(x) <= 1e-12
    up = next(x for x in c_row.multiblock.connections if x.name == "periodic_upstream")
    a, b = up.range_a
    assert np.allclose(h[a:b + 1, -1] - h[a:b + 1, 0], [0.0, c_row.pitch], rtol=0, atol=1e-12)


def test_c_type_cgns_round_trip(tmp_path, c_row):
    from meshloom.io import read_cgns, write_cgns

    write_cgns(tmp_path / "c.cgns", c_row.multiblock)
    back = read_cgns(tmp_path / "c.cgns")
    assert sorted(c.name for c in back.connections) == sorted(c.name for c in c_row.multiblock.connections)
    assert {p.kind for p in back.boundaries} == {"wall", "inflow", "outflow", "periodic"}
    back.check(1e-6)


@pytest.mark.parametrize("topology", ["O", "C"])
def test_the_default_block_layers_fit_a_large_first_cell(topology):
    # nj // 2 = 24 points from a first cell of 5e-3 need 0.115 chords of the 0.1-chord block: that was
    # an InputError naming o_layers, which the user never gave. The default takes fewer points.
    result = cascade_grid("2412", 0.8, stagger=0, topology=topology, nj=49, first_cell=5e-3)
    block = result.multiblock.blocks[0].points
    assert block.shape[1] == 15
    assert any("15 points across, not the default 24" in note for note in result.notes)
    for b in result.multiblock.blocks:
        assert corner_cross_products(b.points).min() > 0
    mid = block.shape[0] // 2  # the leading edge, for both blocks
    assert np.linalg.norm(block[mid, -1] - block[mid, 0]) == pytest.approx(0.1, rel=0.05)
    steps = np.linalg.norm(np.diff(block[mid], axis=0), axis=-1)
    assert steps[0] == pytest.approx(5e-3, rel=0.05)  # the nose radius is only 3 first cells
    # An o_layers the user gives is used as given, or refused.
    with pytest.raises(meshloom.InputError, match="cannot grow over 24"):
        cascade_grid("2412", 0.8, stagger=0, topology=topology, nj=49, first_cell=5e-3, o_layers=24)


def test_a_first_cell_too_large_for_the_default_o_block_asks_for_a_smaller_one():
    # Fewer default layers cannot fit either: the message must not ask for fewer o_layers.
    with pytest.raises(meshloom.InputError, match="thicker O block or a smaller first_cell") as error:
        cascade_grid("2412", 0.8, stagger=0, topology="O", first_cell=0.05)
    assert "o_layers" not in str(error.value)
