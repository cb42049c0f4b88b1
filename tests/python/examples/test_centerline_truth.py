"""The truth measures for centerlines (meshloom.examples.centerline_truth): the exact axes as a
CenterlineTree sharing the branch points, the distance of points to the true axes (exact for points
placed at known offsets, equal to brute force elsewhere) with the radius and arc there, the mask
away from branch points, ends and sacs, and the true branch points with their directions."""
import math

import numpy as np
import pytest

import meshloom
from meshloom.centerline import CenterlineTree
from meshloom.examples.centerline_truth import compare_centerlines, cut_open, end_points, round_cone_distance, tree_index
from meshloom.examples.phantoms import phantom_geometry

SHAPE, SPACING = (64, 56, 48), (0.3, 0.35, 0.45)


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def perpendicular(d, rng, n):
    """n random unit vectors perpendicular to unit d."""
    v = rng.normal(size=(n, 3))
    return unit(v - (v @ d)[:, None] * d)


@pytest.mark.parametrize("kind, kwargs", [("y", {}), ("trifurcation", {}), ("aneurysm", {}), ("tapered", {}),
                                          ("tube", {}), ("kissing", {}), ("tree", {"seed": 3})])
def test_centerline_tree_is_the_truth_with_shared_branch_points(kind, kwargs):
    truth = phantom_geometry(kind, (96, 96, 80), (0.4, 0.4, 0.5), **kwargs)
    tree = truth.centerline_tree()
    assert isinstance(tree, CenterlineTree)  # validated on construction
    daughters = int((truth.parent >= 0).sum())
    assert len(tree.points) == len(truth.points) - daughters
    np.testing.assert_array_equal(tree.parent, truth.parent)
    for n, (start, stop) in enumerate(truth.branches):
        np.testing.assert_array_equal(tree.points[tree.branches[n]], truth.points[start:stop])
        np.testing.assert_array_equal(tree.radius[tree.branches[n][1:]], truth.radius[start + 1:stop])
        if truth.parent[n] >= 0:
            assert tree.branches[n][0] == tree.branches[truth.parent[n]][-1]
    index = tree_index(truth)
    np.testing.assert_array_equal(tree.points[index], truth.points)
    true_bps = truth.branch_points()
    assert [(b.point, b.parent, b.daughters) for b in tree.branch_points] == \
        [(b.point, b.parent, b.daughters) for b in true_bps]
    ends, _ = end_points(truth)
    np.testing.assert_array_equal(tree.points[tree.end_points], ends)


def test_a_ring_is_not_a_tree():
    with pytest.raises(meshloom.InputError, match="closed ring"):
        phantom_geometry("torus", SHAPE, SPACING).centerline_tree()


def test_axis_distance_of_points_at_known_offsets_on_straight_branches():
    truth = phantom_geometry("y", (96, 96, 80), (0.4, 0.4, 0.5), angle=75, asymmetry=0.7)
    rng = np.random.default_rng(0)
    r0 = truth.radius[0]
    for n in (1, 2):
        line = truth.points[slice(*truth.branches[n])]
        length = np.linalg.norm(line[-1] - line[0])
        d = (line[-1] - line[0]) / length
        r = truth.radius[truth.branches[n, 0]]
        s = rng.uniform(3 * r0, length, 300)  # where the other branches are farther than the offset
        offset = rng.uniform(0, 0.9 * r, 300)
        p = line[0] + s[:, None] * d + offset[:, None] * perpendicular(d, rng, 300)
        got = truth.axis_distance(p)
        np.testing.assert_allclose(got.distance, offset, rtol=0, atol=1e-12)
        np.testing.assert_allclose(got.arc, s, rtol=0, atol=1e-12)
        np.testing.assert_allclose(got.foot, line[0] + s[:, None] * d, rtol=0, atol=1e-12)
        np.testing.assert_allclose(got.radius, r, rtol=1e-14)
        assert np.all(got.branch == n)
    # on the parent, toward the inlet
    line = truth.points[slice(*truth.branches[0])]
    d = unit(line[-1] - line[0])
    s = rng.uniform(0, np.linalg.norm(line[-1] - line[0]) - 2 * r0, 200)
    p = line[0] + s[:, None] * d + 0.5 * r0 * perpendicular(d, rng, 200)
    got = truth.axis_distance(p)
    np.testing.assert_allclose(got.distance, 0.5 * r0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got.arc, s, rtol=0, atol=1e-12)


def test_axis_distance_on_a_tapered_tube_gives_the_radius_there():
    truth = phantom_geometry("tapered", SHAPE, SPACING, radius=1.5, radius_end=0.5)
    c0, c1 = truth.points[0], truth.points[-1]
    length = np.linalg.norm(c1 - c0)
    d = (c1 - c0) / length
    rng = np.random.default_rng(1)
    s = rng.uniform(0, length, 500)
    offset = rng.uniform(0, 0.5, 500)
    got = truth.axis_distance(c0 + s[:, None] * d + offset[:, None] * perpendicular(d, rng, 500))
    np.testing.assert_allclose(got.distance, offset, rtol=0, atol=1e-12)
    expected = 1.5 + (0.5 - 1.5) * s / length
    np.testing.assert_allclose(got.radius, expected, rtol=0, atol=1e-12)
    slope = (0.5 - 1.5) / length
    np.testing.assert_allclose(got.section_radius, expected / math.sqrt(1 - slope ** 2), rtol=1e-12)
    # the perpendicular cross-section really has that radius: its surface point lies on the vessel
    mid = length / 2
    foot = c0 + mid * d
    (section,) = truth.axis_distance(foot[None]).section_radius
    w = perpendicular(d, rng, 16)
    np.testing.assert_allclose(truth.signed_distance(foot + section * w), 0, atol=1e-12)


@pytest.mark.parametrize("kind, kwargs", [("tube", {}), ("tree", {"seed": 1}), ("tapered", {"bend": 90})])
def test_axis_distance_equals_brute_force_on_curved_axes(kind, kwargs):
    truth = phantom_geometry(kind, SHAPE, SPACING, **kwargs)
    a, b, ra, rb, owner = truth.segments()
    rng = np.random.default_rng(2)
    p = truth.points[rng.integers(0, len(truth.points), 1500)] + rng.normal(0, 1.0, (1500, 3))
    got = truth.axis_distance(p)
    ab = b - a
    t = np.clip(np.einsum("nmi,mi->nm", p[:, None] - a[None], ab) / np.einsum("mi,mi->m", ab, ab), 0, 1)
    dist = np.linalg.norm(p[:, None] - (a[None] + t[..., None] * ab[None]), axis=2)
    nearest = dist.argmin(axis=1)
    rows = np.arange(len(p))
    np.testing.assert_allclose(got.distance, dist[rows, nearest], rtol=0, atol=1e-12)
    tn = t[rows, nearest]
    unique = np.sort(dist, axis=1)[:, 1] - dist[rows, nearest] > 1e-9  # no tie between segments
    np.testing.assert_array_equal(got.branch[unique], owner[nearest][unique])
    np.testing.assert_allclose(got.radius[unique], ra[nearest][unique] + tn[unique] * (rb - ra)[nearest][unique],
                               rtol=1e-12)
    length = np.linalg.norm(ab, axis=1)
    arc = np.array([length[(owner == owner[k]) & (np.arange(len(a)) < k)].sum() for k in range(len(a))])
    np.testing.assert_allclose(got.arc[unique], arc[nearest][unique] + tn[unique] * length[nearest][unique],
                               rtol=0, atol=1e-9)
    # the segment distance is the round cone distance with zero radii
    zero = np.zeros(len(a))
    np.testing.assert_allclose(round_cone_distance(p[:, None], a[None], b[None], zero, zero), dist, atol=1e-12)


def test_away_from_branch_points_ends_and_sacs():
    truth = phantom_geometry("aneurysm", (96, 96, 80), (0.4, 0.4, 0.5))
    (bp,) = truth.branch_points()
    t = np.linspace(0, 1, 50)[None, :, None]
    axes = np.vstack([(line[:-1, None] + t * np.diff(line, axis=0)[:, None]).reshape(-1, 3)
                      for line in (truth.points[slice(*b)] for b in truth.branches)])
    got = truth.axis_distance(axes)
    np.testing.assert_allclose(got.distance, 0, atol=1e-12)
    ends, end_radius = end_points(truth)
    near_bp = np.linalg.norm(axes - bp.position, axis=1) < 2 * bp.radius
    near_end = (np.linalg.norm(axes[:, None] - ends[None], axis=2) < end_radius[None]).any(axis=1)
    near_sac = truth.sacs[0].signed_distance(axes) < got.radius
    assert near_bp.any() and near_end.any() and (near_sac & ~near_bp).any()
    np.testing.assert_array_equal(got.away, ~(near_bp | near_end | near_sac))
    assert got.away.mean() > 0.5
    wide = truth.axis_distance(axes, branch_radii=4, end_radii=3, sac_radii=0)
    np.testing.assert_array_equal(wide.away, ~((np.linalg.norm(axes - bp.position, axis=1) < 4 * bp.radius) |
                                               (np.linalg.norm(axes[:, None] - ends[None], axis=2)
                                                < 3 * end_radius[None]).any(axis=1)))
    assert truth.axis_distance(axes, 0, 0, 0).away.all()
    # a ring has neither ends nor branch points
    ring = phantom_geometry("torus", SHAPE, SPACING)
    assert ring.axis_distance(ring.points).away.all()


def test_branch_point_directions_and_fit_length():
    truth = phantom_geometry("tree", (96, 96, 80), (0.4, 0.4, 0.5), seed=3)
    bps = truth.branch_points()
    assert len(bps) == len(np.unique(truth.parent[truth.parent >= 0])) >= 2
    for bp in bps:
        start, stop = truth.branches[bp.parent]
        line = truth.points[start:stop]
        np.testing.assert_array_equal(bp.position, line[-1])
        np.testing.assert_allclose(bp.parent_direction, unit(line[-1] - line[-2]), atol=1e-15)
        for d, direction in zip(bp.daughters, bp.daughter_directions):
            first = truth.points[slice(*truth.branches[d])]
            np.testing.assert_allclose(direction, unit(first[1] - first[0]), atol=1e-15)
        k = len(bp.daughters)
        np.testing.assert_allclose(np.linalg.norm(bp.daughter_directions, axis=1), 1, atol=1e-15)
        np.testing.assert_allclose(bp.daughter_angles, bp.daughter_angles.T)
        np.testing.assert_allclose(np.diag(bp.daughter_angles), 0, atol=1e-12)
        cos = np.clip(bp.daughter_directions @ bp.daughter_directions.T, -1, 1)
        np.testing.assert_allclose(bp.daughter_angles[~np.eye(k, dtype=bool)],
                                   np.degrees(np.arccos(cos))[~np.eye(k, dtype=bool)], atol=1e-6)
        turn = np.degrees(np.arccos(bp.daughter_directions @ bp.parent_direction))
        np.testing.assert_allclose(bp.parent_angles, turn, atol=1e-6)
        # fitted over a length past the branch ends: the chord to the branch's far end
        far = truth.branch_points(fit_length=1e6)[bps.index(bp)]
        for d, direction in zip(bp.daughters, far.daughter_directions):
            first = truth.points[slice(*truth.branches[d])]
            np.testing.assert_allclose(direction, unit(first[-1] - first[0]), atol=1e-12)
        np.testing.assert_allclose(far.parent_direction, unit(line[-1] - line[0]), atol=1e-12)
    # on straight branches any fit length gives the tangent
    y = phantom_geometry("y", SHAPE, SPACING)
    (tangent,) = y.branch_points()
    (fitted,) = y.branch_points(fit_length=2.5)
    np.testing.assert_allclose(fitted.daughter_directions, tangent.daughter_directions, atol=1e-12)
    np.testing.assert_allclose(fitted.daughter_angles, tangent.daughter_angles, atol=1e-9)


def test_fit_length_directions_are_chords_to_the_axis_point_that_far():
    truth = phantom_geometry("tree", (96, 96, 80), (0.4, 0.4, 0.5), seed=3)
    ell = 1.7
    for bp in truth.branch_points(fit_length=ell):
        for d, direction in zip(bp.daughters, bp.daughter_directions):
            line = truth.points[slice(*truth.branches[d])]
            arc = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
            there = np.array([np.interp(min(ell, arc[-1]), arc, line[:, i]) for i in range(3)])
            np.testing.assert_allclose(direction, unit(there - line[0]), atol=1e-12)


def test_bad_measure_input():
    truth = phantom_geometry("y", SHAPE, SPACING)
    with pytest.raises(meshloom.InputError, match="branch_radii"):
        truth.axis_distance([[0, 0, 0]], branch_radii=-1)
    with pytest.raises(meshloom.InputError, match="points"):
        truth.axis_distance([[0, 0]])
    with pytest.raises(meshloom.InputError, match="fit_length must be positive"):
        truth.branch_points(fit_length=0)


# ------------------------------------------------------------------- compare_centerlines

def test_the_exact_axes_score_perfectly_and_a_shifted_copy_by_its_shift():
    truth = phantom_geometry("y", shape=(96, 96, 96), spacing=(0.25, 0.25, 0.25), angle=70)
    exact = truth.centerline_tree()
    score = compare_centerlines(truth, exact, 0.25)
    assert score["axis_distance_voxel"]["max"] < 1e-9
    assert abs(score["radius_error"]["all"]["mean_percent"]) < 1e-9
    assert score["branch_points"] == {**score["branch_points"], "true": 1, "found": 1, "matched": 1, "spurious": 0}
    assert score["angle_error_deg"]["daughters_max_abs"] < 1e-9
    # Shifted by half a voxel across the flow and radii 5 % too large: the score says so.
    normal = np.cross(exact.points[1] - exact.points[0], [0, 0, 1.0])
    normal /= np.linalg.norm(normal)
    moved = CenterlineTree(exact.points + 0.125 * normal, exact.radius * 1.05, exact.branches, exact.parent)
    score = compare_centerlines(truth, moved, 0.25)
    assert 0.3 < score["axis_distance_voxel"]["mean"] <= 0.5 + 1e-9
    assert score["radius_error"]["all"]["mean_percent"] == pytest.approx(5.0, abs=0.5)
    assert score["branch_points"]["matched"] == 1
    # the summary over both kinds of angle is that of the per-match errors
    (match,) = score["branch_points"]["matches"]
    every = np.abs(match["daughter_angle_errors_deg"] + match["parent_angle_errors_deg"])
    assert score["angle_error_deg"]["median_abs"] == pytest.approx(np.median(every), abs=1e-12)
    assert score["angle_error_deg"]["max_abs"] == pytest.approx(every.max(), abs=1e-12)
    assert score["angle_error_deg"]["max_abs"] >= score["angle_error_deg"]["daughters_max_abs"]


def test_a_missing_branch_point_and_a_bad_voxel_are_reported():
    truth = phantom_geometry("y", shape=(96, 96, 96), spacing=(0.25, 0.25, 0.25))
    exact = truth.centerline_tree()
    root = exact.branches[exact.root]
    trunk = CenterlineTree(exact.points[root], exact.radius[root], [np.arange(len(root))], [-1])
    score = compare_centerlines(truth, trunk, 0.25)
    assert score["branch_points"]["true"] == 1 and score["branch_points"]["matched"] == 0
    assert score["angle_error_deg"]["median_abs"] is None and score["angle_error_deg"]["max_abs"] is None
    with pytest.raises(meshloom.InputError, match="voxel_mm"):
        compare_centerlines(truth, exact, 0)
    with pytest.raises(meshloom.InputError, match="CenterlineTree"):
        compare_centerlines(truth, {"points": []}, 0.25)


def test_cut_open_leaves_one_boundary_loop_per_end_across_the_axis():
    from meshloom.examples.phantoms import make_phantom
    from meshloom.pipeline.vessel_surface import extract_vessel_surface
    from meshloom.surface import open_ends

    phantom = make_phantom("y", (64, 64, 80), (0.4, 0.4, 0.4))
    closed = extract_vessel_surface(phantom.volume, phantom.truth.seed_point, lower=0.5).surface
    surface, cuts = cut_open(closed, phantom.truth)
    assert [c[3] for c in cuts] == [0, 1, 2]  # the root's start, then each leaf's end
    ends = open_ends(surface)
    assert len(ends) == 3
    for point, normal, radius, _ in cuts:
        end = min(ends, key=lambda e: np.linalg.norm(e.centre - point))
        assert np.linalg.norm(end.centre - point) < 0.1 * radius and end.normal @ normal > 0.99
