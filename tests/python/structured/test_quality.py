import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meshloom
from meshloom._core import structured as _core
from meshloom.examples import tfi as examples
from meshloom.structured import MultiBlockGrid, StructuredGrid, grid_quality, multiblock_quality
from meshloom.structured.quality import cut_kink

FIELDS_2D = ["jacobian", "min_corner_jacobian", "skewness", "max_angle_deviation_deg", "aspect_ratio",
             "stretch_i", "stretch_j"]
ORIENTATION_FREE = ["skewness", "max_angle_deviation_deg", "aspect_ratio", "stretch_i", "stretch_j"]


# ---- independent numpy definitions, so that meshloom is not graded with meshloom


def cartesian(x, y) -> np.ndarray:
    return np.stack(np.meshgrid(np.asarray(x, float), np.asarray(y, float), indexing="ij"), axis=-1)


def wavy(ni=9, nj=7, amplitude=0.15, seed=0) -> np.ndarray:
    """A smooth, unfolded, non-orthogonal planar grid."""
    rng = np.random.default_rng(seed)
    p = cartesian(np.linspace(0, 2, ni), np.linspace(0, 1, nj))
    a, b = rng.uniform(0.5, 1.5, 2)
    p[..., 0] += amplitude * np.sin(a * 3 * p[..., 1] + p[..., 0])
    p[..., 1] += amplitude * np.cos(b * 2 * p[..., 0]) * p[..., 1]
    return p


def reference_2d(p: np.ndarray) -> dict:
    """Planar fields from the definitions: shoelace area, corner cross products, angles by arccos."""
    cross = lambda a, b: a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]  # noqa: E731
    p00, p10, p01, p11 = p[:-1, :-1], p[1:, :-1], p[:-1, 1:], p[1:, 1:]
    d1, d2 = p11 - p00, p01 - p10
    ei, ej = [p10 - p00, p11 - p01], [p01 - p00, p11 - p10]
    corners = [cross(ei[b], ej[a]) for a in (0, 1) for b in (0, 1)]
    angles = []
    for a in (0, 1):
        for b in (0, 1):
            u, v = (1 - 2 * a) * ei[b], (1 - 2 * b) * ej[a]
            c = np.sum(u * v, -1) / np.linalg.norm(u, axis=-1) / np.linalg.norm(v, axis=-1)
            angles.append(np.degrees(np.arccos(np.clip(c, -1, 1))))
    angles = np.array(angles)
    li = np.linalg.norm(ei[0], axis=-1) + np.linalg.norm(ei[1], axis=-1)
    lj = np.linalg.norm(ej[0], axis=-1) + np.linalg.norm(ej[1], axis=-1)
    si, sj = np.ones_like(li), np.ones_like(lj)
    si[:-1] = np.maximum(li[1:] / li[:-1], li[:-1] / li[1:])
    sj[:, :-1] = np.maximum(lj[:, 1:] / lj[:, :-1], lj[:, :-1] / lj[:, 1:])
    return {
        "jacobian": 0.5 * cross(d1, d2),
        "min_corner_jacobian": np.min(corners, axis=0),
        "skewness": np.maximum((angles.max(0) - 90) / 90, (90 - angles.min(0)) / 90),
        "max_angle_deviation_deg": np.abs(angles - 90).max(0),
        "aspect_ratio": np.maximum(li, lj) / np.minimum(li, lj),
        "stretch_i": si,
        "stretch_j": sj,
    }


def reference_3d(p: np.ndarray) -> dict:
    c = {(a, b, d): p[a:p.shape[0] - 1 + a, b:p.shape[1] - 1 + b, d:p.shape[2] - 1 + d]
         for a in (0, 1) for b in (0, 1) for d in (0, 1)}
    ei = {(b, d): c[1, b, d] - c[0, b, d] for b in (0, 1) for d in (0, 1)}
    ej = {(a, d): c[a, 1, d] - c[a, 0, d] for a in (0, 1) for d in (0, 1)}
    ek = {(a, b): c[a, b, 1] - c[a, b, 0] for a in (0, 1) for b in (0, 1)}
    det = lambda x, y, z: np.einsum("...i,...i->...", x, np.cross(y, z))  # noqa: E731
    centre = det(sum(ei.values()) / 4, sum(ej.values()) / 4, sum(ek.values()) / 4)
    corners, angles = [], []

    def angle(u, v):
        cos = np.sum(u * v, -1) / np.linalg.norm(u, axis=-1) / np.linalg.norm(v, axis=-1)
        return np.degrees(np.arccos(np.clip(cos, -1, 1)))

    for a in (0, 1):
        for b in (0, 1):
            for d in (0, 1):
                x, y, z = (1 - 2 * a) * ei[b, d], (1 - 2 * b) * ej[a, d], (1 - 2 * d) * ek[a, b]
                corners.append(det(ei[b, d], ej[a, d], ek[a, b]))
                angles += [angle(x, y), angle(x, z), angle(y, z)]
    angles = np.array(angles)
    size = [sum(np.linalg.norm(e, axis=-1) for e in edges.values()) for edges in (ei, ej, ek)]
    stretch = []
    for axis, s in enumerate(size):
        r = np.ones_like(s)
        lo, hi = [slice(None)] * 3, [slice(None)] * 3
        lo[axis], hi[axis] = slice(None, -1), slice(1, None)
        r[tuple(lo)] = np.maximum(s[tuple(hi)] / s[tuple(lo)], s[tuple(lo)] / s[tuple(hi)])
        stretch.append(r)
    return {
        "jacobian": centre,
        "min_corner_jacobian": np.min(corners, axis=0),
        "skewness": np.maximum((angles.max(0) - 90) / 90, (90 - angles.min(0)) / 90),
        "max_angle_deviation_deg": np.abs(angles - 90).max(0),
        "aspect_ratio": np.max(size, axis=0) / np.min(size, axis=0),
        "stretch_i": stretch[0], "stretch_j": stretch[1], "stretch_k": stretch[2],
    }


def assert_fields_close(fields: dict, expected: dict, names=None, rtol=1e-12, atol=1e-12):
    for name in names or expected:
        np.testing.assert_allclose(fields[name], expected[name], rtol=rtol, atol=atol, err_msg=name)


# ---- exact cases


def test_cartesian_grid():
    dx, dy = 0.5, 0.125
    q = grid_quality(StructuredGrid(cartesian(dx * np.arange(9), dy * np.arange(5)), name="box"))
    assert list(q.fields) == FIELDS_2D
    assert q.shape == (8, 4) and q.cells == 32 and q.folded == 0
    assert all(v.shape == (8, 4) and v.dtype == np.float64 for v in q.fields.values())
    assert np.all(q.fields["jacobian"] == dx * dy)
    assert np.all(q.fields["skewness"] == 0) and np.all(q.fields["max_angle_deviation_deg"] == 0)
    assert np.all(q.fields["aspect_ratio"] == dx / dy)
    assert q.summary["fields"]["stretch_i"] == {"min": 1.0, "mean": 1.0, "max": 1.0}
    assert json.loads(json.dumps(q.summary)) == q.summary


def test_sheared_grid_has_the_analytic_angle():
    s, dy = 0.3, 0.5
    p = cartesian(np.arange(6.0), dy * np.arange(4))
    p[..., 0] += s * p[..., 1] / dy
    q = grid_quality(p)
    acute = math.degrees(math.atan2(dy, s))
    np.testing.assert_allclose(q.fields["max_angle_deviation_deg"], 90 - acute, atol=1e-12)
    np.testing.assert_allclose(q.fields["skewness"], (90 - acute) / 90, atol=1e-14)
    np.testing.assert_allclose(q.fields["jacobian"], dy, rtol=1e-14)


def test_geometric_stretching_gives_the_ratio():
    r = 1.15
    q = grid_quality(cartesian(np.cumsum(np.r_[0, 0.01 * r ** np.arange(15)]), 0.25 * np.arange(4)))
    np.testing.assert_allclose(q.fields["stretch_i"][:-1], r, rtol=1e-12)
    assert np.all(q.fields["stretch_i"][-1] == 1) and np.all(q.fields["stretch_j"] == 1)


def test_planar_fields_match_the_definitions():
    p = wavy(11, 8)
    q = grid_quality(p)
    assert q.folded == 0
    assert_fields_close(q.fields, reference_2d(p), atol=1e-9)


def test_swapped_points_are_folded():
    p = wavy(10, 9, amplitude=0.05)
    p[[3, 4], [3, 4]] = p[[4, 3], [4, 3]]  # exchange two diagonal neighbours
    p[[6, 6], [2, 3]] = p[[6, 6], [3, 2]]  # and two along j
    expected = reference_2d(p)
    q = grid_quality(p)
    assert q.folded == int(np.sum(expected["jacobian"] <= 0)) >= 2
    assert q.summary["nonpositive_corner_jacobians"] == int(np.sum(expected["min_corner_jacobian"] <= 0))
    assert_fields_close(q.fields, expected, ["jacobian", "min_corner_jacobian", "aspect_ratio"])


def test_tfi_triangle_is_not_folded():
    grid = examples.triangle(21, 16)
    q = grid_quality(grid)
    assert q.folded == 0
    assert q.summary["nonpositive_corner_jacobians"] == 20  # the top row, next to the apex
    assert np.all(q.fields["min_corner_jacobian"][:, -1] == 0)
    assert np.all(q.fields["jacobian"] > 0)
    for name, values in q.fields.items():
        assert np.all(np.isfinite(values)), name
    assert np.all(q.fields["skewness"] < 1)


def test_volume_fields_match_the_definitions():
    p = examples.curved_box(9, 7, 6).points
    q = grid_quality(p)
    assert list(q.fields) == FIELDS_2D + ["stretch_k"] and q.shape == (8, 6, 5)
    assert q.folded == 0
    assert_fields_close(q.fields, reference_3d(p), atol=1e-9)


def test_volume_fold_is_counted():
    p = np.stack(np.meshgrid(np.arange(5.0), np.linspace(0, 2, 6), np.arange(4.0), indexing="ij"), axis=-1)
    p[[1, 2], [2, 3], [1, 2]] = p[[2, 1], [3, 2], [2, 1]]
    expected = reference_3d(p)
    q = grid_quality(p)
    assert q.folded == int(np.sum(expected["jacobian"] <= 0)) >= 1
    assert_fields_close(q.fields, expected, ["jacobian", "min_corner_jacobian"])


# ---- invariance (hypothesis)


def rotation_3d(angles) -> np.ndarray:
    a, b, c = angles
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rx = np.array([[1, 0, 0], [0, np.cos(c), -np.sin(c)], [0, np.sin(c), np.cos(c)]])
    return rz @ ry @ rx


angle = st.floats(-math.pi, math.pi)
scale = st.floats(0.01, 100)
offset = st.floats(-1e3, 1e3)


@settings(max_examples=40, deadline=None)
@given(theta=angle, s=scale, tx=offset, ty=offset, seed=st.integers(0, 1000), mirror=st.booleans())
def test_similarity_maps_keep_shape_metrics(theta, s, tx, ty, seed, mirror):
    p = wavy(7, 6, seed=seed)
    base = grid_quality(p)
    rot = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    if mirror:
        rot = rot @ np.diag([1.0, -1.0])
    q = grid_quality(p @ rot.T * s + [tx, ty])
    assert_fields_close(q.fields, base.fields, ORIENTATION_FREE, rtol=1e-8, atol=1e-8)
    sign = -1 if mirror else 1
    np.testing.assert_allclose(q.fields["jacobian"], sign * s * s * base.fields["jacobian"], rtol=1e-9)
    assert q.folded == (q.cells if mirror else 0)


@settings(max_examples=40, deadline=None)
@given(m=st.lists(st.floats(-2, 2), min_size=4, max_size=4), seed=st.integers(0, 1000))
def test_affine_maps_scale_jacobians_by_the_determinant(m, seed):
    a = np.array(m).reshape(2, 2)
    det = float(np.linalg.det(a))
    if abs(det) < 1e-2:
        return
    p = wavy(6, 5, seed=seed)
    base = grid_quality(p)
    q = grid_quality(p @ a.T)
    np.testing.assert_allclose(q.fields["jacobian"], det * base.fields["jacobian"], rtol=1e-9, atol=1e-12)
    if det > 0:  # a reflection turns the smallest corner Jacobian into det x the largest
        np.testing.assert_allclose(q.fields["min_corner_jacobian"], det * base.fields["min_corner_jacobian"],
                                   rtol=1e-9, atol=1e-12)
    assert q.folded == (0 if det > 0 else q.cells)


@settings(max_examples=30, deadline=None)
@given(angles=st.tuples(angle, angle, angle), s=scale, seed=st.integers(0, 1000))
def test_surface_copy_of_a_planar_grid_in_any_orientation(angles, s, seed):
    # A planar grid placed anywhere in space as a surface grid has the planar numbers (scaled).
    p = wavy(7, 6, seed=seed)
    base = grid_quality(p)
    surface = np.concatenate([p, np.zeros(p.shape[:2] + (1,))], axis=-1) @ rotation_3d(angles).T * s
    q = grid_quality(surface)
    assert_fields_close(q.fields, base.fields, ORIENTATION_FREE, rtol=1e-8, atol=1e-8)
    for name in ("jacobian", "min_corner_jacobian"):
        np.testing.assert_allclose(q.fields[name], s * s * base.fields[name], rtol=1e-8, atol=1e-8 * s * s)
    assert q.folded == 0


@settings(max_examples=25, deadline=None)
@given(angles=st.tuples(angle, angle, angle), s=scale, t=st.tuples(offset, offset, offset))
def test_volume_metrics_under_rigid_motion_and_scaling(angles, s, t):
    p = examples.curved_box(6, 5, 4).points
    base = grid_quality(p)
    q = grid_quality(p @ rotation_3d(angles).T * s + np.array(t))
    assert_fields_close(q.fields, base.fields, ORIENTATION_FREE + ["stretch_k"], rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(q.fields["jacobian"], s ** 3 * base.fields["jacobian"], rtol=1e-8)


def test_surface_grid_orientation_does_not_matter():
    theta = np.linspace(0, np.pi, 17)
    z = np.linspace(0, 1, 6)
    t, zz = np.meshgrid(theta, z, indexing="ij")
    cylinder = np.stack([np.cos(t), np.sin(t), zz], axis=-1)
    q, flipped = grid_quality(cylinder), grid_quality(cylinder[:, ::-1])
    assert q.folded == flipped.folded == 0
    for name in FIELDS_2D[:5]:
        np.testing.assert_allclose(flipped.fields[name][:, ::-1], q.fields[name], rtol=1e-12, err_msg=name)
    chord = 2 * np.sin(np.pi / 32)
    np.testing.assert_allclose(q.fields["jacobian"], chord * 0.2, rtol=1e-12)


# ---- summaries, tables, multi-block


def test_summary_matches_the_fields():
    q = grid_quality(examples.annulus(33, 9, first_spacing=0.02))
    for name, values in q.fields.items():
        stats = q.summary["fields"][name]
        assert stats["min"] == values.min() and stats["max"] == values.max()
        assert stats["mean"] == pytest.approx(values.mean(), rel=1e-12)
    assert q.summary["cells"] == 32 * 8


def test_format_table_has_a_row_per_metric():
    q = grid_quality(examples.two_ellipses(21, 17))
    lines = q.format_table().splitlines()
    assert "20 x 16 cells" in lines[0]
    for name, stats in q.summary["fields"].items():
        row = next(line for line in lines if line.split() and line.split()[0] == name)
        values = [float(v) for v in row.split()[1:]]
        assert values == pytest.approx([stats["min"], stats["mean"], stats["max"]], rel=1e-5)
    rows = [line for line in lines if line.split() and line.split()[0] in q.fields]
    assert len(rows) == len(q.fields) and len({len(r) for r in rows}) == 1  # aligned columns


def test_multiblock_summary_covers_all_cells():
    whole = examples.two_ellipses(25, 13).points
    a, b = StructuredGrid(whole[:9], name="left"), StructuredGrid(whole[8:], name="right")
    m = multiblock_quality(MultiBlockGrid([a, b]))
    full = grid_quality(whole)
    assert m.summary["cells"] == full.cells and m.folded == 0
    for name in ("jacobian", "skewness", "max_angle_deviation_deg", "aspect_ratio", "stretch_j"):
        for key in ("min", "max"):
            assert m.summary["fields"][name][key] == full.summary["fields"][name][key], (name, key)
        assert m.summary["fields"][name]["mean"] == pytest.approx(full.summary["fields"][name]["mean"], rel=1e-12)
    assert [blk["name"] for blk in m.summary["blocks"]] == ["left", "right"]
    json.dumps(m.summary)
    table = m.format_table()
    assert "left" in table and "right" in table and "2 blocks" in table
    assert multiblock_quality([a, b]).summary == m.summary


def test_multiblock_adds_folds_and_rejects_nothing_to_do():
    bad = cartesian(np.arange(5.0), np.arange(4.0))
    bad[[1, 2], [1, 2]] = bad[[2, 1], [2, 1]]
    m = multiblock_quality([StructuredGrid(bad, name="bad"), examples.triangle(9, 9)])
    assert m.folded == grid_quality(bad).folded == 1
    with pytest.raises(meshloom.InputError):
        multiblock_quality([])


def test_progress_is_reported():
    calls = []
    grid_quality(examples.curved_box(9, 8, 7), progress=lambda f, stage: calls.append((f, stage)))
    assert calls and calls[-1][0] == 1.0 and calls[-1][1] == "grid quality"


# ---- bad input


@pytest.mark.parametrize("shape", [(5, 5, 4), (5, 5), (25, 2), (1, 5, 2), (5, 1, 3), (4, 4, 4, 2), (4, 1, 4, 3),
                                   (2, 2, 2, 2, 3)])
def test_wrong_shapes_are_input_errors(shape):
    points = np.zeros(shape)
    with pytest.raises(meshloom.InputError):
        grid_quality(points)
    with pytest.raises(meshloom.InputError):  # the binding checks on its own
        _core.grid_quality(points, None)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("shape", [(4, 3, 2), (4, 3, 3), (3, 3, 3, 3)])
def test_non_finite_points_are_input_errors(bad, shape):
    points = np.ones(shape)
    points[(1,) * (len(shape) - 1) + (0,)] = bad
    with pytest.raises(meshloom.InputError):
        grid_quality(points)
    with pytest.raises(meshloom.InputError, match="grid"):
        _core.grid_quality(points, None)


def test_non_numeric_points_are_input_errors():
    with pytest.raises(meshloom.InputError):
        _core.grid_quality(np.array([["a", "b"]]), None)
    with pytest.raises(meshloom.InputError):
        _core.grid_quality("not an array", None)


def test_max_growth_along_i_sees_a_spacing_jump_either_way():
    from meshloom.structured import StructuredGrid
    from meshloom.structured.quality import max_growth_along_i

    x = np.array([0.0, 1.0, 2.0, 2.25, 2.5, 4.5])  # spacings 1, 1, 0.25, 0.25, 2: ratios 4 down, 8 up
    points = np.stack(np.meshgrid(x, [0.0, 1.0], indexing="ij"), axis=-1)
    assert max_growth_along_i([StructuredGrid(points)]) == pytest.approx(7.0)
    assert max_growth_along_i([StructuredGrid(points[:3])]) == pytest.approx(0.0)
    assert max_growth_along_i([StructuredGrid(points[1:5])]) == pytest.approx(3.0)  # shrinking counts too


def test_cut_kink_measures_the_turn_across_an_o_grid_cut():
    ring = examples.annulus(65, 9).points
    kink, typical = cut_kink(ring)
    assert kink == pytest.approx(360 / 64, rel=1e-6) and typical == pytest.approx(360 / 64, rel=1e-6)
    bent = ring.copy()
    bent[0, 1:-1] = bent[-1, 1:-1] = 1.03 * bent[0, 1:-1]  # the cut points moved outward: a kink there only
    kink, typical = cut_kink(bent)
    assert kink > 3 * typical and typical == pytest.approx(360 / 64, rel=1e-6)
