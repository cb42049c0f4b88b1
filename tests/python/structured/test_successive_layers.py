import numpy as np
import pytest

import meshloom
from meshloom.examples import successive_layers as le
from meshloom.structured import successive_layers
from meshloom.structured.stretching import exponential


def closed_areas(points, cell_areas):
    """Signed cell areas of a closed grid, the closing cells (last point back to the first) included."""
    return cell_areas(np.concatenate([points, points[:1]]))


def quad_area(a, b, c, d):
    return 0.5 * ((c[..., 0] - a[..., 0]) * (d[..., 1] - b[..., 1]) - (c[..., 1] - a[..., 1]) * (d[..., 0] - b[..., 0]))


def oscillation(points):
    """Largest second difference of the normal distances along each layer of a closed grid, over their mean."""
    t = np.linalg.norm(points[:, 1:] - points[:, :-1], axis=-1)
    second = np.roll(t, 1, 0) - 2 * t + np.roll(t, -1, 0)
    return np.abs(second).max(axis=0) / t.mean(axis=0)


def test_plate_layers_follow_eq_331_as_rectangles():
    x = np.linspace(0, 3, 13) ** 1.3
    g = successive_layers(np.stack([x, 0 * x], 1), 2.0, 12, 3.0)
    assert g.points.shape == (13, 13, 2)
    assert np.allclose(g.points[:, :, 0], x[:, None], atol=1e-12)
    assert np.allclose(g.points[:, :, 1], exponential(2.0, 12, 3.0)[None, :], atol=1e-12)
    assert g.metadata["closed"] is False


@pytest.mark.parametrize("epsilon", [0.0, 0.25, 1.0])
def test_undamped_cells_have_the_areas_of_eq_335(epsilon):
    curve = le.ellipse_curve(60, 1.0, 0.4)
    g = successive_layers(curve, 0.2, 6, 2.0, epsilon=epsilon, damping=0, closed=True, corner_angle=180).points
    p = np.concatenate([g, g[:1]])
    area = quad_area(p[:-1, :-1], p[1:, :-1], p[1:, 1:], p[:-1, 1:])
    edge = np.linalg.norm(p[1:] - p[:-1], axis=-1)
    h = np.diff(exponential(0.2, 6, 2.0))
    want = (epsilon * edge[:, :-1] + (1 - epsilon) * edge[:, :1]) * h[None, :]
    exact = np.isclose(area, want, rtol=1e-10, atol=0)
    # Every cell but the one closing each layer onto its first cell.
    assert np.all((~exact).sum(axis=0) <= 1)
    assert exact.sum() >= area.size - 6


@pytest.mark.parametrize("epsilon", [0.25, 0.0, 1.0])
def test_lecture_ellipse_is_unfolded_outside_and_damping_reduces_oscillations(epsilon, cell_areas):
    undamped, damped = le.ellipse(epsilon, 0), le.ellipse(epsilon, 5)
    for g in (undamped, damped):
        assert g.points.shape == (80, 11, 2)
        assert closed_areas(g.points, cell_areas).min() > 0
        outer = g.points[:, -1]
        assert np.all(outer[:, 0] ** 2 + outer[:, 1] ** 2 / 0.01 > 1)
        assert np.array_equal(g.points[:, 0], le.ellipse_curve(80))
    before, after = oscillation(undamped.points), oscillation(damped.points)
    assert after[-1] < 0.6 * before[-1]
    assert np.allclose(le.normal_distance_oscillation(damped), after)


@pytest.mark.parametrize("epsilon", [0.25, 0.0])
def test_undamped_oscillations_grow_from_layer_to_layer_as_in_fig_334(epsilon):
    # Fig. 3.3.4 (no damping): small oscillations that amplify from one layer to the next. Each new
    # point is placed from the one before it (eq. 3.3.6: an error in d comes back as minus itself in
    # e), so along the flanks the normal distances zigzag more each layer; five passes of damping
    # (Fig. 3.3.5) keep them an order of magnitude smaller. (The ends, where the wall turns fast,
    # vary t smoothly but more: left out.)
    flanks = (-0.7, 0.7)
    undamped = le.normal_distance_oscillation(le.ellipse(epsilon, 0), flanks)
    damped = le.normal_distance_oscillation(le.ellipse(epsilon, 5), flanks)
    assert np.all(np.diff(undamped) > 0)
    assert undamped[-1] > 2.5 * undamped[0]
    assert np.all(damped < 0.1 * undamped)


@pytest.mark.parametrize("x_range", [(5, 6), (0.7, -0.7), "ab", (1,)])
def test_oscillation_range_without_wall_points_is_an_input_error(x_range):
    with pytest.raises(meshloom.InputError, match="x_range"):
        le.normal_distance_oscillation(le.ellipse(0.25, 0), x_range)


def test_ellipse_first_layer_distance_and_wall_orthogonality():
    curve = le.ellipse_curve(160, 1.0, 0.5)
    g = successive_layers(curve, 0.1, 10, 3.0, closed=True, damping=0).points
    h1 = exponential(0.1, 10, 3.0)[1]
    first = np.linalg.norm(g[:, 1] - g[:, 0], axis=-1)
    assert np.median(np.abs(first / h1 - 1)) < 0.02
    # The line leaves each wall point within the turning angle there of both edge normals.
    a, b, c = np.roll(curve, 1, 0), curve, np.roll(curve, -1, 0)
    line = g[:, 1] - g[:, 0]

    def angle(u, v):
        return np.arctan2(np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]), np.sum(u * v, axis=1))

    def left(t):
        return np.stack([-t[:, 1], t[:, 0]], 1)

    turn = angle(b - a, c - b)
    assert np.all(angle(line, left(b - a)) <= turn + 1e-12)
    assert np.all(angle(line, left(c - b)) <= turn + 1e-12)
    assert np.degrees(turn.max()) < 8


def test_counter_clockwise_closed_curve_is_reversed_and_grows_outside(cell_areas):
    ccw = le.ellipse_curve(50, 1.0, 0.5)[::-1]
    g = successive_layers(ccw, 0.3, 5, 0.0, closed=True)
    assert g.metadata["reversed"] is True
    assert np.allclose(g.points[0, 0], ccw[0]) and np.allclose(g.points[1, 0], ccw[-1])
    assert closed_areas(g.points, cell_areas).min() > 0
    r = g.points[:, -1]
    assert np.all(r[:, 0] ** 2 + r[:, 1] ** 2 / 0.25 > 1)
    seam = np.vstack([ccw, ccw[:1]])  # a repeated first point closes the curve and repeats the seam line
    gs = successive_layers(seam, 0.3, 5, 0.0)
    assert gs.points.shape == (51, 6, 2) and np.array_equal(gs.points[0], gs.points[-1])


def test_corner_exterior_and_cavity(cell_areas):
    ext = le.corner_exterior()
    assert ext.points.shape == (41, 21, 2)
    assert cell_areas(ext.points).min() > 0
    assert np.all(ext.points[:, 1:].min(axis=-1) < 0)  # outside the quadrant x, y > 0
    cav = le.cavity_corner()
    assert cell_areas(cav.points).min() > 0
    assert np.all(cav.points.min(axis=-1) >= -1e-12)  # inside the cavity
    # Without the linear variation of h at the corner the grid lines cross: a MeshingError naming the layer.
    with pytest.raises(meshloom.MeshingError, match=r"layer \d+: cells fold"):
        le.cavity_corner(corner_angle=180)


def test_naca0012_o_grid(cell_areas):
    g = le.naca0012()
    assert g.points.shape == (120, 31, 2)
    assert closed_areas(g.points, cell_areas).min() > 0
    assert np.array_equal(g.points[:, 0], le.naca0012_curve())
    # The formula closes the trailing edge: y(1) is 0 to 1e-4.
    x = 1.0
    assert abs(0.6 * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)) < 1e-4


def test_folding_is_a_meshing_error():
    th = np.linspace(0, np.pi, 21)  # the upper half circle run counter-clockwise: the centre is on the left
    with pytest.raises(meshloom.MeshingError, match="layer"):
        successive_layers(np.stack([np.cos(th), np.sin(th)], 1), 2.0, 20, 0.0)


def test_bad_input():
    line = np.stack([np.linspace(0, 1, 5), np.zeros(5)], 1)
    cases = [
        (line[:2], {}, "at least 3"),
        (np.where(np.arange(10).reshape(5, 2) == 3, np.nan, line), {}, "NaN"),
        (line, {"N": 0}, "N must be"),
        (line, {"epsilon": 1.5}, "epsilon"),
        (line, {"epsilon": -0.1}, "epsilon"),
        (line, {"L": 0.0}, "L must be positive"),
        (line, {"damping": -1}, "damping"),
        (np.array([[0, 0], [1, 0], [1, 0], [2, 0]], float), {}, "coincide"),
        (np.array([[0, 0], [1, 1], [1, 0], [0, 1], [-1, 2]], float), {}, "touches itself"),
        (np.array([[0, 0], [1, 0], [1, 1], [0.5, 0]], float), {}, "touches itself"),
        (np.zeros((4, 3)), {}, "2 coordinates"),
        (line, {"closed": "yes"}, "closed"),
    ]
    for points, kw, message in cases:
        args = {"L": 0.1, "N": 4, "s": 0.0, **kw}
        with pytest.raises(meshloom.InputError, match=message):
            successive_layers(points, **args)
    with pytest.raises(meshloom.InputError, match="closed=True"):
        successive_layers(np.array([[0, 0], [1, 0], [1, 1], [0, 0]], float), 0.1, 4, 0.0, closed=False)


