"""Cascade passage grids around blades with blunt trailing edges: the O block closes around the
base; C- and H-type passages have a base block behind it, connected along both TE lines."""

import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.cascade.blunt_edge import base_block, base_point_count, blunt_o_loop
from meshloom.cascade.cascade_grid import cascade_grid
from meshloom.io import read_cgns, write_cgns

from conftest import corner_cross_products

ROW = dict(inlet_angle=45, outlet_angle=15, ni=161, nj=49, first_cell=1e-3)


def open_te_section(thickness=0.15, camber=0.04, position=0.4, n=121):
    """Selig coordinates of a NACA-type 4-digit section whose last thickness coefficient (-0.095
    instead of -0.1015 or -0.1036) leaves a trailing edge 1.3 % of the chord thick."""
    beta = np.linspace(0.0, np.pi, n)
    x = 0.5 * (1 - np.cos(beta))
    yt = 5 * thickness * (0.2969 * np.sqrt(x) - 0.126 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.095 * x**4)
    front = x < position
    yc = np.where(front, camber / position**2 * (2 * position * x - x**2),
                  camber / (1 - position) ** 2 * (1 - 2 * position + 2 * position * x - x**2))
    th = np.arctan(np.where(front, 2 * camber / position**2, 2 * camber / (1 - position) ** 2) * (position - x))
    upper = np.stack([x - yt * np.sin(th), yc + yt * np.cos(th)], axis=-1)
    lower = np.stack([x + yt * np.sin(th), yc - yt * np.cos(th)], axis=-1)
    return np.vstack([upper[::-1], lower[1:]])


@pytest.fixture(scope="module")
def dat_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("blunt") / "open-te.dat"
    points = open_te_section()
    path.write_text("open TE 4415\n" + "".join(f"{x:.8f} {y:.8f}\n" for x, y in points))
    return path


@pytest.fixture(scope="module")
def rows(dat_file):
    """Every topology around a blunt NACA 6412 and around the open-TE file section."""
    out = {}
    for topology in ("O", "C", "H"):
        out[topology, "naca"] = cascade_grid(naca("6412", n=1001, sharp_te=False), 0.8, topology=topology, **ROW)
        out[topology, "dat"] = cascade_grid(str(dat_file), 0.9, topology=topology, **ROW)
    return out


@pytest.fixture(scope="module")
def rows_axial(dat_file):
    """The H-type rows with the axial (unshifted) periodic matching: point i <-> point i."""
    return {("H", "naca"): cascade_grid(naca("6412", n=1001, sharp_te=False), 0.8, topology="H",
                                        periodic_shift="none", **ROW),
            ("H", "dat"): cascade_grid(str(dat_file), 0.9, topology="H", periodic_shift="none", **ROW)}


CASES = [(t, b) for t in ("O", "C", "H") for b in ("naca", "dat")]


def block(result, name):
    return next(b.points for b in result.multiblock.blocks if b.name == name)


def connection(result, name):
    return next(c for c in result.multiblock.connections if c.name == name)


def test_base_point_count_is_odd_and_follows_the_spacing():
    assert base_point_count(0.0025, 0.01) == 3
    for gap, ds in ((0.013, 0.001), (0.02, 0.004), (0.05, 0.01)):
        n = base_point_count(gap, ds)
        assert n % 2 == 1 and gap / (n - 1) <= ds < gap / (n - 3)


def test_blunt_o_loop_starts_in_the_middle_of_the_base():
    placed = np.array([[1.0, 0.1], [0.5, 0.2], [0.0, 0.0], [0.5, -0.2], [1.0, -0.1]])  # Selig, 2n - 1 = 5
    base = np.array([[1.0, -0.1], [1.0, -0.05], [1.0, 0.0], [1.0, 0.05], [1.0, 0.1]])
    loop = blunt_o_loop(placed, base)
    assert len(loop) == 5 + 3
    np.testing.assert_array_equal(loop[0], [1.0, 0.0])
    n = (len(loop) + 2) // 2
    np.testing.assert_array_equal(loop[n - 1], [0.0, 0.0])  # the LE in the middle
    area = 0.5 * np.sum(loop[:, 0] * np.roll(loop[:, 1], -1) - np.roll(loop[:, 0], -1) * loop[:, 1])
    assert area < 0  # clockwise


def test_base_block_keeps_its_sides():
    lower = np.stack([np.linspace(1, 3, 9), np.linspace(-0.1, 0.4, 9)], axis=-1)
    upper = lower + [0.0, 0.2]
    base = np.stack([np.ones(5), np.linspace(-0.1, 0.1, 5)], axis=-1)
    p = base_block(base, lower, upper)
    assert p.shape == (9, 5, 2)
    np.testing.assert_array_equal(p[:, 0], lower)
    np.testing.assert_array_equal(p[:, -1], upper)
    np.testing.assert_allclose(p[0], base, atol=1e-15)
    assert corner_cross_products(p).min() > 0


@pytest.mark.parametrize("case", CASES)
def test_no_block_folds(rows, case):
    result = rows[case]
    for b in result.multiblock.blocks:
        assert corner_cross_products(b.points).min() > 0, b.name
    assert result.report()["folded_cells"] == 0
    assert result.base is not None and len(result.base) % 2 == 1
    assert block(result, "passage").shape == (161, 49, 2)  # ni x nj whatever the base takes


@pytest.mark.parametrize("case", CASES)
def test_periodic_points_match_one_pitch_apart(rows, case):
    result = rows[case]
    multi = result.multiblock
    periodic = [c for c in multi.connections if c.translation is not None]
    names = {"O": {"periodic_upstream", "periodic_downstream", "o-lower"},
             "C": {"periodic_upstream", "c-lower"},
             "H": {"periodic_upstream", "periodic_downstream"}}[case[0]]
    assert {c.name for c in periodic} == names
    for c in periodic:
        a, b = c.faces(multi.blocks)
        assert a.shape == b.shape and np.abs(a - b).max() <= 1e-12
        assert abs(abs(c.translation[1]) - result.pitch) < 1e-15 and c.translation[0] == 0
    assert result.report()["periodic_max_mismatch"] <= 1e-12
    multi.check(1e-12)


@pytest.mark.parametrize("case", CASES)
def test_cgns_round_trip_passes_cgnscheck(rows, case, tmp_path, cgnscheck):
    result = rows[case]
    path = tmp_path / "blunt.cgns"
    write_cgns(path, result.multiblock)
    back = read_cgns(path)
    assert [b.points.shape for b in back.blocks] == [b.points.shape for b in result.multiblock.blocks]
    for got, want in zip(back.blocks, result.multiblock.blocks):
        np.testing.assert_array_equal(got.points, want.points)
    assert sorted(c.name for c in back.connections) == sorted(c.name for c in result.multiblock.connections)
    assert {p.kind for p in back.boundaries} == {"wall", "inflow", "outflow", "periodic"}
    back.check(1e-9)
    cgnscheck(path)


@pytest.mark.parametrize("blade", ["naca", "dat"])
def test_o_block_closes_around_the_base(rows, blade):
    result = rows["O", blade]
    o = block(result, "o-block")
    wall = o[:, 0]
    assert np.array_equal(o[0], o[-1])  # the branch cut
    # Every base point is on the wall loop, and the loop starts at the base's middle point.
    for q in result.base:
        assert np.min(np.linalg.norm(wall - q, axis=1)) < 1e-14
    np.testing.assert_array_equal(wall[0], result.base[len(result.base) // 2])
    # Away from the base corners the lines leave the wall orthogonally with the first cell.
    tangent = np.gradient(wall, axis=0)
    off = o[:, 1] - wall
    cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
    angle = np.degrees(np.arctan2(np.abs(np.einsum("ij,ij->i", tangent, off)), np.abs(cross)))
    height = np.abs(cross) / np.linalg.norm(tangent, axis=1)
    k = len(result.base)
    inner = slice(k + 4, len(wall) - k - 4)
    assert angle[inner].max() < 3.0
    np.testing.assert_allclose(height[inner], 1e-3, rtol=0.01)
    r = result.report()  # the base's corners are left out as edges, like a sharp TE
    assert abs(r["first_cell_min"] / 1e-3 - 1) < 0.01 and abs(r["first_cell_max"] / 1e-3 - 1) < 0.01
    # The passage block's j = 0 line holds the O block's outer upper half point for point.
    h = block(result, "passage")
    a0, a1 = connection(result, "o-upper").range_a
    n = (o.shape[0] + 1) // 2
    assert np.array_equal(h[a0:a1 + 1, 0], o[n - 1:, -1])


@pytest.mark.parametrize("topology", ["C", "H"])
@pytest.mark.parametrize("blade", ["naca", "dat"])
def test_base_block_connections_coincide_point_for_point(rows, rows_axial, topology, blade):
    result = rows[topology, blade] if topology == "C" else rows_axial[topology, blade]
    base = block(result, "base")
    # The base block's i = 0 line is the blade's base, a wall.
    np.testing.assert_allclose(base[0], result.base, rtol=0, atol=1e-15)
    patches = [p for p in result.multiblock.boundaries if p.block == len(result.multiblock.blocks) - 1]
    assert {(p.face, p.kind) for p in patches} >= {("imin", "wall"), ("imax", "outflow")}
    te_lower, te_upper = result.blade[-1], result.blade[0]
    n = base.shape[0]
    if topology == "C":
        c = block(result, "c-block")
        assert np.array_equal(base[:, 0], c[:n, 0][::-1])   # lower wake line
        assert np.array_equal(base[:, -1], c[-n:, 0])       # upper wake line
        assert "wake-cut" not in {x.name for x in result.multiblock.connections}
    else:
        h = block(result, "passage")
        assert np.array_equal(base[:, -1], h[-n:, 0])       # the passage's j = 0 line behind the TE
        np.testing.assert_allclose(base[:, 0] + [0.0, result.pitch], h[-n:, -1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(base[0, 0], te_lower, atol=1e-14)
    np.testing.assert_allclose(base[0, -1], te_upper, atol=1e-14)
    # Both lines leave the TE points along the outlet angle and end on one outlet plane.
    for line in (base[:, 0], base[:, -1]):
        d = line[-1] - line[0]
        assert np.degrees(np.arctan2(d[1], d[0])) == pytest.approx(15.0, abs=1e-9)
    assert base[-1, :, 0] == pytest.approx(base[-1, 0, 0], abs=1e-12)
    x_out = 0.5 * (te_lower[0] + te_upper[0]) + 1.5
    assert base[-1, 0, 0] == pytest.approx(x_out, abs=1e-12)
    for x in result.multiblock.connections:
        assert result.multiblock.mismatch(x) <= 1e-12


def test_blunt_c_type_keeps_the_wall_spacing_and_orthogonality(rows):
    r = rows["C", "naca"].report()
    # The largest at the points next to the TE corners, one first cell from them (the surface
    # spacing at a blunt TE is the first cell): 1.6 deg; elsewhere below 1.
    assert r["wall_orthogonality_max_deviation_deg"] < 2.0
    assert abs(r["first_cell_min"] / 1e-3 - 1) < 0.01 and abs(r["first_cell_max"] / 1e-3 - 1) < 0.01


def test_a_finer_trailing_edge_spacing_puts_more_points_on_the_o_blocks_base():
    foil = naca("6412", n=1001, sharp_te=False)
    result = cascade_grid(foil, 0.8, topology="O", te_spacing=5e-4, **dict(ROW, first_cell=1e-4))
    gap = np.linalg.norm(result.base[-1] - result.base[0])
    assert len(result.base) == base_point_count(gap, 5e-4) >= 7
    assert np.ptp(np.linalg.norm(np.diff(result.base, axis=0), axis=1)) < 1e-12  # uniform on the base
    report = result.report()
    assert report["folded_cells"] == 0
    assert report["base_first_cell"] is None and report["base_interface_size_ratio"] is None  # no base block
    assert block(result, "passage").shape == (161, 49, 2)


@pytest.mark.parametrize("topology", ["C", "H"])
def test_base_block_resolves_the_base_like_the_wall(topology):
    from meshloom.airfoil.base_block import base_interface_size_ratio

    first = 1e-4
    result = cascade_grid(naca("6412", n=1001, sharp_te=False), 0.8, topology=topology, **dict(ROW, first_cell=first))
    multi = result.multiblock
    base = block(result, "base")
    assert block(result, "passage").shape == (161, 49, 2)
    # Across the base: the first cell at both corners, growing by at most 1.2 toward the middle.
    across = np.linalg.norm(np.diff(base[0], axis=0), axis=1)
    assert across[0] == pytest.approx(first, rel=1e-3) and across[-1] == pytest.approx(first, rel=1e-3)
    half = len(across) // 2
    assert (across[1:half] / across[:half - 1]).max() <= 1.2 + 1e-3
    # Off the base (a wall): the lines' first points are the first cell from it.
    t = (base[0, -1] - base[0, 0]) / np.linalg.norm(base[0, -1] - base[0, 0])
    off = base[1] - base[0]
    np.testing.assert_allclose(np.abs(off[:, 0] * t[1] - off[:, 1] * t[0]), first, rtol=0.01)
    # The cells on the two sides of the lines from the TE corners are about equally thick.
    ratio = base_interface_size_ratio(multi, len(multi.blocks) - 1)
    assert ratio < 1.3
    report = result.report()
    assert report["folded_cells"] == 0
    assert report["base_first_cell"] == pytest.approx(first, rel=0.01)
    assert report["base_interface_size_ratio"] == ratio


@pytest.mark.parametrize("topology,kw", [
    ("H", dict(stagger=0.0, pitch=0.8)), ("O", dict(stagger=0.0, pitch=0.8)), ("C", dict(stagger=0.0, pitch=0.8)),
    ("H", dict(stagger=-40.0, pitch=0.6)), ("O", dict(stagger=-40.0, pitch=0.6)),
    ("H", dict(inlet_angle=0.0, outlet_angle=-60.0, pitch=1.2)),
    ("O", dict(inlet_angle=0.0, outlet_angle=-60.0, pitch=1.2)),
    ("H", dict(stagger=50.0, pitch=0.6, ni=101, nj=33)), ("O", dict(inlet_angle=-30, outlet_angle=60, pitch=0.9)),
])
@pytest.mark.parametrize("code", ["0012", "23012"])
def test_other_blunt_rows_do_not_fold(code, topology, kw):
    result = cascade_grid(naca(code, n=1001, sharp_te=False), topology=topology, **kw)
    for b in result.multiblock.blocks:
        assert corner_cross_products(b.points).min() > 0, b.name
    for c in result.multiblock.connections:
        assert result.multiblock.mismatch(c) <= 1e-12, c.name


def test_o_block_that_cannot_turn_around_the_base_says_what_to_do():
    # A TE spacing five times the base thickness folds the first layer at the base's corners; the
    # default (at most the base thickness) does not.
    foil = naca("6412", n=1001, sharp_te=False)
    kw = dict(ROW, ni=121, nj=33, first_cell=2e-3, topology="O")
    with pytest.raises(meshloom.MeshingError, match="topology 'C' or 'H'"):
        cascade_grid(foil, 0.8, te_spacing=5 * foil.te_gap, **kw)
    assert cascade_grid(foil, 0.8, **kw).report()["folded_cells"] == 0


def test_refusals_name_the_problem(tmp_path):
    # A base that leaves the O-type passage no points for its extensions.
    with pytest.raises(meshloom.InputError, match="use a larger ni"):
        cascade_grid(naca("6412", n=1001, sharp_te=False), 0.8, topology="O", stagger=30, ni=41, nj=21,
                     te_spacing=5e-5)
    # A file whose contour is open rather than blunt (the gap is most of the section's thickness).
    points = open_te_section()
    points[0, 1] += 0.05
    points[-1, 1] -= 0.05
    path = tmp_path / "wide.dat"
    path.write_text("wide\n" + "".join(f"{x:.8f} {y:.8f}\n" for x, y in points))
    with pytest.raises(meshloom.InputError, match="contour is open"):
        cascade_grid(str(path), 0.8, topology="C", stagger=30)


@pytest.mark.parametrize("topology", ["O", "C", "H"])
def test_cli_accepts_blunt_sections(tmp_path, dat_file, topology, capsys):
    import json

    from meshloom.cli import main

    for source, name in ((["--naca", "6412", "--blunt-te"], "naca"), (["--airfoil", str(dat_file)], "dat")):
        out = tmp_path / f"{name}-{topology}.cgns"
        assert main(["cascade", *source, "--pitch", "0.8", "--inlet-angle", "45", "--outlet-angle", "15",
                     "--ni", "121", "--nj", "33", "--first-cell", "2e-3", "--topology", topology,
                     "-o", str(out), "--format", "cgns"]) == 0
        report = json.loads((tmp_path / f"{name}-{topology}-report.json").read_text())
        assert report["folded_cells"] == 0 and report["periodic_max_mismatch"] <= 1e-12
        grid = read_cgns(out)
        names = [b.name for b in grid.blocks]
        assert len(names) == (2 if topology == "O" else 3 if topology == "C" else 2)
        assert any("blunt trailing edge" in n for n in report["notes"])
        grid.check(1e-9)


def test_wall_offsets_measure_the_first_cell_off_a_wall():
    from meshloom.structured.quality import wall_offsets

    # A straight wall at 30 degrees, the next line one height off it and leaning 10 degrees.
    t = np.array([np.cos(np.radians(30)), np.sin(np.radians(30))])
    n, lean = np.array([-t[1], t[0]]), np.tan(np.radians(10))
    wall = np.outer(np.linspace(0, 1, 7) ** 1.5, t)
    angle, height = wall_offsets(wall, wall + 2e-3 * (n + lean * t))
    np.testing.assert_allclose(height, 2e-3, rtol=1e-12)
    np.testing.assert_allclose(angle, 10.0, rtol=1e-12)


def test_a_base_is_measured_alike_behind_an_airfoil_and_a_cascade_blade():
    # base_figures (cascade reports) and AirfoilGrid.report measure the base's first cell one way.
    from meshloom.airfoil.airfoil_grid import airfoil_grid
    from meshloom.cascade.blunt_edge import base_figures

    result = airfoil_grid(naca("2412", sharp_te=False), "C", ni=176, nj=50, first_cell=1e-4)
    figures = base_figures(result.multiblock(), result.airfoil.chord)
    report = result.report()
    assert figures["base_first_cell"] == pytest.approx(report["base_first_cell"], rel=1e-12)
    assert figures["base_interface_size_ratio"] == report["base_interface_size_ratio"]
