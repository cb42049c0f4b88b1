"""Index-shifted periodic matching of cascade passage grids (cascade/periodic_shift.py): point i of the
lower periodic line paired with point i + m of the upper one, so that the lines across the inflow
and outflow extensions run nearly normal to the flow."""

import importlib
import json
import math

import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.cascade.cascade_grid import cascade_grid
from meshloom.cascade.periodic_shift import best_shift, deviations, resolve_shift, shifted_pairs
from meshloom.cli import main
from meshloom.io import read_cgns, write_cgns
from meshloom.structured.multiblock import face_points
from meshloom.structured.quality import grid_quality

from conftest import corner_cross_products

COMPRESSOR = dict(inlet_angle=45, outlet_angle=15)  # NACA 6412, pitch 0.8 (stagger 30)
# The cases of the comparison (benchmarks/cascade_shift.py): blade, pitch, angles.
CASES = [("6412", 0.8, COMPRESSOR), ("6412", 1.0, dict(stagger=30)), ("0012", 1.0, dict(stagger=45)),
         ("0012", 0.9, dict(stagger=-40)), ("6412", 1.0, dict(stagger=60)),
         ("6412", 0.8, dict(inlet_angle=20, outlet_angle=-60)),
         ("6412", 0.9, dict(inlet_angle=0, outlet_angle=-65, stagger=-35))]


@pytest.fixture(scope="module")
def rows():
    """Default (auto) and axial grids of the compressor row for every topology, a turbine-like row
    (negative shifts) and a blunt trailing edge (the downstream pair spans two blocks)."""
    out = {}
    for topology in ("H", "O", "C"):
        for shift in ("auto", "none"):
            out[topology, shift] = cascade_grid("6412", 0.8, topology=topology, periodic_shift=shift, **COMPRESSOR)
    out["turbine"] = cascade_grid("0012", 0.9, stagger=-40)
    out["blunt"] = cascade_grid(naca("6412", n=1001, sharp_te=False), 0.8, **COMPRESSOR)
    out["blunt-negative"] = cascade_grid(naca("6412", n=1001, sharp_te=False), 0.8, periodic_shift=(3, -4),
                                         **COMPRESSOR)
    return out


SHIFTED = [("H", "auto"), ("O", "auto"), ("C", "auto"), "turbine", "blunt", "blunt-negative"]


def test_auto_shifts_the_staggered_rows(rows):
    assert rows["H", "auto"].shift[0] > 0 and rows["H", "auto"].shift[1] > 0   # flow toward +y: partner upstream
    assert rows["turbine"].shift[0] < 0 and rows["turbine"].shift[1] < 0       # toward -y
    for topology in ("O", "C"):
        assert rows[topology, "auto"].shift[1] > 0
    for topology in ("H", "O", "C"):
        assert rows[topology, "none"].shift == (0, 0)
        assert rows[topology, "auto"].report()["periodic_shift"] == list(rows[topology, "auto"].shift)


def test_extension_skew_drops_below_the_measured_figures(rows):
    # Measured with the default auto shifts (H: (12, 6)); the axial grids have 61 and 23 deg.
    h, h_old = rows["H", "auto"].report(), rows["H", "none"].report()
    assert h["max_skew_deg_inflow"] < 50 < h_old["max_skew_deg_inflow"]
    assert h["max_skew_deg_outflow"] < 15 < h_old["max_skew_deg_outflow"]
    assert h["median_skew_deg"] < 0.7 * h_old["median_skew_deg"]
    for topology in ("O", "C"):  # only the outflow is shifted here (see the module documentation)
        new, old = rows[topology, "auto"].report(), rows[topology, "none"].report()
        assert new["max_skew_deg_outflow"] < old["max_skew_deg_outflow"]
        assert new["median_skew_deg"] < 0.7 * old["median_skew_deg"]
    turbine, turbine_old = rows["turbine"].report(), cascade_grid("0012", 0.9, stagger=-40,
                                                                  periodic_shift="none").report()
    assert turbine["max_skew_deg_inflow"] < 50 < turbine_old["max_skew_deg_inflow"]
    assert turbine["max_skew_deg_outflow"] < 50 < turbine_old["max_skew_deg_outflow"]


# Staggered H rows where the shifted matching must win: (case, expected sign of the shifts).
STAGGERED_H = [(("6412", 0.8, COMPRESSOR), 1), (("6412", 1.0, dict(stagger=30)), 1),
               (("0012", 0.9, dict(stagger=-40)), -1)]


@pytest.mark.parametrize("case,sign", STAGGERED_H)
def test_auto_shifts_staggered_h_rows_and_beats_axial_in_the_extensions(case, sign):
    code, pitch, angles = case
    new = cascade_grid(code, pitch, **angles)
    old = cascade_grid(code, pitch, periodic_shift="none", **angles)
    assert new.shift != (0, 0) and all(sign * m > 0 for m in new.shift), new.shift
    r, r_old = new.report(), old.report()
    assert r["max_skew_deg_inflow"] < r_old["max_skew_deg_inflow"]
    assert r["max_skew_deg_outflow"] < r_old["max_skew_deg_outflow"]
    assert r["median_skew_deg"] < r_old["median_skew_deg"]
    # The shifted grid was chosen, so its worst passage cell is no worse than the axial one's.
    skew = [np.nanmax(grid_quality(g.grid).fields["max_angle_deviation_deg"]) for g in (new, old)]
    assert skew[0] <= skew[1] and r["folded_cells"] == 0


@pytest.mark.parametrize("case", SHIFTED)
def test_no_block_folds(rows, case):
    result = rows[case]
    assert result.shift != (0, 0)
    for b in result.multiblock.blocks:
        assert corner_cross_products(b.points).min() > 0, b.name
    assert result.report()["folded_cells"] == 0
    passage = result.multiblock.blocks[0 if result.topology == "H" else 1]
    assert passage.index_shape == (161, 49)  # ni x nj whatever the shift


@pytest.mark.parametrize("case", SHIFTED)
def test_periodic_points_are_one_pitch_apart_with_the_offset(rows, case):
    result = rows[case]
    m1, m2 = result.shift
    periodic = {c.name: c for c in result.multiblock.connections if c.translation is not None
                and c.name.startswith("periodic")}
    up = periodic["periodic_upstream"]
    assert up.range_b[0] - up.range_a[0] == m1 and up.range_b[1] - up.range_a[1] == m1
    if result.topology == "H" and result.base is None:
        down = periodic["periodic_downstream"]
        assert down.range_b[0] - down.range_a[0] == m2
    for c in periodic.values():
        a, b = c.faces(result.multiblock.blocks)  # A's points + the translation, B's points
        assert np.abs(a - b).max() <= 1e-12
        assert abs(abs(c.translation[1]) - result.pitch) < 1e-15 and c.translation[0] == 0.0
    assert result.report()["periodic_max_mismatch"] <= 1e-12


@pytest.mark.parametrize("case", SHIFTED)
def test_connections_and_patches_cover_every_edge_once(rows, case):
    """Every connected point pair coincides (after the translation), and along every face each
    segment is either connected or a (non-periodic) boundary patch, never both or neither (saw
    teeth included); periodic patches lie on periodic connections."""
    multi = rows[case].multiblock
    multi.check(1e-12)
    blocks = multi.blocks
    faces = [(n, f) for n, b in enumerate(blocks) for f in ("imin", "imax", "jmin", "jmax")]
    cover = {key: np.zeros(face_points(blocks[key[0]], key[1]).shape[0] - 1, int) for key in faces}
    periodic = {key: np.zeros_like(cover[key]) for key in faces}
    for c in multi.connections:
        (ra,), (rb,) = c.ranges(blocks)
        for key, (first, last) in (((c.block_a, c.face_a), ra), ((c.block_b, c.face_b), rb)):
            cover[key][first:last] += 1
            periodic[key][first:last] += c.translation is not None
    for p in multi.boundaries:
        first, last = (0, len(cover[p.block, p.face])) if p.range is None else p.range
        if p.kind == "periodic":
            assert np.all(periodic[p.block, p.face][first:last] == 1), p
        else:
            cover[p.block, p.face][first:last] += 1
    for key, count in cover.items():
        assert np.all(count == 1), (blocks[key[0]].name, key[1], np.flatnonzero(count != 1))


def test_saw_teeth_are_inflow_and_outflow(rows):
    result = rows["H", "auto"]
    m1, m2 = result.shift
    ni = result.grid.index_shape[0]
    patches = {(p.face, p.range): p.kind for p in result.multiblock.boundaries}
    assert patches["jmax", (0, m1)] == "inflow"            # the upper line runs m1 points past the inlet
    assert patches["jmin", (ni - 1 - m2, ni - 1)] == "outflow"
    g = result.grid.points
    # The lines across the inflow extension run near the normal to the flow (45 deg) ...
    d = g[5, -1] - g[5, 0]
    assert abs(math.degrees(math.atan2(d[1], d[0])) - 135) < 20
    # ... where the axial grid's are tangential (90 deg).
    d = rows["H", "none"].grid.points[5, -1] - rows["H", "none"].grid.points[5, 0]
    assert math.degrees(math.atan2(d[1], d[0])) == pytest.approx(90, abs=1e-9)


@pytest.mark.parametrize("case", [("H", "auto"), ("O", "auto"), ("C", "auto"), "turbine", "blunt-negative"])
def test_cgns_round_trip_passes_cgnscheck(rows, case, tmp_path, cgnscheck):
    result = rows[case]
    path = tmp_path / "shifted.cgns"
    write_cgns(path, result.multiblock)
    back = read_cgns(path)
    assert [b.index_shape for b in back.blocks] == [b.index_shape for b in result.multiblock.blocks]
    by_name = {c.name: c for c in back.connections}
    assert len(by_name) == len(result.multiblock.connections)
    for c in result.multiblock.connections:
        r = by_name[c.name]  # the shifted PointRange / PointRangeDonor come back (either side first)
        sides = lambda x, blocks: {(x.block_a, x.face_a, x.ranges(blocks)[0]),  # noqa: E731
                                   (x.block_b, x.face_b, x.ranges(blocks)[1])}
        assert sides(r, back.blocks) == sides(c, result.multiblock.blocks)
        assert back.mismatch(r) <= 1e-12
    def patches(multi):  # whole-face patches as their full point range
        return sorted((p.block, p.face, p.kind, p.range or (0, face_points(multi.blocks[p.block], p.face).shape[0] - 1))
                      for p in multi.boundaries)

    assert patches(back) == patches(result.multiblock)
    cgnscheck(path)


def test_explicit_shifts_are_kept():
    r = cascade_grid("6412", 0.8, periodic_shift=(4, 3), **COMPRESSOR)
    assert r.shift == (4, 3)
    both = cascade_grid("6412", 0.8, periodic_shift=2, **COMPRESSOR)
    assert both.shift == (2, 2)
    assert both.walls[1][1][0] - both.walls[0][1][0] == 2  # blade 1's LE two points later


@pytest.mark.parametrize("bad", ["sideways", 1.5, True, (1, 2, 3), ("a", 1), [1.0, 2], None])
def test_bad_shift_values_raise_input_error(bad):
    with pytest.raises(meshloom.InputError, match="periodic_shift"):
        cascade_grid("6412", 0.8, periodic_shift=bad, **COMPRESSOR)


def test_shifts_larger_than_the_extensions_raise_input_error():
    with pytest.raises(meshloom.InputError, match="periodic shift"):
        cascade_grid("6412", 0.8, periodic_shift=(-200, 0), **COMPRESSOR)
    with pytest.raises(meshloom.InputError, match="periodic shift"):
        cascade_grid("6412", 0.8, periodic_shift=(0, 300), **COMPRESSOR)
    with pytest.raises(meshloom.InputError, match="even"):
        cascade_grid("6412", 0.8, topology="O", periodic_shift=(0, 3), **COMPRESSOR)


def test_resolve_shift():
    assert resolve_shift("auto") == "auto" and resolve_shift(" None ") == (0, 0)
    assert resolve_shift(3) == (3, 3) and resolve_shift((2, -5)) == (2, -5) and resolve_shift(np.int64(1)) == (1, 1)


def test_best_shift_makes_uniformly_spaced_lines_normal():
    # A straight line along 30 deg with spacing h: the normal from a point meets the line one pitch
    # up s sin(30 deg) upstream, so m = s sin(beta) / h pairs every point exactly.
    h, s, beta = 0.05, 1.0, 30.0
    d = np.array([math.cos(math.radians(beta)), math.sin(math.radians(beta))])
    line = np.arange(41)[:, None] * h * d
    m = best_shift(line, s, beta, 30, blade_at_start=False)
    assert m == 10
    assert deviations(line, s, beta, m, False).max() < 1e-9
    assert deviations(line, s, beta, 0, False).min() == pytest.approx(beta)
    down = line * [1.0, -1.0]  # along -30 deg: the partner lies downstream
    assert best_shift(down, s, -beta, 30, blade_at_start=True) == -10


def test_shifted_pairs_ranges():
    up, down, teeth = shifted_pairs(10, 30, 50, 3, -2)
    assert up == ((0, 10), (3, 13)) and down == ((30, 50), (28, 48))
    assert teeth == [("jmax", (0, 3), "inflow"), ("jmax", (48, 50), "outflow")]
    up, down, teeth = shifted_pairs(10, 30, 50, -3, 2)
    assert up == ((3, 10), (0, 7)) and down == ((30, 48), (32, 50))
    assert teeth == [("jmin", (0, 3), "inflow"), ("jmin", (48, 50), "outflow")]


def test_cli_periodic_shift(tmp_path, capsys):
    out = tmp_path / "row.x"
    assert main(["cascade", "--naca", "6412", "--pitch", "0.8", "--inlet-angle", "45", "--outlet-angle", "15",
                 "--periodic-shift", "4,3", "-o", str(out)]) == 0
    assert json.loads((tmp_path / "row-report.json").read_text())["periodic_shift"] == [4, 3]
    assert main(["cascade", "--naca", "6412", "--pitch", "0.8", "--stagger", "30", "--periodic-shift", "none",
                 "-o", str(out)]) == 0
    assert json.loads((tmp_path / "row-report.json").read_text())["periodic_shift"] == [0, 0]
    assert main(["cascade", "--naca", "6412", "--pitch", "0.8", "--stagger", "30", "--periodic-shift", "lots",
                 "-o", str(out)]) != 0
    assert "periodic_shift" in capsys.readouterr().err


def test_su2_markers_take_the_saw_teeth(rows, tmp_path):
    from meshloom.io import write_su2

    result = rows["H", "auto"]
    m1, m2 = result.shift
    nj = result.grid.index_shape[1]
    write_su2(tmp_path / "row.su2", result.multiblock)
    text = (tmp_path / "row.su2").read_text().split()
    counts = {text[k + 1]: int(text[k + 3]) for k, word in enumerate(text) if word == "MARKER_TAG="}
    assert counts["inflow"] == nj - 1 + m1 and counts["outflow"] == nj - 1 + m2
    assert counts["periodic_lower"] == counts["periodic_upper"]  # every periodic edge has its partner


STEEP_C = [("6412", 1.0, dict(stagger=60)), ("0012", 1.0, dict(stagger=45)), ("0012", 0.9, dict(stagger=-40))]


@pytest.mark.parametrize("code,pitch,angles", STEEP_C)
@pytest.mark.parametrize("topology", ["H", "O", "C"])
def test_steep_rows_build_without_dart_cells_or_raise(code, pitch, angles, topology):
    # A dart-shaped cell has a positive centre Jacobian but a non-positive one at its reflex corner.
    try:
        result = cascade_grid(code, pitch, topology=topology, **angles)
    except meshloom.MeshingError as error:
        assert "cell (i=" in str(error) and "block" in str(error)
        return
    for b in result.multiblock.blocks:
        assert grid_quality(b).summary["nonpositive_corner_jacobians"] == 0, (b.name, result.shift)
    assert result.report()["folded_cells"] == 0


def test_thick_c_block_at_a_steep_outlet_raises_and_a_thinner_one_builds():
    # The C block's ends are held on the outlet plane: 0.1 chords thick at stagger 60 its end cells are darts.
    with pytest.raises(meshloom.MeshingError, match="C block around the blade folds.*o_thickness"):
        cascade_grid("6412", 1.0, topology="C", stagger=60, o_thickness=0.1)
    result = cascade_grid("6412", 1.0, topology="C", stagger=60, o_thickness=0.05)
    for b in result.multiblock.blocks:
        assert grid_quality(b).fields["min_corner_jacobian"].min() > 0, b.name


@pytest.mark.parametrize("stagger", [-45, 40, 60])
def test_default_c_block_thins_itself_where_the_thick_one_folds(stagger):
    # Without o_thickness a C block that folds at 0.1 chords is built 0.05 thick, and says so.
    result = cascade_grid("6412", 1.0, topology="C", stagger=stagger)
    assert any("built 0.05 chords thick" in note for note in result.notes)
    assert result.report()["folded_cells"] == 0
    for b in result.multiblock.blocks:
        assert grid_quality(b).fields["min_corner_jacobian"].min() > 0, b.name
    c_block = result.multiblock.blocks[0].points
    assert np.linalg.norm(c_block[c_block.shape[0] // 2, -1] - c_block[c_block.shape[0] // 2, 0]) < 0.06


def test_default_c_block_keeps_its_thickness_where_it_builds():
    result = cascade_grid("6412", 1.0, topology="C", stagger=20)
    assert not any("chords thick" in note for note in result.notes)
    c_block = result.multiblock.blocks[0].points
    assert np.linalg.norm(c_block[c_block.shape[0] // 2, -1] - c_block[c_block.shape[0] // 2, 0]) > 0.09


@pytest.mark.parametrize("where", ["blade", "wake"])
def test_a_c_block_fold_away_from_the_outlet_plane_is_raised_not_rebuilt(monkeypatch, where):
    # Only folds in the C block's two end columns (on the outlet plane) earn the thinner rebuild;
    # one anywhere else (over the blade, or inside a wake half) is a MeshingError, built once.
    hyperbolic_module = importlib.import_module("meshloom.structured.hyperbolic")  # the package's name is the function

    real, thicknesses = hyperbolic_module.hyperbolic, []

    def folding(curve, distances, **kw):
        grid = real(curve, distances, **kw)
        thicknesses.append(float(distances[-1]))
        p = grid.points
        i = p.shape[0] // 2 if where == "blade" else 4  # the 5th column from the lower end: off the plane
        p[i, 2] = p[i, 2] + 3 * (p[i, 1] - p[i, 2])  # the point pulled back under the first line
        return grid

    monkeypatch.setattr(hyperbolic_module, "hyperbolic", folding)
    with pytest.raises(meshloom.MeshingError, match="C block around the blade folds") as error:
        cascade_grid("6412", 1.0, topology="C", stagger=20)
    assert type(error.value) is meshloom.MeshingError  # not the outlet-plane fold that is retried
    assert thicknesses == [pytest.approx(0.1)]


def test_a_c_block_fold_on_the_outlet_plane_is_rebuilt_thinner(monkeypatch):
    # The same injected fold in an end column takes the retry, and the rebuilt block is kept.
    hyperbolic_module = importlib.import_module("meshloom.structured.hyperbolic")  # the package's name is the function

    real, thicknesses = hyperbolic_module.hyperbolic, []

    def folding(curve, distances, **kw):
        grid = real(curve, distances, **kw)
        thicknesses.append(float(distances[-1]))
        if len(thicknesses) == 1:
            p = grid.points
            p[-2, 2] = p[-2, 2] + 3 * (p[-2, 1] - p[-2, 2])
        return grid

    monkeypatch.setattr(hyperbolic_module, "hyperbolic", folding)
    result = cascade_grid("6412", 1.0, topology="C", stagger=20)
    assert thicknesses == [pytest.approx(0.1), pytest.approx(0.05)]
    assert any("built 0.05 chords thick" in note for note in result.notes)
    assert result.report()["folded_cells"] == 0


def test_default_c_block_thins_again_where_the_thinner_one_still_folds_on_the_outlet_plane():
    # NACA 23012 at stagger -60: 0.05 chords still folds at the outlet plane, 0.025 builds.
    with pytest.raises(meshloom.MeshingError, match="C block around the blade folds"):
        cascade_grid("23012", 0.6, stagger=-60, topology="C", ni=241, nj=65, first_cell=1e-4, o_thickness=0.05)
    result = cascade_grid("23012", 0.6, stagger=-60, topology="C", ni=241, nj=65, first_cell=1e-4)
    assert any("built 0.025 chords thick" in note for note in result.notes)
    assert not any("built 0.05 chords thick" in note for note in result.notes)
    assert result.report()["folded_cells"] == 0


def test_a_c_block_folding_on_the_outlet_plane_at_every_thickness_names_them(monkeypatch):
    hyperbolic_module = importlib.import_module("meshloom.structured.hyperbolic")
    real, thicknesses = hyperbolic_module.hyperbolic, []

    def folding(curve, distances, **kw):  # every C block gets a dart in an end column
        grid = real(curve, distances, **kw)
        thicknesses.append(float(distances[-1]))
        p = grid.points
        p[-2, 2] = p[-2, 2] + 3 * (p[-2, 1] - p[-2, 2])
        return grid

    monkeypatch.setattr(hyperbolic_module, "hyperbolic", folding)
    with pytest.raises(meshloom.MeshingError, match=r"at every thickness tried \(0\.1, 0\.05, 0\.025 chords"):
        cascade_grid("6412", 1.0, topology="C", stagger=20)
    assert thicknesses == [pytest.approx(0.1), pytest.approx(0.05), pytest.approx(0.025)]


def test_an_explicit_c_block_thickness_that_folds_at_the_outlet_is_a_plain_meshing_error():
    # No retry for a thickness the user chose, and no private exception class in their traceback.
    with pytest.raises(meshloom.MeshingError, match="C block around the blade folds") as error:
        cascade_grid("0012", 1.0, stagger=10, topology="C", o_thickness=2)
    assert type(error.value) is meshloom.MeshingError


def test_a_failed_thinner_c_block_says_the_default_was_thinned():
    # The 0.1-chord block folds at the outlet plane; 16 layers from 0.005 do not fit in 0.05 chords.
    # The refusal named "o_thickness 0.05", which the user never gave.
    with pytest.raises(meshloom.InputError, match=r"default 0\.1-chord C block folds where its ends meet the outlet "
                                                  r"plane .* 0\.05-chord one tried instead fails: first cell"):
        cascade_grid("2412", 1.5, topology="C", stagger=60, ni=241, nj=33, first_cell=0.005, o_layers=16,
                     periodic_shift="none")


def test_report_counts_dart_cells_as_folded():
    result = cascade_grid("6412", 0.8, **COMPRESSOR)
    block = result.multiblock.blocks[0]
    i, j = 80, 20  # pull one corner across its cell's diagonal: a dart, centre Jacobian still positive
    p = block.points
    p[i + 1, j + 1] = p[i, j] + 0.4 * (p[i + 1, j + 1] - p[i, j])
    q = grid_quality(block)
    assert q.folded == 0 and q.summary["nonpositive_corner_jacobians"] == 1
    assert result.report()["folded_cells"] == q.summary["nonpositive_corner_jacobians"]


def test_each_wall_keeps_its_own_hermite_part(rows):
    # Shifted, blade 1's LE is m1 points after blade 0's: the suction side's orthogonal part starts
    # at its own nose, as in the axial grid, not m1 points later at the pressure side's.
    new, old = rows["H", "auto"].report(), rows["H", "none"].report()
    (a0, b0), (a1, b1) = new["orthogonal_part_i_by_wall"]
    assert a0 == old["orthogonal_part_i_by_wall"][0][0] and a1 - a0 == rows["H", "auto"].shift[0]
    g = rows["H", "auto"].grid.points
    for (a, b), (j0, j1) in zip(((a0, b0), (a1, b1)), ((0, 1), (-1, -2))):
        wall, first = g[a:b + 1, j0], g[a:b + 1, j1]
        t = np.gradient(wall, axis=0)
        t /= np.linalg.norm(t, axis=1)[:, None]
        off = (first - wall)[1:-1]
        t = t[1:-1]
        height = np.abs(t[:, 0] * off[:, 1] - t[:, 1] * off[:, 0])
        assert np.all(np.abs(np.einsum("ij,ij->i", t, off)) < 0.02 * height)  # within about 1 deg of the normal
        np.testing.assert_allclose(height, 1e-3, rtol=0.01)
    assert new["wall_orthogonality_max_deviation_deg_orthogonal_part"] < 1.0


@pytest.mark.parametrize("bad", ["+-3", "²", "3,", "1,2,3", "--3"])
def test_cli_rejects_malformed_shifts_with_a_message(bad, tmp_path, capsys):
    out = tmp_path / "row.x"
    assert main(["cascade", "--naca", "6412", "--pitch", "0.8", "--stagger", "30", f"--periodic-shift={bad}",
                 "-o", str(out)]) != 0
    assert "periodic_shift" in capsys.readouterr().err and not out.exists()


def test_cli_accepts_signed_and_spaced_shifts(tmp_path):
    out = tmp_path / "row.x"
    assert main(["cascade", "--naca", "6412", "--pitch", "0.8", "--stagger", "30", "--periodic-shift=+4, 3",
                 "-o", str(out)]) == 0
    assert json.loads((tmp_path / "row-report.json").read_text())["periodic_shift"] == [4, 3]


@pytest.mark.parametrize("shift,side", [((60, 0), "upstream"), ((-60, 0), "upstream"), ((0, 60), "downstream"),
                                        ((0, -60), "downstream"), ((70, 48), "upstream"), ((0, 2**70), "downstream")])
def test_h_shifts_are_bounded_on_both_sides(shift, side):
    # 161 points, 80 on the blade: the upstream line has 33 points, the downstream one 50.
    limit = 31 if side == "upstream" else 48
    with pytest.raises(meshloom.InputError, match=f"{side} offset .* at most {limit}"):
        cascade_grid("6412", 0.8, periodic_shift=shift, **COMPRESSOR)
    m1, m2 = shift
    inside = (int(math.copysign(limit, m1)) if side == "upstream" else 0,
              int(math.copysign(limit, m2)) if side == "downstream" else 0)
    try:  # at the limit the offset is accepted (the grid may still fold or turn inside out, named as such)
        cascade_grid("6412", 0.8, periodic_shift=inside, **COMPRESSOR)
    except (meshloom.InputError, meshloom.MeshingError) as error:
        assert "out of range" not in str(error)


@pytest.mark.parametrize("topology,shift,message", [
    ("C", (1000, 1000), "downstream offset 1000 is out of range"),
    ("O", (1000, 1000), "upstream offset 1000 is out of range"),
    ("O", (0, 3), "differ by an even number of points \\(they differ by 3\\)"),
    ("C", (0, 3), "differ by an even number of points \\(they differ by -3\\)"),
    ("O", (0, 400), "may differ by at most"),
])
def test_o_and_c_shift_errors_name_the_failed_condition(topology, shift, message):
    with pytest.raises(meshloom.InputError, match=message) as error:
        cascade_grid("6412", 0.8, topology=topology, periodic_shift=shift, **COMPRESSOR)
    if "even" not in message:
        assert "even" not in str(error.value)


def test_explicit_shift_worse_than_axial_gets_a_note():
    axial = cascade_grid("6412", 0.8, periodic_shift="none", **COMPRESSOR)
    skew = lambda r: float(np.nanmax(grid_quality(r.grid).fields["max_angle_deviation_deg"]))  # noqa: E731
    for shift in [(1, 1), (12, 6), (0, -40)]:
        result = cascade_grid("6412", 0.8, periodic_shift=shift, **COMPRESSOR)
        noted = [n for n in result.notes if "worst passage cell" in n]
        worse = skew(result) > skew(axial) or skew(result) > 80
        assert bool(noted) == worse, (shift, skew(result), skew(axial))
        if noted:
            assert f"{skew(result):.1f} deg" in noted[0] and f"{skew(axial):.1f} deg" in noted[0]
    assert not [n for n in axial.notes if "worst passage cell" in n]
    assert skew(cascade_grid("6412", 0.8, periodic_shift=(1, 1), **COMPRESSOR)) > 80  # the case that prompted it


def test_spacing_jump_at_the_leading_edge_is_noted(rows):
    for key in (("H", "auto"), ("H", "none")):
        result = rows[key]
        g = result.grid.points
        noted = [n for n in result.notes if "spacing next to the leading edge" in n]
        (_, (i0, _)), (_, (j0, _)) = result.walls
        for line, i in ((g[:, 0], i0), (g[:, -1], j0)):
            d = np.linalg.norm(np.diff(line, axis=0), axis=1)
            jump = d[i - 1] / d[i]  # the periodic line's last spacing against the blade's first
            assert bool(noted) == (jump > 1.2), (key, jump)
            if noted:
                assert f"{jump:.2g} times" in noted[0]
                # The report's tangential growth sees the jump (it is the largest along i).
                assert result.report()["max_tangential_growth"] >= jump - 1 - 1e-9
