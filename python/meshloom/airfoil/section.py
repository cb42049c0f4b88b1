"""Airfoil sections as input to body-fitted grids.

An ``Airfoil`` holds a contour in Selig order, counter-clockwise from the upper-surface trailing
edge over the leading edge to the lower-surface trailing edge. A sharp trailing edge closes the
contour (first point == last point); a blunt one leaves a base, the segment from the last point back
to the first. The leading edge is the point farthest from the trailing-edge midpoint, the chord that
distance. Sections come from ``naca`` (4- and 5-digit, analytic), ``airfoil_from_points`` or a
coordinate file (meshloom.io.read_airfoil, Selig and Lednicer); ``redistribute`` puts n points on
the surface with leading- and trailing-edge clustering, ready for O- and C-grids, and
``place_section`` moves, scales and turns a section (a cascade's blade, an H-grid's chord frame).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._arrays import integer_at_least, positive_number, real_array
from .._core import InputError
from .._core import airfoil as _airfoil

NacaSection = _airfoil.NacaSection

__all__ = ["Airfoil", "NacaSection", "airfoil_from_points", "naca", "redistribute", "usual_te_spacing", "growth_ratio",
           "place_section", "MAX_TE_GAP", "SHARP_TOLERANCE"]

# Defaults of the C++ AirfoilOptions (meshloom/airfoil/section.hpp).
MAX_TE_GAP = 0.1
SHARP_TOLERANCE = 1e-7
_NACA_SAMPLES = 1001  # analytic points per side that the spline of a NACA section goes through


@dataclass
class Airfoil:
    """An airfoil contour.

    points    float64 (n, 2), Selig order (upper TE -> LE -> lower TE); sharp TE: points[0] == points[-1]
    chord     distance from the leading edge to the trailing-edge midpoint, in the units of points
    sharp_te  False for a blunt trailing edge (points[0] != points[-1], a base between them)
    le_index  index of the leading edge in points
    name      the section's name (file header, "NACA 2412")
    reversed  the input ran clockwise and was reversed
    notes     what was changed in the input, in words, for the user
    base      blunt TE after ``redistribute``: float64 (m, 2) from the lower TE (points[-1]) to the
              upper TE (points[0]), both included; None otherwise
    """

    points: np.ndarray
    chord: float
    sharp_te: bool
    le_index: int
    name: str = ""
    reversed: bool = False
    notes: list[str] = field(default_factory=list)
    base: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.points = real_array(self.points, "airfoil points", ndim=2, last=(2,))
        if self.base is not None:
            self.base = real_array(self.base, "airfoil base points", ndim=2, last=(2,))

    @property
    def upper(self) -> np.ndarray:
        """Upper surface, TE -> LE (a view)."""
        return self.points[: self.le_index + 1]

    @property
    def lower(self) -> np.ndarray:
        """Lower surface, LE -> TE (a view)."""
        return self.points[self.le_index:]

    @property
    def leading_edge(self) -> np.ndarray:
        return self.points[self.le_index]

    @property
    def nose_radius(self) -> float:
        """Radius of the circle through the leading-edge point and its two neighbours (in the
        contour's units; NACA 0012: 0.0158 chord, the analytic 1.1019 t^2 = 0.0159). It resolves the
        nose only as finely as the contour's points do: NACA 0004 on 201 points gives 0.0022 for 0.0018."""
        a, c, b = self.points[self.le_index - 1], self.points[self.le_index], self.points[self.le_index + 1]
        u, v = c - a, b - a
        twice_area = abs(u[0] * v[1] - u[1] * v[0])
        if twice_area == 0:
            return math.inf
        return float(np.linalg.norm(u) * np.linalg.norm(b - c) * np.linalg.norm(v) / (2 * twice_area))

    @property
    def trailing_edge(self) -> np.ndarray:
        """Midpoint of the two trailing-edge points."""
        return 0.5 * (self.points[0] + self.points[-1])

    @property
    def te_gap(self) -> float:
        """Distance between the two trailing-edge points (0 for a sharp TE)."""
        return float(np.linalg.norm(self.points[0] - self.points[-1]))

    def closed_contour(self) -> np.ndarray:
        """The contour once around, counter-clockwise, without repeating its first point: for a
        sharp TE points[:-1]; for a blunt one the surface points followed by the interior base points
        (the O-grid's wall)."""
        if self.sharp_te:
            return self.points[:-1].copy()
        inner = self.base[1:-1] if self.base is not None else np.empty((0, 2))
        return np.concatenate([self.points, inner])


def _from_core(d: dict, name: str | None = None, reversed_: bool = False, notes=()) -> Airfoil:
    merged = list(notes) + [n for n in d["notes"] if n not in notes]
    return Airfoil(points=d["points"], chord=float(d["chord"]), sharp_te=bool(d["sharp_te"]),
                   le_index=int(d["le_index"]), name=d["name"] if name is None else name,
                   reversed=bool(d["reversed"]) or reversed_, notes=merged, base=d["base"])


def airfoil_from_points(points, name: str = "", *, max_te_gap: float = MAX_TE_GAP,
                        sharp_tolerance: float = SHARP_TOLERANCE) -> Airfoil:
    """Check a contour (float64 (n, 2), starting and ending at the trailing edge) and return it as
    an Airfoil. A clockwise contour is reversed (``reversed`` is set and a note says so); a TE gap up
    to ``sharp_tolerance`` chords is closed; a gap up to ``max_te_gap`` times the section's thickness
    is a blunt TE, a larger one an open contour. InputError for fewer than 5 points, NaN, duplicate
    consecutive points, self-intersection and open contours, naming the points involved."""
    p = real_array(points, "airfoil contour", ndim=2, last=(2,))
    return _from_core(_airfoil.make_airfoil(p, float(max_te_gap), float(sharp_tolerance), str(name)))


def usual_te_spacing(n: int) -> float:
    """The trailing-edge spacing (chords) that suits ``n`` surface points: 0.8 / n, 0.4 times the
    uniform spacing of a surface's n / 2 intervals (airfoil_grid's default for a sharp TE, and where
    ``redistribute``'s trailing-edge ramp hands over to the tanh by default)."""
    return 0.8 / n


def growth_ratio(value, name: str) -> float:
    """``value`` as a float; InputError naming ``name`` unless it is a finite ratio above 1."""
    if isinstance(value, bool):
        raise InputError(f"{name} is a ratio of neighbouring spacings (a number above 1), got {value!r}")
    v = positive_number(value, name)
    if not v > 1:
        raise InputError(f"{name} is a ratio of neighbouring spacings and must be above 1, got {value!r}")
    return v


def redistribute(airfoil, n: int, le_spacing: float, te_spacing: float, n_base: int | None = None, *,
                 max_te_gap: float | None = None, sharp_tolerance: float = SHARP_TOLERANCE,
                 te_growth: float | None = None, te_blend_spacing: float | None = None) -> Airfoil:
    """``n`` points on the surface of ``airfoil`` (an Airfoil or a (n, 2) contour), from the upper
    TE over the LE to the lower TE, on a C2 cubic spline through its points.

    The leading edge is found on the spline (the point farthest from the TE midpoint) and becomes
    point ``le_index = n // 2`` exactly (the middle one for odd n). Each surface gets a two-sided
    tanh distribution in arc length with end spacings ``le_spacing`` and ``te_spacing`` in chords;
    odd n gives symmetric sections mirrored points. A blunt TE also gets ``n_base`` uniform points on its base (corners
    included; None: about gap / te_spacing + 1, at least 3), in ``base``.

    Corner grading: ``te_growth`` (a ratio, > 1, e.g. 1.2) puts a geometric ramp in front of the
    tanh at each TE point: the spacing starts at ``te_spacing`` and grows by at most ``te_growth``
    per point (the same ratio r <= te_growth throughout, over the fewest points that reach it)
    until it reaches ``te_blend_spacing`` (chords; default ``usual_te_spacing(n)`` = 0.8 / n); from
    there each surface is the two-sided tanh from that spacing to ``le_spacing``, joined with the
    ratio r. For a blunt TE whose corners must take a first cell far below the surface spacing:
    the tanh then keeps its usual end spacing, and mid-chord its usual resolution. No ramp when
    ``te_spacing >= te_blend_spacing``. The ramp costs points: on NACA 0012 at n = 252 from 1e-5
    it takes 32 a side, and mid-chord the spacing is 0.0205 chords (0.0283 for the tanh from
    1e-5, 0.0141 for the tanh from 0.8 / n). InputError for a ratio that is not a finite number
    above 1, a blend spacing that is not positive, a ramp that leaves a surface fewer than 3
    points, and a tanh on the points left that would grow faster than ``te_growth`` (too few points
    for the ramp: use more, a larger te_growth or a smaller te_blend_spacing).

    ``max_te_gap`` is the open-contour limit of ``airfoil_from_points``; None accepts whatever
    trailing edge an Airfoil already has (and uses the default for a plain array).
    """
    n = integer_at_least(n, "n", 5)
    le_spacing = positive_number(le_spacing, "le_spacing")
    te_spacing = positive_number(te_spacing, "te_spacing")
    if te_growth is None:
        if te_blend_spacing is not None:
            raise InputError("te_blend_spacing ends the trailing-edge ramp: give te_growth too")
        te_growth, te_blend_spacing = 0.0, 0.0
    else:
        te_growth = growth_ratio(te_growth, "te_growth")
        te_blend_spacing = usual_te_spacing(n) if te_blend_spacing is None else positive_number(
            te_blend_spacing, "te_blend_spacing")
    n_base = 0 if n_base is None else integer_at_least(n_base, "n_base", 2)
    if isinstance(airfoil, Airfoil):
        points, name, rev, notes = airfoil.points, airfoil.name, airfoil.reversed, airfoil.notes
        gap = 1e300 if max_te_gap is None else float(max_te_gap)
    else:
        points = real_array(airfoil, "airfoil contour", ndim=2, last=(2,))
        name, rev, notes = "", False, []
        gap = MAX_TE_GAP if max_te_gap is None else float(max_te_gap)
    d = _airfoil.redistribute_airfoil(points, n, le_spacing, te_spacing, n_base, gap, float(sharp_tolerance),
                                      te_growth, te_blend_spacing)
    return _from_core(d, name=name, reversed_=rev, notes=notes)


def naca(code: str, n: int = 201, sharp_te: bool = True, le_spacing: float | None = None,
         te_spacing: float | None = None, n_base: int | None = None) -> Airfoil:
    """A NACA 4-digit ("0012", "2412") or 5-digit ("23012", reflexed "23112") section with chord 1
    and the LE of its camber line at (0, 0), as ``n`` redistributed surface points (see
    ``redistribute``). ``sharp_te`` uses the modified thickness coefficient -0.1036 that closes the
    TE; otherwise the standard -0.1015 leaves a base of 0.021 t chords (t the thickness).

    Default spacings: le_spacing = 0.4 / (n - 1) and te_spacing = 1 / (n - 1) chords, 0.2 and 0.5
    times the uniform spacing of the surface's n / 2 intervals.
    """
    if not isinstance(code, str):
        raise InputError(f"NACA designation must be a string such as '0012', got {code!r}")
    n = integer_at_least(n, "n", 5)
    le_spacing = 0.4 / (n - 1) if le_spacing is None else le_spacing
    te_spacing = 1.0 / (n - 1) if te_spacing is None else te_spacing
    section = NacaSection(code)
    raw = _airfoil.make_airfoil(section.contour(_NACA_SAMPLES, bool(sharp_te)), MAX_TE_GAP, SHARP_TOLERANCE,
                                section.name)
    return redistribute(_from_core(raw), n, le_spacing, te_spacing, n_base)


def place_section(points: np.ndarray, leading_edge, trailing_edge, chord: float, stagger: float) -> np.ndarray:
    """``points`` of a section moved so that its leading edge is at the origin, scaled to ``chord``
    and turned so that the chord line makes ``stagger`` degrees with +x (rotation about the LE)."""
    le, te = np.asarray(leading_edge, float), np.asarray(trailing_edge, float)
    d = te - le
    turn = math.radians(stagger) - math.atan2(d[1], d[0])
    c, s = math.cos(turn), math.sin(turn)
    q = (np.asarray(points, float) - le) * (chord / float(np.hypot(*d)))
    return np.stack([c * q[:, 0] - s * q[:, 1], s * q[:, 0] + c * q[:, 1]], axis=-1)
