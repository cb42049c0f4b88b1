"""Airfoil sections: NACA geometry, contour checks, redistribution, first-cell height."""
import math

import numpy as np
import pytest

import meshloom
from meshloom.airfoil import Airfoil, NacaSection, airfoil_from_points, first_cell_height, naca, redistribute

STANDARD = np.array([0.2969, -0.1260, -0.3516, 0.2843, -0.1015])


def textbook_naca4(m, p, t, x, a4=-0.1015):
    """NACA 4-digit surfaces written out independently (Abbott & von Doenhoff)."""
    yt = 5 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 + a4 * x**4)
    if m == 0:
        yc, dyc = np.zeros_like(x), np.zeros_like(x)
    else:
        yc = np.where(x < p, m / p**2 * (2 * p * x - x**2), m / (1 - p)**2 * (1 - 2 * p + 2 * p * x - x**2))
        dyc = np.where(x < p, 2 * m / p**2 * (p - x), 2 * m / (1 - p)**2 * (p - x))
    th = np.arctan(dyc)
    upper = np.stack([x - yt * np.sin(th), yc + yt * np.cos(th)], axis=1)
    lower = np.stack([x + yt * np.sin(th), yc - yt * np.cos(th)], axis=1)
    return upper, lower


def surface_y(surface, x):
    """y of a surface polyline at x (sorted by x first)."""
    order = np.argsort(surface[:, 0])
    return np.interp(x, surface[order, 0], surface[order, 1])


def test_naca0012_thickness():
    a = naca("0012", n=401)
    t03 = surface_y(a.upper, 0.3) - surface_y(a.lower, 0.3)
    assert t03 == pytest.approx(0.12, abs=1e-3)
    x = np.linspace(0.01, 0.99, 9801)
    thickness = surface_y(a.upper, x) - surface_y(a.lower, x)
    assert thickness.max() == pytest.approx(0.12, abs=1e-3)
    assert x[np.argmax(thickness)] == pytest.approx(0.3, abs=0.01)
    section = NacaSection("0012")
    assert 2 * section.half_thickness([0.3])[0] == pytest.approx(0.12, abs=1e-3)
    assert section.thickness == 0.12 and section.name == "NACA 0012"


@pytest.mark.parametrize("code,m,p,t", [("2412", 0.02, 0.4, 0.12), ("4415", 0.04, 0.4, 0.15), ("0009", 0, 0, 0.09)])
def test_contour_matches_the_textbook_formula(code, m, p, t):
    k = 40
    x = 0.5 * (1 - np.cos(np.pi * np.arange(k + 1) / k))
    upper, lower = textbook_naca4(m, p, t, x)
    c = NacaSection(code).contour(k + 1, sharp_te=False)
    assert np.allclose(c[: k + 1], upper[::-1], atol=1e-14)
    assert np.allclose(c[k:], lower, atol=1e-14)


def test_symmetric_sections_are_symmetric():
    for a in (naca("0012", n=201), naca("0015", n=151, sharp_te=False, te_spacing=2e-3)):
        n = len(a.points)
        assert a.le_index == (n - 1) // 2
        mirrored = a.points[::-1] * [1, -1]
        assert np.allclose(a.points, mirrored, atol=1e-10)
        assert np.allclose(a.leading_edge, [0, 0], atol=1e-10)
        assert a.chord == pytest.approx(1.0, abs=1e-12)


def test_camber_lines():
    x = np.linspace(0, 1, 100001)
    yc, slope = NacaSection("2412").camber(x)
    assert yc.max() == pytest.approx(0.02, abs=1e-9)
    assert x[np.argmax(yc)] == pytest.approx(0.4, abs=1e-4)
    for code in ("23012", "23112"):
        yc, _ = NacaSection(code).camber(x)
        assert x[np.argmax(yc)] == pytest.approx(0.15, abs=2e-3), code
        assert abs(yc[0]) < 1e-15 and abs(yc[-1]) < 1e-15
    # 5-digit standard line with NACA's constants r = 0.2025, k1 = 15.957 written out.
    r, k1 = 0.2025, 15.957
    expected = np.where(x < r, k1 / 6 * (x**3 - 3 * r * x**2 + r**2 * (3 - r) * x), k1 * r**3 / 6 * (1 - x))
    assert np.allclose(NacaSection("23012").camber(x)[0], expected, atol=1e-15)
    # The slope is the derivative of the camber line.
    yc, slope = NacaSection("23112").camber(x)
    assert np.allclose(np.gradient(yc, x)[1:-1], slope[1:-1], atol=1e-6)
    # Reflexed: behind x = r the line curves up (the slope grows) where the standard one is straight.
    aft = x > 0.25
    assert np.all(np.diff(slope[aft]) > 0)
    assert np.ptp(NacaSection("23012").camber(x[aft])[1]) < 1e-15


def test_sharp_and_blunt_trailing_edges():
    for code in ("0012", "4415", "23015"):
        sharp = naca(code, n=101)
        assert sharp.sharp_te and sharp.te_gap == 0.0
        assert np.array_equal(sharp.points[0], sharp.points[-1])
        blunt = naca(code, n=101, sharp_te=False)
        t = NacaSection(code).thickness
        # Half thickness at x = 1 is 5 t (sum of the standard coefficients) = 5 t 0.0021, laid off
        # on both sides of the camber line.
        assert STANDARD.sum() == pytest.approx(0.0021, abs=1e-15)
        assert blunt.te_gap == pytest.approx(2 * 5 * t * STANDARD.sum(), abs=1e-12)
        assert not blunt.sharp_te and blunt.base is not None
        assert np.array_equal(blunt.base[0], blunt.points[-1]) and np.array_equal(blunt.base[-1], blunt.points[0])
    assert naca("0012", sharp_te=False).te_gap == pytest.approx(0.00252, abs=1e-12)


def test_redistributed_spacings_are_met():
    a = naca("2412", n=301, le_spacing=1e-3, te_spacing=2e-3)
    p, i = a.points, a.le_index
    assert len(p) == 301 and i == 150
    gaps = np.linalg.norm(np.diff(p, axis=0), axis=1)
    assert gaps[i - 1] == pytest.approx(1e-3 * a.chord, rel=2e-3)
    assert gaps[i] == pytest.approx(1e-3 * a.chord, rel=2e-3)
    assert gaps[0] == pytest.approx(2e-3 * a.chord, rel=1e-4)
    assert gaps[-1] == pytest.approx(2e-3 * a.chord, rel=1e-4)
    # Clustered at both ends of each surface: the largest spacing is inside.
    assert gaps.max() > 5 * gaps[i] and 0 < np.argmax(gaps[:i]) < i - 1
    # The LE is the farthest point from the TE, and the chord its distance.
    d = np.linalg.norm(p - a.trailing_edge, axis=1)
    assert np.argmax(d) == i and d[i] == pytest.approx(a.chord, abs=1e-14)


def test_blunt_base_points():
    a = naca("0012", n=201, sharp_te=False, te_spacing=5e-4, n_base=9)
    assert a.base.shape == (9, 2)
    assert np.allclose(np.diff(a.base[:, 1]), a.te_gap / 8, atol=1e-15)
    loop = a.closed_contour()
    assert len(loop) == 201 + 7
    # The closed loop is counter-clockwise and simple: positive shoelace area close to 0012's 0.0822.
    x, y = loop[:, 0], loop[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert area == pytest.approx(0.0822, abs=5e-4)
    assert len(naca("0012").closed_contour()) == 200


def test_redistribute_a_clockwise_coarse_section():
    coarse = NacaSection("4415").contour(41)[::-1]  # lower surface first: clockwise
    a = airfoil_from_points(coarse, "4415 coarse")
    assert a.reversed and any("clockwise" in note for note in a.notes)
    assert np.array_equal(a.points, coarse[::-1])
    r = redistribute(a, 121, 2e-3, 5e-3)
    assert r.reversed and r.notes == a.notes and r.name == "4415 coarse"
    assert r.points[1, 1] > r.points[-2, 1]  # starts on the upper surface
    # The spline through 41 points per side stays close to the analytic section.
    exact = NacaSection("4415").contour(20001)
    for ours, theirs in ((r.upper, exact[:20001]), (r.lower, exact[20000:])):
        inner = (ours[:, 0] > 0.02) & (ours[:, 0] < 0.98)
        assert np.abs(ours[inner, 1] - surface_y(theirs, ours[inner, 0])).max() < 2e-5
    assert isinstance(redistribute(coarse, 61, 2e-3, 5e-3), Airfoil)


@pytest.mark.parametrize("kwargs,match", [
    (dict(n=3), "at least 5"),
    (dict(n=20.5), "integer"),
    (dict(le_spacing=0.0), "le_spacing"),
    (dict(te_spacing=float("nan")), "te_spacing"),
    (dict(n_base=1), "n_base"),
    (dict(n=21, le_spacing=0.5, te_spacing=0.6), "upper surface"),
])
def test_redistribute_rejects_bad_arguments(kwargs, match):
    args = dict(n=101, le_spacing=1e-3, te_spacing=1e-3)
    args.update(kwargs)
    with pytest.raises(meshloom.InputError, match=match):
        redistribute(naca("0012", sharp_te=False), **args)


DIAMOND = [[1, 0], [0.5, 0.1], [0, 0], [0.5, -0.1], [1, 0]]


@pytest.mark.parametrize("points,match", [
    (DIAMOND[:4], "at least 5"),
    ([[1, 0], [0.5, 0.1], [0.5, 0.1], [0, 0], [0.5, -0.1], [1, 0]], "points 1 and 2 coincide"),
    ([[1, 0], [0.75, 0.1], [0.5, -0.1], [0.25, -0.1], [0, 0], [0.25, 0.1], [0.5, 0.1], [0.75, -0.1], [1, 0]],
     "intersects itself"),
    ([[1, 0], [0.75, 0.05], [0.5, 0.1], [0.25, 0.08], [0, 0]], "open"),
    ([[1, 0], [0.5, 0.1], [0, np.nan], [0.5, -0.1], [1, 0]], "NaN"),
    ([[1, 0, 0]] * 5, "2 coordinates"),
    ("not points", "real numbers"),
])
def test_bad_contours(points, match):
    with pytest.raises(meshloom.InputError, match=match):
        airfoil_from_points(points)


def test_te_gap_limits():
    p = np.array(DIAMOND, dtype=float)
    p[-1, 1] = -1e-9
    a = airfoil_from_points(p)
    assert a.sharp_te and a.te_gap == 0 and a.notes
    p[-1, 1] = -0.05  # a quarter of the thickness
    with pytest.raises(meshloom.InputError, match="raise max_te_gap"):
        airfoil_from_points(p)
    assert not airfoil_from_points(p, max_te_gap=0.3).sharp_te


def test_naca_bad_designations():
    for code in ("12", "abcd", "2012", "26012", "23212", "0000", 12):
        with pytest.raises(meshloom.InputError):
            naca(code)
    with pytest.raises(meshloom.InputError, match="x must be in"):
        NacaSection("0012").camber([1.5])


def test_first_cell_height_by_hand():
    re = 6e6
    cf = (2 * math.log10(re) - 0.65) ** -2.3  # Schlichting
    u_tau = math.sqrt(cf / 2)                 # for U = 1
    nu = 1.0 / re                             # U c / Re with c = 1
    y = first_cell_height(1.0, re)
    assert y == pytest.approx(1.0 * nu / u_tau, rel=1e-12)
    assert 1e-6 < y < 5e-6
    assert first_cell_height(2.0, re, chord=3.0) == pytest.approx(6 * y, rel=1e-12)
    white = first_cell_height(1.0, re, correlation="white")
    assert white == pytest.approx(1 / (re * math.sqrt(0.013 * re ** (-1 / 7))), rel=1e-12)
    assert white == pytest.approx(y, rel=0.05)
    assert first_cell_height(1.0, 1e7) < y  # thinner boundary layer at higher Re


@pytest.mark.parametrize("args", [(0, 6e6), (-1, 6e6), (1, 0), (1, -5), (1, float("nan")), (1, 6e6, 0),
                                  ("one", 6e6), (1, 2.0)])
def test_first_cell_height_rejects_bad_input(args):
    with pytest.raises(meshloom.InputError):
        first_cell_height(*args)
    with pytest.raises(meshloom.InputError, match="correlation"):
        first_cell_height(1, 6e6, correlation="blasius")
