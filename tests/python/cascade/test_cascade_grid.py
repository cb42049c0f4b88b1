
import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.airfoil.section import place_section
from meshloom.cascade.cascade_grid import cascade_angles, cascade_grid
from meshloom.io import read_cgns, write_cgns


@pytest.fixture(scope="module")
def compressor():
    """A cambered, staggered row: NACA 6412, inlet 45 deg, outlet 15 deg (stagger 30), pitch 0.8."""
    return cascade_grid("6412", 0.8, inlet_angle=45, outlet_angle=15, ni=161, nj=49, first_cell=1e-3)


@pytest.fixture(scope="module")
def compressor_axial():
    """The same row with the axial (unshifted) periodic matching, point i <-> point i."""
    return cascade_grid("6412", 0.8, inlet_angle=45, outlet_angle=15, ni=161, nj=49, first_cell=1e-3,
                        periodic_shift="none")


def periodic_pairs(result):
    g = result.grid.points
    for c in result.multiblock.connections:
        (a0, a1), (b0, b1) = c.range_a, c.range_b
        yield g[a0:a1 + 1, 0], g[b0:b1 + 1, -1]


def test_periodic_lines_are_one_pitch_apart_point_for_point(compressor_axial):
    compressor = compressor_axial
    pairs = list(periodic_pairs(compressor))
    assert len(pairs) == 2  # upstream and downstream of the blade
    for lower, upper in pairs:
        np.testing.assert_array_equal(upper[:, 0], lower[:, 0])
        np.testing.assert_allclose(upper[:, 1] - lower[:, 1], 0.8, rtol=0, atol=1e-15)
    assert compressor.report()["periodic_max_mismatch"] <= 1e-15
    for c in compressor.multiblock.connections:
        assert c.translation == (0.0, 0.8)
    # Together the periodic parts and the blade walls make up the whole j faces.
    (u0, u1), (d0, d1) = (c.range_a for c in compressor.multiblock.connections)
    assert u0 == 0 and d1 == compressor.grid.points.shape[0] - 1
    assert [w[1] for w in compressor.walls] == [(u1, d0), (u1, d0)]


def test_inlet_and_outlet_lie_where_requested(compressor_axial):
    compressor = compressor_axial
    g = compressor.grid.points
    te_x = float(compressor.blade[0, 0])  # sharp TE: first point of the Selig contour
    np.testing.assert_allclose(g[0, :, 0], -1.0, atol=1e-12)          # one chord upstream of the LE
    np.testing.assert_allclose(g[-1, :, 0], te_x + 1.5, atol=1e-12)   # 1.5 chords behind the TE
    # The extensions follow the flow angles.
    up = g[:compressor.walls[0][1][0] + 1, 0]
    down = g[compressor.walls[0][1][1]:, 0]
    assert np.degrees(np.arctan2(*(up[-1] - up[0])[::-1])) == pytest.approx(45, abs=1e-9)
    assert np.degrees(np.arctan2(*(down[-1] - down[0])[::-1])) == pytest.approx(15, abs=1e-9)


def test_no_folded_cells(compressor, cell_areas):
    assert cell_areas(compressor.grid.points).min() > 0
    assert compressor.report()["folded_cells"] == 0


def test_blade_surfaces_are_reproduced(compressor_axial):
    compressor = compressor_axial
    g = compressor.grid.points
    (_, (i0, i1)) = compressor.walls[0]
    foil = naca("6412", n=4001)
    # The section turned by 30 deg about its LE; points on the grid's walls lie on that contour.
    placed = place_section(foil.points, foil.leading_edge, foil.trailing_edge, 1.0, 30.0)
    a, d = placed[:-1], np.diff(placed, axis=0)
    for wall in (g[i0:i1 + 1, 0], g[i0:i1 + 1, -1] - [0.0, 0.8]):
        # Distance of each wall point to the nearest segment of the reference contour.
        t = np.clip(np.einsum("pkc,kc->pk", wall[:, None] - a[None], d) / np.einsum("kc,kc->k", d, d), 0, 1)
        gap = np.linalg.norm(wall[:, None] - (a[None] + t[..., None] * d[None]), axis=-1).min(axis=1)
        assert gap.max() < 1e-5
    # Suction side below the passage (j = 0 on blade 0's upper surface), pressure side above it.
    le = g[i0, 0]
    np.testing.assert_allclose(le, [0, 0], atol=1e-12)
    chord_dir = np.array([np.cos(np.radians(30)), np.sin(np.radians(30))])
    normal = np.array([-chord_dir[1], chord_dir[0]])
    mid = (i0 + i1) // 2
    assert np.dot(g[mid, 0] - le, normal) > 0 and np.dot(g[mid, -1] - [0, 0.8] - le, normal) < 0


def _gap_to_section(points, stagger):
    """Largest distance of points to the NACA 6412 contour turned by ``stagger`` about its LE."""
    foil = naca("6412", n=4001)
    placed = place_section(foil.points, foil.leading_edge, foil.trailing_edge, 1.0, stagger)
    a, d = placed[:-1], np.diff(placed, axis=0)
    t = np.clip(np.einsum("pkc,kc->pk", points[:, None] - a[None], d) / np.einsum("kc,kc->k", d, d), 0, 1)
    return np.linalg.norm(points[:, None] - (a[None] + t[..., None] * d[None]), axis=-1).min(axis=1).max()


def test_shifted_default_walls_lie_on_the_section(compressor):
    # Shifted, blade 1's pressure side is redistributed with m2 - m1 more points: both walls on the section.
    g = compressor.grid.points
    m1, m2 = compressor.shift
    assert m1 and m2  # the default shifts this row
    (_, (i0, i1)), (_, (j0, j1)) = compressor.walls
    assert (j0 - i0, j1 - i1) == (m1, m2) and (j1 - j0) - (i1 - i0) == m2 - m1
    assert _gap_to_section(g[i0:i1 + 1, 0], 30.0) < 1e-6
    assert _gap_to_section(g[j0:j1 + 1, -1] - [0.0, 0.8], 30.0) < 1e-6
    np.testing.assert_allclose(g[i0, 0], [0, 0], atol=1e-12)
    np.testing.assert_allclose(g[j0, -1], [0, 0.8], atol=1e-12)  # blade 1's LE, m1 points later


def test_shifted_default_periodic_lines_are_one_pitch_apart_with_the_offsets(compressor):
    g = compressor.grid.points
    m1, m2 = compressor.shift
    ni = g.shape[0]
    (_, (i0, i1)), (_, (j0, j1)) = compressor.walls
    for c, m, angle in zip(compressor.multiblock.connections, (m1, m2), (45, 15)):
        (a0, a1), (b0, b1) = c.range_a, c.range_b
        assert (b0 - a0, b1 - a1) == (m, m)
        lower, upper = g[a0:a1 + 1, 0], g[b0:b1 + 1, -1]
        np.testing.assert_allclose(upper - lower, np.broadcast_to([0.0, 0.8], lower.shape), rtol=0, atol=1e-15)
        d = lower[-1] - lower[0]  # straight along the flow angle
        assert np.degrees(np.arctan2(d[1], d[0])) == pytest.approx(angle, abs=1e-9)
    # Periodic parts, walls and the saw teeth make up the j faces: the lower line's periodic
    # parts end at the walls, the upper line's run m1 points past the inlet (and m2 short of the outlet).
    (u0, u1), (d0, d1) = (c.range_a for c in compressor.multiblock.connections)
    assert (u0, u1, d0, d1) == (0, i0, i1, ni - 1 - m2)
    (v0, v1), (e0, e1) = (c.range_b for c in compressor.multiblock.connections)
    assert (v0, v1, e0, e1) == (m1, j0, j1, ni - 1)
    np.testing.assert_allclose(g[0, 0, 0], -1.0, atol=1e-12)  # the lower line starts one chord upstream
    assert g[0, -1, 0] < -1.0                                   # the upper one further upstream


def test_walls_are_orthogonal_with_the_requested_first_cell_where_hermite_is_used(compressor):
    r = compressor.report()
    assert r["orthogonal_part_i"] is not None
    assert r["wall_orthogonality_max_deviation_deg_orthogonal_part"] < 1.0
    # Independent check on the Hermite part: the first grid line is first_cell away along the normal.
    g = compressor.grid.points
    a, b = r["orthogonal_part_i"]
    for j0, j1 in ((0, 1), (-1, -2)):
        wall, first = g[a:b + 1, j0], g[a:b + 1, j1]
        t = np.gradient(wall, axis=0)
        t /= np.linalg.norm(t, axis=1)[:, None]
        off = first - wall
        along = np.abs(np.einsum("ij,ij->i", t, off))[1:-1]
        height = np.abs(t[:, 0] * off[:, 1] - t[:, 1] * off[:, 0])[1:-1]
        assert np.all(along < 0.02 * height)
        np.testing.assert_allclose(height, 1e-3, rtol=0.01)


def test_report_covers_the_quality_figures(compressor):
    r = compressor.report()
    assert r["stagger_deg"] == 30 and r["points"] == [[161, 49]]
    assert 0 < r["max_skew_deg"] < 90 and r["median_skew_deg"] < 30
    assert r["first_cell_requested"] == 1e-3 and 0.5e-3 < r["first_cell_min"] <= r["first_cell_max"] < 2e-3


@pytest.mark.parametrize("kw", [dict(stagger=0.0, pitch=0.8), dict(stagger=-40.0, pitch=0.6),
                                dict(inlet_angle=0.0, outlet_angle=-60.0, pitch=1.2),
                                dict(stagger=50.0, pitch=0.6, ni=101, nj=33)])
def test_other_rows_do_not_fold(kw, cell_areas):
    result = cascade_grid("6412", **kw)
    assert cell_areas(result.grid.points).min() > 0
    assert result.report()["periodic_max_mismatch"] <= 1e-15


def test_linear_tfi_and_chord_scaling(cell_areas):
    result = cascade_grid(naca("0012"), 0.75, chord=0.2, stagger=20, orthogonal=False, ni=121, nj=33)
    assert result.orthogonal_range is None and result.pitch == pytest.approx(0.15)
    assert cell_areas(result.grid.points).min() > 0
    blade = result.blade
    assert np.ptp(np.linalg.norm(blade - blade[np.argmin(np.linalg.norm(blade, axis=1))], axis=1)) > 0
    assert np.max(np.linalg.norm(blade, axis=1)) == pytest.approx(0.2, rel=1e-6)  # LE at the origin, chord 0.2


def test_angle_conventions():
    assert cascade_angles(stagger=25) == (25, 25, 25)
    assert cascade_angles(inlet_angle=50, outlet_angle=10) == (30, 50, 10)
    assert cascade_angles(10, 20, 0) == (10, 20, 0)
    turned = place_section(np.array([[0.0, 0.0], [1.0, 0.0]]), [0, 0], [1, 0], 2.0, 30.0)
    np.testing.assert_allclose(turned[1], [2 * np.cos(np.radians(30)), 2 * np.sin(np.radians(30))])


def test_cgns_round_trip_keeps_periodic_connections_and_bcs(compressor, tmp_path, cgnscheck):
    path = tmp_path / "cascade.cgns"
    write_cgns(path, compressor.multiblock)
    back = read_cgns(path)
    np.testing.assert_array_equal(back.blocks[0].points, compressor.grid.points)
    assert len(back.connections) == 2
    for got in back.connections:
        np.testing.assert_allclose(got.translation, (0.0, 0.8), rtol=0, atol=1e-14)
        assert back.mismatch(got) < 1e-14
    kinds = sorted((p.kind, p.face, p.range) for p in back.boundaries)
    want = sorted((p.kind, p.face, p.range) for p in compressor.multiblock.boundaries)
    assert [k for k, _, _ in kinds] == [k for k, _, _ in want]
    assert {p.kind for p in back.boundaries} == {"wall", "inflow", "outflow", "periodic"}
    cgnscheck(path)


@pytest.mark.parametrize("kw,message", [
    (dict(pitch=0.05, stagger=0), "neighbouring blades overlap"),
    (dict(pitch=0.12, stagger=60), "neighbouring blades overlap"),
    (dict(pitch=0.0, stagger=0), "pitch must be positive"),
    (dict(pitch=-1.0, stagger=0), "pitch must be positive"),
    (dict(pitch=1.0, chord=0.0, stagger=0), "chord must be positive"),
    (dict(pitch=1.0, stagger=90), "strictly between -90 and 90"),
    (dict(pitch=1.0, stagger=-95), "strictly between -90 and 90"),
    (dict(pitch=1.0, inlet_angle=90, outlet_angle=0), "inlet angle"),
    (dict(pitch=1.0), "give a stagger angle"),
    (dict(pitch=1.0, inlet_angle=30), "both inlet and outlet"),
    (dict(pitch=1.0, stagger=0, ni=15), "ni must be at least 21"),
    (dict(pitch=1.0, stagger=0, nj=3), "nj must be at least 5"),
    (dict(pitch=1.0, stagger=0, ni=40, blade_points=35), "extensions"),
    (dict(pitch=1.0, stagger=0, topology="X"), "topology"),
    (dict(pitch=0.3, stagger=0, topology="O", o_thickness=0.2), "thinner O block"),
    (dict(pitch=0.8, stagger=30, downstream=0.001), "turns inside out"),
])
def test_bad_input_is_explained(kw, message):
    with pytest.raises(meshloom.InputError, match=message):
        cascade_grid("0012", **kw)


@pytest.mark.parametrize("stagger", [80, -80])
def test_an_inside_out_passage_is_explained_in_the_passage_terms(stagger):
    # The H passage's TFI would refuse a clockwise boundary in its own terms ("pass the sides
    # counter-clockwise"), which the cascade's user cannot act on.
    with pytest.raises(meshloom.InputError, match="turns inside out.*angles nearer the stagger"):
        cascade_grid("6412", 0.8, stagger=stagger, topology="H")


def test_a_first_cell_larger_than_the_passage_fits_is_refused_with_what_fits():
    # 0.4 of the uniform spacing across the passage: 0.4 * 0.9 / 48 for NACA 0012 at pitch 0.9, nj 49.
    with pytest.raises(meshloom.InputError, match="does not fit the passage.*at most 0.0075 chords") as error:
        cascade_grid("0012", 0.9, stagger=0, first_cell=2)
    fits = float(str(error.value).split("at most ")[1].split()[0])
    with pytest.raises(meshloom.InputError, match="at most 0.00375 chords"):  # twice the points, half the cell
        cascade_grid("0012", 0.9, stagger=0, nj=97, first_cell=0.005)
    with pytest.raises(meshloom.InputError, match="at most 0.0075 chords"):  # the width across: 1.8 cos 60
        cascade_grid("0012", 1.8, stagger=60, first_cell=0.0076)
    # What the message says fits is built, with the first cell it asked for at the walls.
    rep = cascade_grid("0012", 0.9, stagger=0, first_cell=fits).report()
    assert rep["folded_cells"] == 0
    assert 0.8 < rep["first_cell_min"] / fits and rep["first_cell_max"] / fits < 1.05
    # The O and C blocks around the blade take such a first cell (within their own block's limits).
    assert cascade_grid("0012", 0.9, stagger=0, first_cell=0.01, topology="O").report()["folded_cells"] == 0


@pytest.fixture(scope="module")
def compressor_elliptic():
    return cascade_grid("6412", 0.8, inlet_angle=45, outlet_angle=15, ni=161, nj=49, first_cell=1e-3,
                        method="elliptic")


def test_elliptic_passage_is_orthogonal_at_both_blades_with_the_first_cell(compressor, compressor_elliptic):
    before, after = compressor.report(), compressor_elliptic.report()
    assert before["wall_orthogonality_max_deviation_deg"] > 20  # the algebraic noses and tails
    assert after["method"] == "elliptic" and after["converged"] and after["elliptic_residual"] < 1e-8
    assert after["folded_cells"] == 0
    assert after["wall_orthogonality_max_deviation_deg"] < 0.05
    assert abs(after["first_cell_min"] / 1e-3 - 1) < 1e-3 and abs(after["first_cell_max"] / 1e-3 - 1) < 1e-3
    assert after["max_normal_growth"] < 0.5 and after["max_skew_deg"] < before["max_skew_deg"] + 5
    assert compressor_elliptic.elliptic["smoothing_passes"] == [5, 0]


def test_elliptic_passage_keeps_its_boundaries_and_periodic_pairs(compressor, compressor_elliptic):
    a, b = compressor.grid.points, compressor_elliptic.grid.points
    for edge in (np.s_[0], np.s_[-1], np.s_[:, 0], np.s_[:, -1]):
        np.testing.assert_array_equal(b[edge], a[edge])
    assert not np.allclose(b[1:-1, 1:-1], a[1:-1, 1:-1], atol=1e-4)
    assert compressor_elliptic.report()["periodic_max_mismatch"] <= 1e-15
    assert compressor_elliptic.shift == compressor.shift


def test_elliptic_blunt_passage_smooths_the_passage_and_keeps_the_base_block():
    blunt = naca("6412", n=1001, sharp_te=False)
    algebraic = cascade_grid(blunt, 1.0, stagger=30, ni=121, nj=41)
    smoothed = cascade_grid(blunt, 1.0, stagger=30, ni=121, nj=41, method="elliptic")
    r = smoothed.report()
    assert r["converged"] and r["folded_cells"] == 0 and r["wall_orthogonality_max_deviation_deg"] < 0.05
    np.testing.assert_array_equal(smoothed.multiblock.blocks[1].points, algebraic.multiblock.blocks[1].points)
    smoothed.multiblock.check(1e-12)


@pytest.mark.parametrize("kwargs, message", [
    (dict(method="spline"), "method must be one of algebraic, elliptic"),
    (dict(method="elliptic", topology="O"), "for H-type passages, not O"),
    (dict(method="elliptic", topology="C"), "for H-type passages, not C"),
    (dict(method="elliptic", tolerance=0), "tolerance must be positive"),
    (dict(method="elliptic", max_iterations=0), "max_iterations"),
])
def test_elliptic_method_bad_input(kwargs, message):
    with pytest.raises(meshloom.InputError, match=message):
        cascade_grid("0012", 1.0, stagger=20, ni=61, nj=21, **kwargs)


def test_an_unfinished_elliptic_passage_says_so():
    r = cascade_grid("0012", 1.0, stagger=20, ni=61, nj=21, method="elliptic", max_iterations=3).report()
    assert r["converged"] is False and r["elliptic_iterations"] == 3
    assert any("did not converge" in note for note in r["notes"])
