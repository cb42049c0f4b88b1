import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meshloom
from meshloom.structured import CubicSpline, ParametricCurve, Polyline, discretize
from meshloom.structured.stretching import tanh_two_sided


def test_polyline_length_and_distribution():
    line = Polyline([[0, 0], [3, 0], [3, 4]])
    assert line.length == pytest.approx(7.0)
    pts = discretize(line, 8)
    assert np.allclose(np.linalg.norm(np.diff(pts, axis=0), axis=1), 1.0)


def test_periodic_spline_closes_a_circle():
    t = np.linspace(0, 2 * np.pi, 33)[:-1]
    spline = CubicSpline(np.stack([np.cos(t), np.sin(t), 0.5 * np.ones_like(t)], axis=1), periodic=True)
    assert spline.periodic and spline.dim == 3
    assert spline.length == pytest.approx(2 * np.pi, rel=1e-5)
    pts = discretize(spline, 65)
    assert np.allclose(pts[0], pts[-1])
    assert np.allclose(np.linalg.norm(pts[:, :2], axis=1), 1.0, atol=1e-5)


def test_parametric_curve_from_a_callable():
    ellipse = ParametricCurve(lambda t: np.stack([2 * np.cos(t), np.sin(t)], axis=-1), 0, 2 * np.pi, periodic=True)
    # Ramanujan's approximation of the ellipse perimeter is accurate to ~1e-9 here.
    a, b = 2.0, 1.0
    h = ((a - b) / (a + b)) ** 2
    perimeter = np.pi * (a + b) * (1 + 3 * h / (10 + np.sqrt(4 - 3 * h)))
    assert ellipse.length == pytest.approx(perimeter, rel=1e-8)
    scalar = ParametricCurve(lambda t: (t, t * t), 0.0, 1.0, samples=200)  # non-vectorized callable
    assert scalar.length == pytest.approx(1.4789428575445975, rel=1e-8)


def test_clustered_distribution_along_a_curve():
    line = Polyline([[0, 0, 0], [0, 0, 2]])
    s = tanh_two_sided(31, 1e-3, 1e-2, length=2.0)
    z = discretize(line, distribution=s)[:, 2]
    assert np.isclose(z[1], 1e-3, rtol=1e-6) and np.isclose(z[-1] - z[-2], 1e-2, rtol=1e-6)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.floats(-10, 10), st.floats(-10, 10)), min_size=2, max_size=12, unique=True))
def test_arc_length_is_monotone_and_ends_match(raw):
    pts = np.array(raw)
    if np.any(np.linalg.norm(np.diff(pts, axis=0), axis=1) < 1e-3):
        return
    spline = CubicSpline(pts)
    out = discretize(spline, 50)
    assert np.allclose(out[0], pts[0], atol=1e-9) and np.allclose(out[-1], pts[-1], atol=1e-9)
    chords = np.linalg.norm(np.diff(out, axis=0), axis=1)
    # Equal arc-length steps: every chord is at most the step length.
    assert np.all(chords <= spline.length / 49 * (1 + 1e-9))


@pytest.mark.parametrize("make,match", [
    (lambda: Polyline([[0, 0]]), "at least 2 points"),
    (lambda: Polyline([[1, 1], [1, 1], [1, 1]]), "zero length"),
    (lambda: CubicSpline([[0, 0], [1, 0], [1, 0], [2, 1]]), "duplicate consecutive"),
    (lambda: Polyline([[0, 0], [np.nan, 1]]), "non-finite"),
    (lambda: Polyline([[0, 0, 0, 0], [1, 1, 1, 1]]), "shape"),
    (lambda: Polyline([["a", "b"], ["c", "d"]]), "real numbers"),
    (lambda: ParametricCurve(lambda t: (t, t), 1.0, 0.0), "t0 < t1"),
    (lambda: ParametricCurve(lambda t: np.stack([t, t], -1), 0, 1, periodic=True), "does not close"),
    (lambda: discretize(Polyline([[0, 0], [1, 0]]), 5, [0, 0.5, 1]), "distribution has 3"),
])
def test_bad_curve_input(make, match):
    with pytest.raises(meshloom.InputError, match=match):
        make()
