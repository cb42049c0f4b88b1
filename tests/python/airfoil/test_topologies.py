"""Airfoil grids beyond the single-block C and O: successive layers, the H-grid (two blocks, two
cuts) and the C-grid around a blunt trailing edge (C block + base block)."""

import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.airfoil.marching import layer_exponent

from conftest import corner_cross_products


def wall_angles_and_heights(wall, first):
    """Deviation of the first grid lines from the wall normal [deg] and their wall distance."""
    tangent = np.gradient(wall, axis=0)
    off = first - wall
    cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
    angle = np.degrees(np.arctan2(np.abs(np.einsum("ij,ij->i", tangent, off)), np.abs(cross)))
    return angle[1:-1], (np.abs(cross) / np.linalg.norm(tangent, axis=1))[1:-1]


def test_layer_exponent_gives_the_first_layer_of_eq_3_3_1():
    for first, far, n in [(1e-5, 15.0, 99), (1e-3, 1.0, 20), (0.04, 1.0, 20)]:
        s = layer_exponent(first, far, n)
        assert s > 0
        assert far * np.expm1(s / n) / np.expm1(s) == pytest.approx(first, rel=1e-9)
    with pytest.raises(meshloom.InputError, match="thinner than the uniform"):
        layer_exponent(0.1, 1.0, 20)


@pytest.fixture(scope="module")
def layers_c_0012():
    return airfoil_grid(naca("0012"), "C", ni=350, nj=100, first_cell=1e-5, farfield=15.0, method="layers")


def test_layers_c_grid_naca0012_350x100_does_not_fold(layers_c_0012):
    g = layers_c_0012.grid.points
    assert g.shape == (350, 100, 2)
    assert corner_cross_products(g).min() > 0
    r = layers_c_0012.report()
    assert r["folded_cells"] == 0 and r["method"] == "layers"
    assert abs(r["first_cell_min"] / 1e-5 - 1) < 0.01 and abs(r["first_cell_max"] / 1e-5 - 1) < 0.01
    assert r["wall_orthogonality_max_deviation_deg"] < 1.0
    assert r["farfield_min"] > 0.95 * 15
    # The layers hand over to the hyperbolic solver without a jump in the wall-normal spacing.
    assert r["max_normal_growth"] < 0.2
    assert any("successive layers for the first" in n for n in r["notes"])


def test_layers_c_grid_keeps_the_wake_cut_and_the_lecture_distances(layers_c_0012):
    g = layers_c_0012.grid.points
    (a0, a1), (b0, b1) = layers_c_0012.cuts[0]
    assert np.array_equal(g[a0:a1 + 1, 0], g[b1:b0 + 1, 0][::-1])
    # Near the wall the layers are eq. 3.3.1's: distances from the wall at mid-chord follow
    # delta_j = L (1 - exp(s j / N)) / (1 - exp(s)).
    s = layer_exponent(1e-5, 15.0, 99)
    delta = 15.0 * np.expm1(s * np.arange(10) / 99) / np.expm1(s)
    i0, i1 = layers_c_0012.wall
    mid = (i0 + i1) // 2
    dist = np.linalg.norm(g[mid, :10] - g[mid, 0], axis=-1)
    assert np.allclose(dist, delta, rtol=0.02, atol=1e-12)


@pytest.mark.parametrize("sharp", [True, False])
def test_layers_o_grid(sharp):
    r = airfoil_grid(naca("0012", sharp_te=sharp), "O", ni=201, nj=50, first_cell=1e-4, farfield=10,
                     method="layers")
    g = r.grid.points
    assert np.array_equal(g[0], g[-1])  # the branch cut
    assert corner_cross_products(g).min() > 0
    assert r.report()["folded_cells"] == 0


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


@pytest.mark.parametrize("method", ["hyperbolic", "elliptic", "layers"])
def test_blunt_c_grid_has_a_base_block(method):
    foil = naca("0012", sharp_te=False)
    r = airfoil_grid(foil, "C", ni=201, nj=50, first_cell=1e-4, farfield=10, method=method)
    multi = r.multiblock()
    c, base = (b.points for b in multi.blocks)
    n_wake = base.shape[0]
    for p in (c, base):
        assert corner_cross_products(p).min() > 0
    # The base block fills the wake between the two trailing-edge points: its imin line is the
    # base, its jmin / jmax lines are the C block's lower and upper wake lines point for point.
    assert np.array_equal(base[0, 0], foil.points[-1]) and np.array_equal(base[0, -1], foil.points[0])
    assert np.array_equal(base[:, 0], c[:n_wake, 0][::-1])
    assert np.array_equal(base[:, -1], c[-n_wake:, 0])
    assert base[0, -1, 1] - base[0, 0, 1] == pytest.approx(foil.te_gap, rel=1e-9)
    multi.check(1e-15)
    rep = r.report()
    assert rep["folded_cells"] == 0
    assert abs(rep["first_cell_min"] / 1e-4 - 1) < 0.02 and abs(rep["first_cell_max"] / 1e-4 - 1) < 0.02
    # The base is a wall: the wake lines leave it with the first cell, as the surface meets it.
    assert rep["base_first_cell"] == pytest.approx(1e-4, rel=0.01)
    assert np.linalg.norm(c[n_wake, 0] - c[n_wake - 1, 0]) == pytest.approx(1e-4, rel=0.01)


def sizes_off(block, j, step):
    """Per edge of the i-line j: the normal size (area / edge length) of the cell toward j + step."""
    a, b, c, d = block[:-1, j], block[1:, j], block[1:, j + step], block[:-1, j + step]
    u, v = c - a, d - b
    return 0.5 * np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]) / np.linalg.norm(b - a, axis=1)


@pytest.mark.parametrize("code,first", [("0012", 1e-5), ("2412", 1e-4)])
@pytest.mark.parametrize("method", ["hyperbolic", "elliptic", "layers"])
def test_blunt_c_grid_base_is_resolved_like_the_wall(code, first, method):
    foil = naca(code, sharp_te=False)
    r = airfoil_grid(foil, "C", ni=176, nj=50, first_cell=first, method=method)
    multi = r.multiblock()
    c, base = (b.points for b in multi.blocks)
    n_wake, m = base.shape[:2]
    assert c.shape[:2] == (176, 50)  # ni stays the C block's
    across = np.linalg.norm(np.diff(base[0], axis=0), axis=1)
    # Clustered from both corners with the first cell (to the geometric ratio's bisection, ~1e-4),
    # growing by at most 1.2 toward the middle.
    assert across[0] == pytest.approx(first, rel=1e-3) and across[-1] == pytest.approx(first, rel=1e-3)
    growth = across[1:] / across[:-1]
    half = (m - 1) // 2
    assert growth[:half].max() <= 1.2 + 1e-3 and (1 / growth[half:]).max() <= 1.2 + 1e-3
    assert across.sum() == pytest.approx(foil.te_gap, rel=1e-12)
    rep = r.report()
    # Along the wake from the base; 2412's base leans by 3.8 degrees to the wake lines.
    assert rep["base_first_cell"] == pytest.approx(first, rel=0.01)
    # No size jump across the wake lines: the cells on either side are about equally thick.
    ratios = np.concatenate([sizes_off(c[:n_wake][::-1], 0, 1) / sizes_off(base, 0, 1),
                             sizes_off(c[-n_wake:], 0, 1) / sizes_off(base, -1, -1)])
    worst = np.maximum(ratios, 1 / ratios).max()
    assert worst < 1.2
    assert rep["base_interface_size_ratio"] == pytest.approx(worst, rel=1e-12)
    assert rep["folded_cells"] == 0
    assert np.array_equal(base[:, 0], c[:n_wake, 0][::-1]) and np.array_equal(base[:, -1], c[-n_wake:, 0])
    multi.check(1e-15)


def test_blunt_c_grid_with_a_coarse_te_spacing_says_so():
    r = airfoil_grid(naca("0012", sharp_te=False), "C", ni=176, nj=50, first_cell=1e-4, te_spacing=4e-4)
    assert any("jumps 4x" in n and "te_spacing" in n for n in r.notes)
    assert not any("jumps" in n for n in airfoil_grid(naca("0012", sharp_te=False), "C", ni=176, nj=50,
                                                       first_cell=1e-4).notes)


def test_blunt_c_grid_round_trips_through_cgns(tmp_path, cgnscheck):
    from meshloom.io import read_cgns, write_cgns, write_su2

    r = airfoil_grid(naca("0012", sharp_te=False), "C", ni=161, nj=40, first_cell=1e-4, farfield=10)
    write_cgns(tmp_path / "c.cgns", r.multiblock())
    back = read_cgns(tmp_path / "c.cgns")
    assert sorted(c.name for c in back.connections) == ["wake-lower", "wake-upper"]
    assert sum(p.kind == "wall" for p in back.boundaries) == 2  # the surface and the base
    back.check(1e-6)
    cgnscheck(tmp_path / "c.cgns")
    write_su2(tmp_path / "c.su2", r.multiblock())
    text = (tmp_path / "c.su2").read_text()
    assert text.count("MARKER_TAG= wall") == 1  # one marker, surface and base
    # The wake lines are shared: the base block adds its points off them only.
    c, base = (b.points for b in r.multiblock().blocks)
    npoin = int(text.split("NPOIN=")[1].split()[0])
    assert npoin == c.shape[0] * c.shape[1] + base.shape[0] * (base.shape[1] - 2)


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


@pytest.mark.parametrize("gap,first", [(0.0025, 1e-5), (0.0025, 1e-4), (0.013, 1e-3), (0.0025, 1e-3),
                                       (0.0025, 7e-4), (0.0025, 5e-3)])
def test_base_across_is_clustered_from_both_corners_with_the_fewest_points(gap, first):
    from meshloom.airfoil.base_block import BASE_GROWTH, base_across
    from meshloom.structured.stretching import geometric_ratio

    s = base_across(gap, first)
    assert s[0] == 0 and s[-1] == 1 and len(s) % 2 == 1
    ds = np.diff(s) * gap
    assert np.allclose(ds, ds[::-1], rtol=1e-12, atol=0)  # mirrored about the middle
    half = len(ds) // 2
    if np.allclose(ds, ds[0], rtol=1e-12):  # a base of about two first cells or less: uniform
        # The whole count of cells per half whose spacing is nearest first, as a ratio.
        off = lambda n: abs(np.log(gap / 2 / n / first))  # noqa: E731
        assert off(half) <= off(half + 1) and (half == 1 or off(half) <= off(half - 1))
        return
    assert ds[0] == pytest.approx(first, rel=1e-3)
    ratio = ds[1:half] / ds[:half - 1]
    assert ratio.max() <= BASE_GROWTH + 1e-3 and ratio.min() >= 1 - 1e-9
    # One cell fewer per half would grow faster than BASE_GROWTH.
    assert half == 1 or geometric_ratio(half, first, gap / 2) > BASE_GROWTH


def test_a_first_cell_off_the_request_gets_a_note_saying_where():
    # Successive layers on an O-grid leave the sharp trailing edge's neighbours about twice as high.
    r = airfoil_grid(naca("0012"), "O", ni=201, nj=60, first_cell=1e-5, farfield=10, method="layers")
    rep = r.report()
    p = r.grid.points
    _, height = wall_angles_and_heights(p[:, 0], p[:, 1])
    worst = int(np.argmax(height)) + 1  # the helper leaves out the end points
    assert rep["first_cell_max"] > 1.5e-5
    [note] = [n for n in rep["notes"] if "misses the requested 1e-05 chords" in n]
    above = (rep["first_cell_max"] / 1e-5 - 1) * 100
    assert f"{rep['first_cell_max']:.3g} ({above:.3g} % above) at i = {worst} of block '{r.grid.name}'" in note
    x, y = p[worst, 0]
    assert f"(x = {x:.4g}, y = {y:.4g})" in note and "below" not in note  # the rest is on the request
    assert "misses" not in " ".join(r.notes)  # a report's figure, not kept in the grid's own notes


def test_first_cells_on_the_request_get_no_note(h_0012):
    hyperbolic = airfoil_grid(naca("0012"), "C", ni=201, nj=60, first_cell=1e-5, farfield=10).report()
    assert abs(hyperbolic["first_cell_max"] / 1e-5 - 1) < 0.01 and abs(hyperbolic["first_cell_min"] / 1e-5 - 1) < 0.01
    assert not any("misses" in n for n in hyperbolic["notes"])
    # The H-grid's linear nose and tail pieces are below it.
    rep = h_0012.report()
    [note] = [n for n in rep["notes"] if "misses" in n]
    assert rep["first_cell_min"] < 0.99e-4 and f"{rep['first_cell_min']:.3g} (" in note and "% below" in note
