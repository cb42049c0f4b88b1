"""The segment table, the bifurcation angles and the reconstruction (meshloom.centerline.reconstruct)
on trees with exact geometry, checked against numpy: formulas, a Monte Carlo volume, mesh counts."""
import csv
import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import meshloom
from meshloom.centerline import CenterlineTree, bifurcations, reconstruct, segments
from meshloom.surface import TriangleSurface


def straight(start, direction, length, pieces, r0, r1):
    """Points and radii of a straight run from ``start``, ``pieces`` equal pieces, radius linear."""
    s = np.linspace(0.0, 1.0, pieces + 1)
    points = np.asarray(start, float) + np.outer(s * length, np.asarray(direction, float))
    return points, r0 + s * (r1 - r0)


def tube(length=10.0, r=1.0, pieces=40, r_end=None):
    points, radius = straight([0, 0, 0], [1, 0, 0], length, pieces, r, r if r_end is None else r_end)
    return CenterlineTree(points, radius, [np.arange(pieces + 1)], [-1])


def unit(degrees):
    a = math.radians(degrees)
    return np.array([math.cos(a), math.sin(a), 0.0])


def star(directions, arm=20.0, pieces=20, r=1.0, r_daughters=None, parent_dir=(1, 0, 0)):
    """A parent arriving at the origin along ``parent_dir`` and one straight daughter per direction."""
    parent_dir = np.asarray(parent_dir, float)
    pts, rad = straight(-arm * parent_dir, parent_dir, arm, pieces, r, r)
    points, radius, branches = [pts], [rad], [np.arange(pieces + 1)]
    n, bp = pieces + 1, pieces
    for d in directions:
        p, q = straight([0, 0, 0], d, arm, pieces, r, r if r_daughters is None else r_daughters)
        points.append(p[1:])
        radius.append(q[1:])
        branches.append(np.concatenate([[bp], np.arange(n, n + pieces)]))
        n += pieces
    return CenterlineTree(np.concatenate(points), np.concatenate(radius), branches, [-1] + [0] * len(directions))


def assert_closed_genus_zero(surface: TriangleSurface):
    assert surface.is_closed_manifold()
    assert surface.is_consistently_oriented()
    assert len(np.unique(surface.components())) == 1
    assert surface.euler_characteristic() == 2 and surface.genus() == 0
    assert surface.volume() > 0  # outward


def test_a_straight_tube_has_the_exact_table():
    table = segments(tube(12.5, 1.5, 7))
    assert len(table) == 1 and "1 segments" in repr(table)
    row = table.rows()[0]
    assert (row["branch"], row["parent"], row["first_point"], row["last_point"], row["points"]) == (0, -1, 0, 7, 8)
    assert row["length"] == pytest.approx(12.5, rel=1e-12)
    assert row["tortuosity"] == pytest.approx(1.0, rel=1e-12)
    assert row["mean_radius"] == pytest.approx(1.5) and row["min_radius"] == row["max_radius"] == 1.5
    assert row["volume"] == pytest.approx(math.pi * 1.5**2 * 12.5, rel=1e-12)
    assert row["lateral_area"] == pytest.approx(2 * math.pi * 1.5 * 12.5, rel=1e-12)
    assert table["volume"].dtype == np.float64 and table["branch"].dtype == np.int64


def test_a_frustum_has_the_frustum_formulas():
    h, r1, r2 = 8.0, 3.0, 1.0
    row = segments(tube(h, r1, 1, r2)).rows()[0]
    assert row["volume"] == pytest.approx(math.pi * h * (r1**2 + r1 * r2 + r2**2) / 3, rel=1e-12)
    assert row["lateral_area"] == pytest.approx(math.pi * (r1 + r2) * math.hypot(h, r1 - r2), rel=1e-12)


@pytest.mark.parametrize("n", [8, 64])
def test_a_quarter_arc_has_its_tortuosity_within_the_discretization(n):
    a = np.linspace(0, math.pi / 2, n + 1)
    points = np.stack([10 * np.cos(a), 10 * np.sin(a), np.zeros_like(a)], axis=1)
    row = segments(CenterlineTree(points, np.ones(n + 1), [np.arange(n + 1)], [-1])).rows()[0]
    exact = (math.pi / 2) / math.sqrt(2)
    assert row["tortuosity"] < exact
    assert row["tortuosity"] == pytest.approx(exact, abs=1.01 * exact * (math.pi / (4 * n)) ** 2 / 6)


def test_the_table_writes_csv_and_the_tree_has_it_as_a_method(tmp_path):
    tree = star([unit(30), unit(-30)])
    table = tree.segments()
    assert [r["parent"] for r in table] == [-1, 0, 0]
    path = tmp_path / "segments.csv"
    table.to_csv(path)
    with path.open() as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == list(table.columns)
    assert [int(r["branch"]) for r in rows] == [0, 1, 2]
    assert float(rows[1]["volume"]) == table["volume"][1]  # written in full precision
    assert not list(tmp_path.glob(".*.tmp"))
    with pytest.raises(meshloom.InputError, match="does not exist"):
        table.to_csv(tmp_path / "missing" / "segments.csv")


@pytest.mark.parametrize("angle", [30.0, 60.0, 90.0, 135.0])
def test_a_symmetric_y_has_its_construction_angles(angle):
    [b] = bifurcations(star([unit(angle / 2), unit(-angle / 2)]))
    assert b.point == 20 and b.radius == 1.0 and (b.fit_from, b.fit_to) == (1.0, 3.0)
    assert b.angle() == pytest.approx(angle, abs=0.5)
    assert b.parent_angles == pytest.approx((angle / 2, angle / 2), abs=0.5)
    np.testing.assert_allclose(b.parent.direction, [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(b.daughters[0].direction, unit(angle / 2), atol=1e-9)
    assert not b.daughters[0].shortened and b.daughters[0].fit_begin == 1.0


def test_the_tree_method_takes_the_fit_window():
    tree = star([unit(40), unit(-40)], r=2.0)
    [b] = tree.bifurcations(fit_from=0.5, fit_to=2.0)
    assert (b.fit_from, b.fit_to) == (1.0, 4.0)
    assert b.daughters[1].fit_end == 4.0
    assert b.angle(1, 0) == pytest.approx(80.0, abs=1e-6)


def test_a_trifurcation_has_all_three_pairs():
    tilt = math.radians(35)
    dirs = [np.array([math.sin(tilt) * math.cos(p), math.sin(tilt) * math.sin(p), math.cos(tilt)])
            for p in (0.0, 2.3, 4.1)]
    [b] = bifurcations(star(dirs, parent_dir=(0, 0, 1)))
    assert len(b.daughters) == 3
    assert [(i, j) for i, j, _ in b.daughter_angles] == [(0, 1), (0, 2), (1, 2)]
    for i, j, value in b.daughter_angles:
        assert value == pytest.approx(math.degrees(math.acos(dirs[i] @ dirs[j])), abs=0.5)
    assert b.parent_angles == pytest.approx((35.0,) * 3, abs=0.5)
    with pytest.raises(meshloom.InputError, match="no daughters 0 and 3"):
        b.angle(0, 3)


def test_a_branch_shorter_than_the_fit_uses_the_same_share_of_its_length():
    tree = star([unit(45), unit(-45)])
    short = CenterlineTree(tree.points, tree.radius, [tree.branches[0], tree.branches[1][:3], tree.branches[2]],
                           tree.parent)
    [b] = bifurcations(short)
    d = b.daughters[0]
    assert d.shortened and d.fit_end == pytest.approx(2.0) and d.fit_begin == pytest.approx(2.0 / 3)
    assert b.angle() == pytest.approx(90.0, abs=1e-6)


@given(st.floats(0, 2 * math.pi), st.floats(0.05, math.pi - 0.05),
       st.lists(st.floats(0.02, 1.0), min_size=2, max_size=25), st.floats(0.3, 3.0))
def test_the_line_fit_recovers_any_straight_daughter(phi, theta, steps, r):
    """A straight daughter with points at any spacing, in any direction: the fitted direction is the
    line's, whatever the window, and the parent's (straight too) is exact."""
    direction = np.array([math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)])
    s = np.concatenate([[0.0], np.cumsum(steps)])
    parent = np.outer(np.linspace(-10, 0, 11), [0, 0, 1.0])
    daughter = np.outer(s[1:], direction)
    points = np.concatenate([parent, daughter])
    tree = CenterlineTree(points, np.full(len(points), r), [np.arange(11), np.arange(10, len(points))], [-1, 0])
    [b] = bifurcations(tree, fit_from=0.5, fit_to=2.0)
    np.testing.assert_allclose(b.daughters[0].direction, direction, atol=1e-7)
    np.testing.assert_allclose(b.parent.direction, [0, 0, 1], atol=1e-9)
    assert b.parent_angles[0] == pytest.approx(math.degrees(theta), abs=1e-5)
    assert b.daughters[0].shortened == (s[-1] < 2.0 * r)


@given(st.floats(0.1, 20), st.floats(0.1, 5), st.floats(0.1, 5), st.floats(0.05, 0.95))
def test_splitting_a_frustum_keeps_its_volume_and_area(h, r1, r2, cut):
    whole = segments(tube(h, r1, 1, r2)).rows()[0]
    points = np.array([[0, 0, 0], [cut * h, 0, 0], [h, 0, 0]])
    split = segments(CenterlineTree(points, [r1, r1 + cut * (r2 - r1), r2], [[0, 1, 2]], [-1])).rows()[0]
    assert split["volume"] == pytest.approx(whole["volume"], rel=1e-10)
    assert split["lateral_area"] == pytest.approx(whole["lateral_area"], rel=1e-10)
    assert whole["volume"] == pytest.approx(math.pi * h * (r1 * r1 + r1 * r2 + r2 * r2) / 3, rel=1e-12)
    lo, hi = min(r1, r2), max(r1, r2)
    assert math.pi * lo * lo * h * (1 - 1e-12) <= whole["volume"] <= math.pi * hi * hi * h * (1 + 1e-12)


def test_a_straight_tube_reconstructs_closed_with_its_volume():
    surface = reconstruct(tube(10.0, 1.0))
    assert_closed_genus_zero(surface)
    cylinder = math.pi * 10.0
    # The default lattice (radius / 4) cuts the round section by chords: 1.5 % small, measured.
    assert surface.volume() == pytest.approx(cylinder, rel=0.02)
    assert surface.area() == pytest.approx(2 * math.pi * 11.0, rel=0.02)  # side and the two flat ends
    assert surface.points[:, 0].min() == pytest.approx(0.0, abs=0.05)  # flat ends at the end points
    assert surface.points[:, 0].max() == pytest.approx(10.0, abs=0.05)
    round_ends = tube(10.0, 1.0).reconstruct(ends="round")
    assert_closed_genus_zero(round_ends)
    assert round_ends.volume() == pytest.approx(cylinder + 4 * math.pi / 3, rel=0.02)
    fine = reconstruct(tube(10.0, 1.0), resolution=0.125)
    assert abs(fine.volume() - cylinder) < 0.5 * abs(surface.volume() - cylinder)


def frustum_union_contains(x, segments_, balls):
    """Whether each point of x (n, 3) lies in one of the frusta (a, b, ra, rb) or balls (c, r)."""
    inside = np.zeros(len(x), bool)
    for a, b, ra, rb in segments_:
        d = b - a
        L = np.linalg.norm(d)
        u = (x - a) @ d / L
        v2 = np.einsum("ij,ij->i", x - a, x - a) - u**2
        rad = ra + (rb - ra) * u / L
        inside |= (u >= 0) & (u <= L) & (v2 <= rad**2)
    for c, r in balls:
        inside |= np.einsum("ij,ij->i", x - c, x - c) <= r * r
    return inside


def test_a_y_reconstructs_closed_with_the_volume_of_the_union():
    points = np.array([[-12, 0, 0], [0, 0, 0], [10 * math.cos(0.5), 10 * math.sin(0.5), 0],
                       [9 * math.cos(0.7), -9 * math.sin(0.7), 1.0]])
    radius = np.array([2.0, 1.8, 1.2, 1.0])
    tree = CenterlineTree(points, radius, [[0, 1], [1, 2], [1, 3]], [-1, 0, 0])
    surface = tree.reconstruct()
    assert_closed_genus_zero(surface)
    rng = np.random.default_rng(15)
    lo, hi = np.array([-12.5, -9, -2.5]), np.array([10.5, 7, 3.5])
    x = lo + (hi - lo) * rng.random((400_000, 3))
    frusta = [(points[i], points[j], radius[i], radius[j]) for i, j in [(0, 1), (1, 2), (1, 3)]]
    union = np.prod(hi - lo) * frustum_union_contains(x, frusta, [(points[1], radius[1])]).mean()
    assert surface.volume() == pytest.approx(union, rel=0.03)


def test_progress_is_reported_and_ctrl_c_stops_it():
    seen = []
    reconstruct(tube(40.0, 1.0, 10), resolution=0.2, progress=lambda f, stage: seen.append((f, stage)))
    assert seen and seen[-1][0] == pytest.approx(1.0) and seen[0][1] == "reconstruction"

    def interrupt(fraction, stage):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        reconstruct(tube(40.0, 1.0, 10), resolution=0.1, progress=interrupt)


def loose(**change):
    """A Y as plain arrays (not a checked CenterlineTree), so the C++ checks meet the bad input."""
    tree = star([unit(30), unit(-30)], pieces=4)
    parts = dict(points=tree.points, radius=tree.radius, branches=tree.branches, parent=tree.parent)
    parts.update(change)
    return SimpleNamespace(**parts)


@pytest.mark.parametrize("call", [segments, bifurcations, reconstruct], ids=["segments", "bifurcations", "reconstruct"])
@pytest.mark.parametrize("change, words", [
    (dict(radius=np.zeros(13)), "positive"),
    (dict(points=np.zeros((13, 2))), "shape"),
    (dict(parent=np.array([-1, -1, 0])), "root branches"),
    (dict(branches=[np.arange(5), np.array([3, 5]), np.array([4, 9])]), "does not start at the last point"),
])
def test_malformed_trees_are_input_errors(call, change, words):
    with pytest.raises(meshloom.InputError, match=words):
        call(loose(**change))


@pytest.mark.parametrize("kwargs, words", [
    (dict(fit_from=-1.0), "fit_from"),
    (dict(fit_from=float("nan")), "fit_from"),
    (dict(fit_from=2.0, fit_to=2.0), "fit_to"),
    (dict(fit_to=float("inf")), "fit_to"),
])
def test_bad_fit_windows_are_input_errors(kwargs, words):
    with pytest.raises(meshloom.InputError, match=words):
        bifurcations(loose(), **kwargs)


@pytest.mark.parametrize("kwargs, words", [
    (dict(resolution=0.0), "resolution must be positive"),
    (dict(resolution=-0.5), "resolution must be positive"),
    (dict(resolution=float("nan")), "resolution must be positive"),
    (dict(resolution=1.5), "coarser than the smallest radius"),
    (dict(ends="square"), "ends must be 'flat' or 'round'"),
    (dict(max_evaluations=0.0), "max_evaluations must be positive"),
    (dict(max_evaluations=1e4), "choose a coarser resolution"),
])
def test_bad_reconstruction_options_are_input_errors(kwargs, words):
    with pytest.raises(meshloom.InputError, match=words):
        reconstruct(loose(), **kwargs)
