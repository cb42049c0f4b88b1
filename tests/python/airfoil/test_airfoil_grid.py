import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid

from conftest import corner_cross_products


def max_skew_deg(p):
    """Largest deviation from 90 degrees of any cell corner angle."""
    a, b, c, d = p[:-1, :-1], p[1:, :-1], p[1:, 1:], p[:-1, 1:]
    worst = 0.0
    for corner, u, v in [(a, b, d), (b, c, a), (c, d, b), (d, a, c)]:
        e1, e2 = u - corner, v - corner
        cos = np.einsum("...i,...i", e1, e2) / (np.linalg.norm(e1, axis=-1) * np.linalg.norm(e2, axis=-1))
        worst = max(worst, float(np.degrees(np.arcsin(np.abs(np.clip(cos, -1, 1)))).max()))
    return worst


def wall_figures(result):
    """First-cell heights and the deviation of the first grid lines from the wall normal [deg]."""
    i0, i1 = result.wall
    wall, first = result.grid.points[i0:i1 + 1, 0], result.grid.points[i0:i1 + 1, 1]
    tangent = np.gradient(wall, axis=0)
    off = first - wall
    cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
    angle = np.degrees(np.arctan2(np.abs(np.einsum("ij,ij->i", tangent, off)), np.abs(cross)))
    return np.abs(cross)[1:-1] / np.linalg.norm(tangent, axis=1)[1:-1], angle[1:-1]


@pytest.fixture(scope="module")
def c_grid_0012():
    return airfoil_grid(naca("0012"), "C", ni=350, nj=100, first_cell=1.04e-5, farfield=15.0)


def test_naca0012_c_grid_meets_the_wall_and_farfield_requests(c_grid_0012, cell_areas):
    g = c_grid_0012.grid.points
    assert g.shape == (350, 100, 2)
    assert cell_areas(g).min() > 0
    r = c_grid_0012.report()
    assert r["folded_cells"] == 0
    assert r["max_skew_deg"] < 8.0
    assert r["wall_orthogonality_max_deviation_deg"] < 0.5
    assert abs(r["first_cell_min"] / 1.04e-5 - 1) < 0.01 and abs(r["first_cell_max"] / 1.04e-5 - 1) < 0.01
    assert 0.95 * 15 < r["farfield_min"]
    # With 100 points from 1.04e-5 to 15 chords no spacing can grow by less than the geometric ratio.
    assert r["median_normal_growth"] == pytest.approx(0.1303, abs=2e-3)
    # The same figures measured independently of meshloom's quality module.
    assert corner_cross_products(g).min() > 0
    assert max_skew_deg(g) <= 8.0
    height, angle = wall_figures(c_grid_0012)
    assert np.all(np.abs(height / 1.04e-5 - 1) < 0.01) and angle.max() < 0.5


def test_near_wall_steps_follow_the_layer_increments_at_the_nose_and_trailing_edge(c_grid_0012):
    # The explicit smoothing's normal part used to shorten the second step around the nose by 0.4 %
    # and lengthen it at the trailing edge by 0.6 %: growth spikes of 0.1375 where the layers ask 0.1305.
    from meshloom.structured.hyperbolic import layer_distances

    g = c_grid_0012.grid.points
    steps = np.linalg.norm(np.diff(g[:, :4], axis=1), axis=-1)
    asked = np.diff(np.r_[0.0, layer_distances(100, 1.04e-5, 15.0)[:3]])
    i0, i1 = c_grid_0012.wall
    nose = int(np.argmin(g[i0:i1 + 1, 0, 0])) + i0
    for i in (nose - 2, nose, nose + 2, i0, i1):  # the leading edge and both trailing-edge lines
        assert np.abs(steps[i] / asked - 1).max() < 1e-3, i
    assert c_grid_0012.report()["max_normal_growth"] < 0.135


@pytest.mark.parametrize("ni,nj", [(350, 200), (700, 200), (1400, 400)])
def test_naca0012_c_grid_with_many_layers_does_not_fold_at_the_trailing_edge(ni, nj):
    # Many layers from a mildly concave trailing edge with fine spacing used to bunch the grid lines
    # there until cells folded (at layers ~130-200).
    result = airfoil_grid(naca("0012"), "C", ni=ni, nj=nj, first_cell=1.04e-5, farfield=15.0)
    g = result.grid.points
    assert g.shape == (ni, nj, 2)
    assert corner_cross_products(g).min() > 0
    assert max_skew_deg(g) <= 8.0
    height, angle = wall_figures(result)
    assert np.all(np.abs(height / 1.04e-5 - 1) < 0.01) and angle.max() < 0.5
    # The outer layer reaches the farfield distance (within 2 %) everywhere.
    body = naca("0012").points
    far = np.min(np.linalg.norm(g[:, -1, None, :] - body[None, ::2, :], axis=-1), axis=1)
    assert far.min() > 0.98 * 15.0
    # Nor do the lines from the rear surface bunch in the outer layers: no grid line's spacing along
    # the outer layer falls far below its spacing along the wall (it was 3e-5 of it at 1400 x 400).
    along = np.linalg.norm(np.diff(g[:, [0, -1]], axis=0), axis=-1)
    assert (along[:, 1] / along[:, 0]).min() > 0.3


def test_wake_cut_is_continuous(c_grid_0012):
    g = c_grid_0012.grid.points
    (a0, a1), (b0, b1) = c_grid_0012.cuts[0]
    lower = g[a0:a1 + 1, 0]
    upper = g[b1:b0 + 1, 0][::-1]
    assert np.allclose(lower, upper, atol=1e-14)
    # Across the cut the j-lines continue: the first layer above and below mirror each other.
    assert np.allclose(g[a0:a1 + 1, 1, 0], g[b1:b0 + 1, 1, 0][::-1], atol=1e-9)
    assert np.all(g[a0:a1, 1, 1] < 0) and np.all(g[b1 + 1:b0 + 1, 1, 1] > 0)


@pytest.mark.parametrize("code", ["2412", "23012"])
def test_cambered_sections(code, cell_areas):
    result = airfoil_grid(naca(code), "C", ni=250, nj=70, first_cell=1e-5, farfield=12)
    assert cell_areas(result.grid.points).min() > 0
    assert result.report()["max_skew_deg"] < 10


def test_o_grid_closes_around_a_blunt_trailing_edge(cell_areas):
    foil = naca("0012", sharp_te=False)
    result = airfoil_grid(foil, "O", ni=257, nj=60, first_cell=1e-4, farfield=10)
    g = result.grid.points
    assert g.shape == (257, 60, 2)
    assert np.allclose(g[0], g[-1])  # the branch cut
    assert cell_areas(g).min() > 0
    # The base is part of the wall: points on the straight segment x = 1 behind the section.
    assert np.sum(np.isclose(g[:, 0, 0], foil.points[0][0], atol=1e-9)) >= 3


def test_topologies_that_do_not_fit_are_explained():
    with pytest.raises(meshloom.InputError, match="blunt one"):
        airfoil_grid(naca("0012", sharp_te=False), "H")
    with pytest.raises(meshloom.InputError, match="topology"):
        airfoil_grid(naca("0012"), "X")
    note = airfoil_grid(naca("0012"), "O", ni=129, nj=40, first_cell=1e-4, farfield=8).notes
    assert any("C-grid fits better" in n for n in note)


@pytest.mark.parametrize("kwargs,match", [
    (dict(first_cell=0.5, nj=50), "too large"),
    (dict(farfield=0.3), "inside or at the body"),
    (dict(first_cell=-1), "positive"),
    (dict(ni=10), "ni must be"),
    (dict(method="spectral"), "not available"),
    (dict(interior_control="bogus"), "interior_control"),
])
def test_bad_requests(kwargs, match):
    with pytest.raises(meshloom.InputError, match=match):
        airfoil_grid(naca("0012"), "C", **kwargs)


@pytest.mark.parametrize("kwargs", [dict(), dict(topology="H"), dict(nj=None, max_growth=1.2)])
def test_a_farfield_inside_the_body_is_named_before_the_first_cell(kwargs):
    # 1e-5 chords over 99 layers cannot reach 1e-6 either, but the farfield is what the user got wrong.
    kwargs = dict(dict(topology="C", nj=100, first_cell=1e-5), **kwargs)
    with pytest.raises(meshloom.InputError, match=r"farfield 1e-06 chords lies inside or at the body") as error:
        airfoil_grid(naca("0012"), farfield=1e-6, **kwargs)
    assert "first cell" not in str(error.value)


@pytest.mark.parametrize("topology", ["C", "O"])
def test_cuts_and_boundaries_round_trip_through_cgns(tmp_path, topology):
    from meshloom.io import read_cgns, write_cgns

    result = airfoil_grid(naca("0012", sharp_te=(topology == "C")), topology, ni=160, nj=40, first_cell=1e-4,
                          farfield=10)
    grid = result.multiblock()
    write_cgns(tmp_path / "g.cgns", grid)
    back = read_cgns(tmp_path / "g.cgns")
    assert np.array_equal(back.blocks[0].points, result.grid.points)
    assert [c.name for c in back.connections] == [c.name for c in grid.connections]
    assert sorted(p.kind for p in back.boundaries) == sorted(p.kind for p in grid.boundaries)
    back.check()


@pytest.mark.parametrize("first,far,ratio", [(1.04e-5, 15.0, 1.15), (1e-4, 20.0, 1.1), (1e-3, 10.0, 1.3),
                                              (1.04e-5, 15.0, 1.1305)])
def test_points_for_growth_is_the_fewest_that_keep_the_ratio(first, far, ratio):
    from meshloom.airfoil.wall_spacing import points_for_growth
    from meshloom.structured.hyperbolic import layer_distances

    def largest_ratio(n):
        steps = np.diff(np.r_[0.0, layer_distances(n, first, far)])
        return (steps[1:] / steps[:-1]).max()

    n = points_for_growth(first, far, ratio)
    assert largest_ratio(n) <= ratio + 1e-12 < largest_ratio(n - 1)


@pytest.mark.parametrize("topology,method", [("C", "hyperbolic"), ("O", "hyperbolic"), ("H", "hyperbolic"),
                                             ("C", "elliptic")])
def test_max_growth_bounds_the_built_grid(topology, method):
    g = airfoil_grid(naca("0012"), topology, ni=200, first_cell=1e-5, farfield=12.0, max_growth=1.2, method=method)
    r = g.report()
    assert r["folded_cells"] == 0 and r["max_normal_growth"] <= 0.2
    nj = g.grid.index_shape[1]
    assert any(f"nj = {nj}" in note and "bound met" in note for note in g.notes)
    # Not wasteful: ten points fewer would break the bound.
    fewer = airfoil_grid(naca("0012"), topology, ni=200, nj=nj - 10, first_cell=1e-5, farfield=12.0, method=method)
    assert fewer.report()["max_normal_growth"] > 0.2


@pytest.mark.parametrize("value,match", [(1.0, "must be > 1"), (0.9, "must be > 1"), (float("nan"), "must be > 1"),
                                         ("1.2", "must be a number"), (True, "must be a number"),
                                         (1.0001, "allow a larger ratio"), (np.complex128(1.2), "must be a number")])
def test_bad_max_growth(value, match):
    with pytest.raises(meshloom.InputError, match=match):
        airfoil_grid(naca("0012"), "C", ni=200, first_cell=1e-5, farfield=12.0, max_growth=value)


def test_max_growth_and_nj_together_are_an_input_error():
    with pytest.raises(meshloom.InputError, match="not both"):
        airfoil_grid(naca("0012"), "C", ni=200, nj=80, first_cell=1e-5, farfield=12.0, max_growth=1.2)


@pytest.mark.parametrize("topology", ["C", "H"])
def test_elliptic_stopping_rule_reaches_the_report(topology):
    kw = dict(ni=121, nj=31, first_cell=1e-4, farfield=8, method="elliptic")
    cut = airfoil_grid(naca("0012"), topology, max_iterations=2, **kw)
    rep = cut.report()
    assert rep["converged"] is False and rep["elliptic_iterations"] == 2 and rep["elliptic_residual"] > 1e-8
    assert any("not converged" in note for note in rep["notes"])
    loose, tight = (airfoil_grid(naca("0012"), topology, tolerance=t, **kw).report() for t in (1e-3, 1e-8))
    for r, t in ((loose, 1e-3), (tight, 1e-8)):
        assert r["converged"] is True and r["elliptic_residual"] <= t
    assert loose["elliptic_iterations"] < tight["elliptic_iterations"]
    assert airfoil_grid(naca("0012"), topology, **dict(kw, method="hyperbolic")).report()["converged"] is None


@pytest.mark.parametrize("kwargs,match", [(dict(tolerance=0.0), "tolerance must be positive"),
                                          (dict(max_iterations=0), "max_iterations must be at least 1"),
                                          (dict(max_iterations=2.5), "max_iterations must be an integer")])
def test_bad_elliptic_stopping_rules(kwargs, match):
    with pytest.raises(meshloom.InputError, match=match):
        airfoil_grid(naca("0012"), "C", method="elliptic", **kwargs)


def test_a_first_cell_off_the_request_gets_a_note_saying_where():
    # Successive layers on an O-grid leave the sharp trailing edge's neighbours about twice as high.
    r = airfoil_grid(naca("0012"), "O", ni=201, nj=60, first_cell=1e-5, farfield=10, method="layers")
    rep = r.report()
    p = r.grid.points
    height, _ = wall_figures(r)  # an O-grid's wall is its whole j = 0 line
    worst = int(np.argmax(height)) + 1  # the helper leaves out the end points
    assert rep["first_cell_max"] > 1.5e-5
    [note] = [n for n in rep["notes"] if "misses the requested 1e-05 chords" in n]
    above = (rep["first_cell_max"] / 1e-5 - 1) * 100
    assert f"{rep['first_cell_max']:.3g} ({above:.3g} % above) at i = {worst} of block '{r.grid.name}'" in note
    x, y = p[worst, 0]
    assert f"(x = {x:.4g}, y = {y:.4g})" in note and "below" not in note  # the rest is on the request
    assert "misses" not in " ".join(r.notes)  # a report's figure, not kept in the grid's own notes
