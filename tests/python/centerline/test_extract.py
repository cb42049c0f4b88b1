"""Centerlines from wall points with inward vectors (meshloom.centerline.extract, C++
meshloom/centerline/extract.hpp): properties on vessels with exact axes (sampled one point per
lattice column, projected onto the exact wall), the tube phantom's image, the face field kernel
(hypothesis), and every bad input."""
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import meshloom
from meshloom.centerline import CenterlineTree, extract_from_points
from meshloom.centerline.extract import OPTIONS, face_singularity
from meshloom.examples.phantoms import PhantomTruth, make_phantom
from meshloom.image import boundary_points


def vessel(branches, radii, parents):
    """Round cones along polylines (a daughter's first point is its parent's last)."""
    points = np.vstack(branches)
    runs, start = [], 0
    for b in branches:
        runs.append((start, start + len(b)))
        start += len(b)
    return PhantomTruth(points, np.concatenate(radii), runs, parents, [False] * len(branches))


def wall(truth, cell=1.0, shift=(0.37, 0.61, 0.23)):
    """One point per lattice column across the wall, projected onto it, with the inward normals."""
    lo = truth.points.min(0) - truth.radius.max() - 2 * cell
    hi = truth.points.max(0) + truth.radius.max() + 2 * cell
    axes = [np.arange(lo[a] + shift[a] * cell, hi[a], cell) for a in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    d = truth.signed_distance(grid)
    near = np.abs(d) < cell
    grid, d = grid[near], d[near]

    def gradient(p, h=1e-5):
        g = np.stack([truth.signed_distance(p + h * e) - truth.signed_distance(p - h * e) for e in np.eye(3)], 1)
        return g / np.linalg.norm(g, axis=1)[:, None]

    g = gradient(grid)
    keep = np.abs(d) <= 0.5 * np.abs(g).max(1) * cell
    p = grid[keep] - d[keep, None] * g[keep]
    for _ in range(2):
        p = p - truth.signed_distance(p)[:, None] * gradient(p)
    return p, -gradient(p)


def axis_errors(truth, tree, margin=1.5):
    """Distance to the true axis and radius error (fraction) of the tree's points at least `margin`
    local radii from every end and branch point of the truth (along its axis and in space)."""
    a, b, ra, rb, owner = truth.segments()
    ab = b - a
    t = np.clip(np.einsum("pij,ij->pi", tree.points[:, None] - a[None], ab) / (ab * ab).sum(1), 0, 1)
    dist = np.linalg.norm(tree.points[:, None] - (a[None] + t[..., None] * ab[None]), axis=2)
    k = dist.argmin(1)
    rows = np.arange(len(tree.points))
    d, tk = dist[rows, k], t[rows, k]
    r = ra[k] + tk * (rb[k] - ra[k])
    ends = np.array([truth.points[s] for run in truth.branches for s in (run[0], run[1] - 1)])
    away = np.linalg.norm(tree.points[:, None] - ends[None], axis=2).min(1) > margin * r
    return d[away], (tree.radius[away] - r[away]) / r[away]


def straight(radius=3.0, length=30.0, direction=(0.3, 0.5, 1.0)):
    u = np.asarray(direction, float) / np.linalg.norm(direction)
    return vessel([np.linspace(0, length, 21)[:, None] * u], [np.full(21, radius)], [-1])


def y_bifurcation(angle=70.0, r0=3.0, r1=2.4, length=20.0):
    j = np.array([0, 0, length])
    half = np.radians(angle / 2)
    d1, d2 = np.array([np.sin(half), 0.3, np.cos(half)]), np.array([-np.sin(half), -0.3, np.cos(half)])
    d1, d2 = d1 / np.linalg.norm(d1), d2 / np.linalg.norm(d2)
    s = np.linspace(0, 1, 21)[:, None]
    trunk = np.array([0.1, 0.2, 0]) + s * (j - [0.1, 0.2, 0])
    return vessel([trunk, j + s * length * d1, j + s * length * d2], [np.full(21, r0), np.full(21, r1), np.full(21, r1)],
                  [-1, 0, 0])


def test_a_straight_tube_is_one_branch_on_its_axis_with_its_radius():
    truth = straight()
    p, v = wall(truth)
    tree = extract_from_points(p, v)
    assert isinstance(tree, CenterlineTree) and len(tree.branches) == 1 and len(tree.end_points) == 2
    d, e = axis_errors(truth, tree)
    assert len(d) > 10 and d.max() < 0.01 and np.abs(e).max() < 0.001
    info = tree.info
    for key in ("tetrahedra", "inside_tetrahedra", "cross_section_faces", "center_points", "gaps_closed",
                "spurs_removed", "outliers_removed", "point_spacing"):
        assert key in info["diagnostics"], key
    assert 0 < info["diagnostics"]["inside_tetrahedra"] <= info["diagnostics"]["tetrahedra"]
    assert set(info["seconds"]) >= {"delaunay", "faces", "noise", "graph", "lines", "total"}
    assert info["seconds"]["total"] >= info["seconds"]["delaunay"] > 0


def test_a_y_bifurcation_has_one_branch_point_at_its_junction_and_no_spur():
    truth = y_bifurcation()
    p, v = wall(truth)
    tree = extract_from_points(p, v)
    assert len(tree.branches) == 3
    (bp,) = tree.branch_points
    assert len(bp.daughters) == 2
    assert np.linalg.norm(tree.points[bp.point] - [0, 0, 20]) < 0.25 * 3
    assert all(np.linalg.norm(np.diff(line, axis=0), axis=1).sum() > 3 for line in tree.branch_lines())
    d, e = axis_errors(truth, tree)
    assert d.mean() < 0.05 and np.percentile(d, 95) < 0.1 and np.sqrt(np.mean(e ** 2)) < 0.01
    # the thickest end is the root
    assert np.linalg.norm(tree.points[tree.end_points[0]] - [0.1, 0.2, 0]) < 3


def test_noise_and_outliers_keep_the_targets():
    truth = y_bifurcation()
    p, v = wall(truth)
    rng = np.random.default_rng(3)
    p = p + 0.05 * rng.standard_normal(p.shape)
    v = v + 0.05 * rng.standard_normal(v.shape)
    v /= np.linalg.norm(v, axis=1)[:, None]
    # stray points with random vectors in the vessel's box (in the lumen too)
    lo, hi = p.min(0), p.max(0)
    stray = rng.uniform(lo, hi, (40, 3))
    vs = rng.standard_normal((40, 3))
    tree = extract_from_points(np.vstack([p, stray]), np.vstack([v, vs / np.linalg.norm(vs, axis=1)[:, None]]))
    assert len(tree.branches) == 3 and len(tree.branch_points) == 1
    assert tree.info["diagnostics"]["outliers_removed"] >= 30
    d, e = axis_errors(truth, tree)
    assert d.mean() <= 0.1 and np.percentile(d, 95) <= 0.3
    assert abs(e.mean()) <= 0.005 and np.sqrt(np.mean(e ** 2)) <= 0.015


def test_the_root_point_picks_the_start():
    truth = y_bifurcation()
    p, v = wall(truth)
    tip = truth.points[truth.branches[1][1] - 1]
    tree = extract_from_points(p, v, root=tip)
    assert np.linalg.norm(tree.points[tree.end_points[0]] - tip) < 3
    assert tree.info["options"]["root"] == pytest.approx(tip.tolist())


def test_options_reach_the_cxx_side():
    truth = straight()
    p, v = wall(truth)
    coarse = extract_from_points(p, v, spacing=3.0)
    fine = extract_from_points(p, v, spacing=0.5)
    assert len(fine.points) > 4 * len(coarse.points)
    assert fine.info["options"]["spacing"] == 0.5
    with pytest.raises(meshloom.MeshingError, match="cross-section"):
        extract_from_points(p + 0.05 * np.random.default_rng(1).standard_normal(p.shape), v,
                            cross_section_threshold=1e-6)


def test_the_tube_phantoms_centerline_lies_on_its_true_axis():
    phantom = make_phantom("tube", shape=(80, 80, 64), spacing=(0.5, 0.5, 0.5))
    b = boundary_points(phantom.volume)
    tree = extract_from_points(b.points, -b.normals, root=phantom.truth.seed_point)  # normals point out
    assert len(tree.branches) == 1
    d, e = axis_errors(phantom.truth, tree)
    voxel = 0.5
    assert len(d) > 20
    assert d.max() <= 0.3 * voxel and d.mean() <= 0.1 * voxel
    assert abs(e.mean()) <= 0.005 and np.sqrt(np.mean(e ** 2)) <= 0.01
    assert np.linalg.norm(tree.points[tree.end_points[0]] - phantom.truth.seed_point) < 2 * phantom.truth.radius[0]


def test_progress_is_reported_and_keyboard_interrupt_stops_the_call():
    p, v = wall(straight())
    seen = []
    extract_from_points(p, v, progress=lambda f, stage: seen.append((f, stage)))
    stages = [s for _, s in seen]
    assert "centerlines: tetrahedra" in stages and all(0 <= f <= 1 for f, _ in seen)

    def stop(fraction, stage):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        extract_from_points(p, v, progress=stop)


@pytest.mark.parametrize("change, words", [
    (lambda p, v: (p[:10], v[:10]), "at least 20"),
    (lambda p, v: (p, v[:-1]), "inward vectors"),
    (lambda p, v: (p[:, :2], v), "3 coordinates"),
    (lambda p, v: (np.where(np.arange(len(p))[:, None] == 4, np.nan, p), v), "NaN"),
    (lambda p, v: (p, 2 * v), "length 2"),
    (lambda p, v: (p.astype(str), v), "real numbers"),
])
def test_bad_points_and_vectors_are_input_errors(change, words):
    p, v = wall(straight())
    p, v = change(p, v)
    with pytest.raises(meshloom.InputError, match=words):
        extract_from_points(p, v)


@pytest.mark.parametrize("kwargs, words", [
    (dict(root=[1.0, 2.0]), "root must be 3"),
    (dict(root=[1e4, 0, 0]), "outside the points' bounding box"),
    (dict(threshold=0.2), "unknown option"),
    (dict(cross_section_threshold=0), "cross_section_threshold"),
    (dict(max_vector_angle=95), "max_vector_angle"),
    (dict(sectors=2), "sectors"),
    (dict(spacing=-1), "spacing"),
])
def test_bad_options_are_input_errors(kwargs, words):
    p, v = wall(straight())
    with pytest.raises(meshloom.InputError, match=words):
        extract_from_points(p, v, **kwargs)


def test_outward_vectors_are_a_meshing_error_saying_so():
    p, v = wall(straight())
    with pytest.raises(meshloom.MeshingError, match="outward normals need negating"):
        extract_from_points(p, -v)


def test_every_option_is_documented_in_the_binding():
    doc = meshloom._core.centerline.extract_centerlines.__doc__
    for name in OPTIONS:
        assert name in doc, name


# ------------------------------------------------------------------ the face field kernel

corner = st.tuples(*[st.floats(-5, 5, allow_nan=False)] * 3)


def _frame(corners):
    a, b, c = corners
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n)
    e1 = (b - a) / np.linalg.norm(b - a)
    return n, e1, np.cross(n, e1)


def _good_triangle(corners):
    a, b, c = corners
    sides = [np.linalg.norm(b - a), np.linalg.norm(c - b), np.linalg.norm(a - c)]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a))
    return min(sides) > 0.5 and area > 0.1 * max(sides) ** 2


@settings(max_examples=200, deadline=None)
@given(st.tuples(corner, corner, corner), st.tuples(*[st.floats(-2, 2, allow_nan=False)] * 4),
       st.tuples(*[st.floats(-0.5, 1.5, allow_nan=False)] * 2), st.tuples(*[st.floats(-3, 3, allow_nan=False)] * 3))
def test_the_zero_and_the_eigenvalues_of_a_linear_field_are_found(corners, m, where, normal_parts):
    corners = np.array(corners)
    assume(_good_triangle(corners))
    matrix = np.array(m).reshape(2, 2)
    det, trace = np.linalg.det(matrix), np.trace(matrix)
    assume(abs(det) > 0.05 and np.abs(matrix).max() > 0.2)
    n, e1, e2 = _frame(corners)
    basis = np.stack([e1, e2], 1)  # 3x2
    l1, l2 = where
    zero = corners[0] + l1 * (corners[1] - corners[0]) + l2 * (corners[2] - corners[0])
    # v = E M E^T (p - zero), plus any part along the normal (dropped by the projection)
    vectors = (basis @ matrix @ basis.T @ (corners - zero).T).T + np.array(normal_parts)[:, None] * n
    f = face_singularity(corners, vectors)
    scale = np.abs(corners).max() + 1
    assert np.allclose(f.position, zero, atol=1e-6 * scale / min(1, abs(det)))
    assert np.allclose(np.sort_complex(f.eigenvalues), np.sort_complex(np.linalg.eigvals(matrix).astype(complex)),
                       atol=1e-6 * scale)
    bary = f.barycentric
    assert np.isclose(bary.sum(), 1) and np.allclose(bary @ corners, f.position, atol=1e-6 * scale / min(1, abs(det)))
    disc = trace ** 2 / 4 - det
    if det < 0:
        assert f.type == "saddle" and not f.attracting
    elif disc >= 1e-9:
        assert f.type == "node" and f.attracting == (trace < 0)
    elif disc < -1e-9 and abs(trace) > 1e-6:
        assert f.type == "focus" and f.attracting == (trace < 0)
    if min(abs(l1), abs(l2), abs(1 - l1 - l2)) > 1e-6:  # clearly in or out
        assert f.inside == (l1 > 0 and l2 > 0 and l1 + l2 < 1)


@settings(max_examples=100, deadline=None)
@given(st.tuples(corner, corner, corner), st.tuples(corner, corner, corner), st.permutations([0, 1, 2]),
       st.floats(0.1, 10))
def test_the_zero_does_not_depend_on_corner_order_or_vector_scale(corners, vectors, order, factor):
    corners, vectors = np.array(corners), np.array(vectors)
    assume(_good_triangle(corners))
    f = face_singularity(corners, vectors)
    assume(f.type != "degenerate" and abs(f.isotropy) > 1e-3 and np.abs(f.barycentric).max() < 100)
    # not at a type's border: a double eigenvalue (node or focus) or a zero real part (focus or centre)
    lam = f.eigenvalues
    assume(abs(lam[0] - lam[1]) > 1e-6 * np.abs(lam).max() and abs(lam.real).min() > 1e-6 * np.abs(lam).max())
    g = face_singularity(corners[list(order)], vectors[list(order)])
    h = face_singularity(corners, factor * vectors)
    scale = np.abs(f.position).max() + np.abs(corners).max() + 1
    for other in (g, h):
        assert other.type == f.type and other.attracting == f.attracting
        assert np.allclose(other.position, f.position, atol=1e-6 * scale)
    assert np.allclose(g.barycentric, f.barycentric[list(order)], atol=1e-6 * np.abs(f.barycentric).max())
    assert np.allclose(np.sort_complex(h.eigenvalues), np.sort_complex(factor * f.eigenvalues),
                       atol=1e-6 * factor * (np.abs(f.eigenvalues).max() + 1))
    assert face_singularity(corners, -vectors).attracting == (f.type in ("node", "focus") and not f.attracting)


def test_a_face_of_zero_area_is_an_input_error():
    with pytest.raises(meshloom.InputError, match="zero area"):
        face_singularity([[0, 0, 0], [1, 0, 0], [2, 0, 0]], np.eye(3))
    with pytest.raises(meshloom.InputError, match="corners"):
        face_singularity(np.zeros((2, 3)), np.eye(3))
