"""The H-grid (airfoil/h_grid.py): two blocks, two cuts; TFI, and solved with method "elliptic"."""

import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid

from conftest import corner_cross_products


def wall_angles_and_heights(wall, first):
    """Deviation of the first grid lines from the wall normal [deg] and their wall distance."""
    tangent = np.gradient(wall, axis=0)
    off = first - wall
    cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
    angle = np.degrees(np.arctan2(np.abs(np.einsum("ij,ij->i", tangent, off)), np.abs(cross)))
    return angle[1:-1], (np.abs(cross) / np.linalg.norm(tangent, axis=1))[1:-1]


@pytest.fixture(scope="module")
def h_0012():
    return airfoil_grid(naca("2412"), "H", ni=201, nj=61, first_cell=1e-4, farfield=12)


def test_h_grid_blocks_do_not_fold_and_share_the_cuts(h_0012):
    multi = h_0012.multiblock()
    upper, lower = (b.points for b in multi.blocks)
    assert upper.shape == lower.shape == (201, 61, 2)
    for p in (upper, lower):
        assert corner_cross_products(p).min() > 0
    assert h_0012.report()["folded_cells"] == 0
    # The cuts: the upper block's j = 0 line and the lower block's j = nj - 1 line are the same
    # points ahead of the leading edge and behind the trailing edge; the surfaces differ between.
    (_, _, (i_le, i_te)), _ = h_0012.walls
    assert np.array_equal(upper[:i_le + 1, 0], lower[:i_le + 1, -1])
    assert np.array_equal(upper[i_te:, 0], lower[i_te:, -1])
    assert np.all(upper[i_le + 1:i_te, 0, 1] > lower[i_le + 1:i_te, -1, 1])
    assert [c.name for c in multi.connections] == ["cut-upstream", "cut-wake"]
    multi.check(1e-15)


def test_h_grid_farfield_spacing_follows_the_surface_arc_length(h_0012):
    # The farfield points over the chord used to copy the surface's x, which barely moves near the
    # leading edge where the surface rises: a 7-fold spacing jump along the farfield (13 at 350 x 100).
    r = h_0012.report()
    assert r["max_tangential_growth"] < 0.9
    for block, j in zip(h_0012.multiblock().blocks, (-1, 0)):  # the farfield lines
        along = np.linalg.norm(np.diff(block.points[:, j], axis=0), axis=-1)
        assert (np.maximum(along[1:] / along[:-1], along[:-1] / along[1:]) - 1).max() < 0.2


def test_h_grid_wall_spacing_and_orthogonality_over_the_chord(h_0012):
    foil = naca("2412")
    for n, face, (i0, i1) in h_0012.walls:
        p = h_0012.multiblock().blocks[n].points
        wall, first = (p[i0:i1 + 1, 0], p[i0:i1 + 1, 1]) if face == "jmin" else (p[i0:i1 + 1, -1], p[i0:i1 + 1, -2])
        angle, height = wall_angles_and_heights(wall, first)
        x = wall[1:-1, 0]
        mid = (x > 0.15) & (x < 0.9)  # the Hermite part, away from the nose and tail pieces
        assert angle[mid].max() < 0.5
        assert np.allclose(height[mid], 1e-4 * foil.chord, rtol=0.01)
    r = h_0012.report()
    assert r["farfield_min"] > 0.95 * 12


def test_elliptic_h_grid_is_orthogonal_over_the_whole_surface_and_keeps_the_cuts(h_0012):
    # The algebraic H blocks lean ~40 degrees in the nose and tail pieces; solved with wall control
    # on the surface, the lines leave all of it at 90 degrees with the first cell, while the cuts,
    # inflow, outflow and farfield points stay (the blocks still match point for point).
    solved = airfoil_grid(naca("2412"), "H", ni=201, nj=61, first_cell=1e-4, farfield=12, method="elliptic")
    before, after = h_0012.multiblock(), solved.multiblock()
    r = solved.report()
    assert r["folded_cells"] == 0 and h_0012.report()["wall_orthogonality_max_deviation_deg"] > 20
    assert r["wall_orthogonality_max_deviation_deg"] < 0.5
    assert abs(r["first_cell_min"] / 1e-4 - 1) < 0.01 and abs(r["first_cell_max"] / 1e-4 - 1) < 0.01
    for n, face, (i0, i1) in solved.walls:
        p, q = after.blocks[n].points, before.blocks[n].points
        assert corner_cross_products(p).min() > 0
        wall_j = 0 if face == "jmin" else -1
        assert np.array_equal(p[:, wall_j], q[:, wall_j])  # the cuts and the surface
        assert np.array_equal(p[0], q[0]) and np.array_equal(p[-1], q[-1])  # inflow, outflow
        assert np.array_equal(p[:, -1 - wall_j], q[:, -1 - wall_j])  # farfield
        wall, first = (p[i0:i1 + 1, 0], p[i0:i1 + 1, 1]) if face == "jmin" else (p[i0:i1 + 1, -1], p[i0:i1 + 1, -2])
        angle, height = wall_angles_and_heights(wall, first)
        assert angle.max() < 0.5 and np.allclose(height, 1e-4, rtol=0.01)
    after.check(1e-15)
    assert not any("not converged" in note for note in solved.notes)
    assert r["method"] == "elliptic" and not any("does not apply" in note for note in solved.notes)


def test_h_grid_reports_tfi_for_the_marching_methods(h_0012):
    # Marching has no part in an H-grid: the default method and "layers" build the same TFI blocks,
    # reported as what they are, with a note.
    layers = airfoil_grid(naca("2412"), "H", ni=201, nj=61, first_cell=1e-4, farfield=12, method="layers")
    for r in (h_0012, layers):
        assert r.report()["method"] == "tfi"
        assert any("does not apply" in note and "'elliptic' smooths" in note for note in r.notes)
    for a, b in zip(h_0012.multiblock().blocks, layers.multiblock().blocks):
        assert np.array_equal(a.points, b.points)


def test_elliptic_h_grid_refuses_other_interior_controls():
    with pytest.raises(meshloom.InputError, match="applies to C- and O-grids"):
        airfoil_grid(naca("0012"), "H", ni=121, nj=31, method="elliptic", interior_control="thomas-middlecoff")


def test_h_grid_round_trips_through_cgns(tmp_path, h_0012, cgnscheck):
    from meshloom.io import read_cgns, write_cgns

    write_cgns(tmp_path / "h.cgns", h_0012.multiblock())
    back = read_cgns(tmp_path / "h.cgns")
    assert [b.points.shape for b in back.blocks] == [(201, 61, 2)] * 2
    assert sorted(c.name for c in back.connections) == ["cut-upstream", "cut-wake"]
    assert {p.kind for p in back.boundaries} == {"wall", "farfield", "outflow"}
    back.check(1e-6)
    cgnscheck(tmp_path / "h.cgns")


def test_h_grid_follows_an_airfoil_at_incidence():
    from meshloom.airfoil.section import airfoil_from_points

    base = naca("2412", n=161)
    turn = np.radians(8.0)
    rotation = np.array([[np.cos(turn), np.sin(turn)], [-np.sin(turn), np.cos(turn)]])  # nose up
    foil = airfoil_from_points(base.points @ rotation.T + [2.0, 1.0])
    r = airfoil_grid(foil, "H", ni=161, nj=41, first_cell=1e-4, farfield=8)
    multi = r.multiblock()
    for b in multi.blocks:
        assert corner_cross_products(b.points).min() > 0
    # The cuts run along the chord line (through the leading and trailing edges), not along x.
    (_, _, (i_le, i_te)), _ = r.walls
    upper = multi.blocks[0].points
    le, te = upper[i_le, 0], upper[i_te, 0]
    assert np.linalg.norm(le - foil.leading_edge) < 1e-3 and np.linalg.norm(te - foil.trailing_edge) < 1e-9
    chord = te - le
    given = foil.trailing_edge - foil.leading_edge  # about -8 deg (-8.09: a cambered section's chord line)
    assert np.degrees(np.arctan2(chord[1], chord[0])) == pytest.approx(np.degrees(np.arctan2(given[1], given[0])),
                                                                        abs=0.01)
    assert np.degrees(np.arctan2(chord[1], chord[0])) == pytest.approx(-8.0, abs=0.2)
    for line in (upper[:i_le + 1, 0], upper[i_te:, 0]):
        rel = line - le
        assert np.abs(rel[:, 0] * chord[1] - rel[:, 1] * chord[0]).max() < 1e-9
    assert r.report()["first_cell_max"] == pytest.approx(1e-4, rel=1e-6)


def test_first_cells_on_the_request_get_no_note(h_0012):
    hyperbolic = airfoil_grid(naca("0012"), "C", ni=201, nj=60, first_cell=1e-5, farfield=10).report()
    assert abs(hyperbolic["first_cell_max"] / 1e-5 - 1) < 0.01 and abs(hyperbolic["first_cell_min"] / 1e-5 - 1) < 0.01
    assert not any("misses" in n for n in hyperbolic["notes"])
    # The H-grid's linear nose and tail pieces are below it.
    rep = h_0012.report()
    [note] = [n for n in rep["notes"] if "misses" in n]
    assert rep["first_cell_min"] < 0.99e-4 and f"{rep['first_cell_min']:.3g} (" in note and "% below" in note
