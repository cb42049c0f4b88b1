"""Selig or Lednicer: a Selig file whose first point has whole-number coordinates (a section in mm,
its trailing edge at '150 20') is not a Lednicer count line (issue 3, bad input)."""
import numpy as np
import pytest

import meshloom
from meshloom.airfoil import NacaSection
from meshloom.io import read_airfoil
from meshloom.io.airfoil_dat import parse_airfoil_dat

K = 40  # points per side


def rows(points, fmt="{:.9f} {:.9f}\n"):
    return "".join(fmt.format(x, y) for x, y in points)


def whole(point):
    return "{:.0f} {:.0f}\n".format(*point)


def mm_section(code, chord, te_upper, sharp_te=False):
    """A section in mm, Selig order, moved so that its upper TE point is ``te_upper`` (whole numbers)."""
    p = NacaSection(code).contour(K, sharp_te=sharp_te) * chord
    return p + (np.asarray(te_upper, float) - p[0])


@pytest.mark.parametrize("name_line", ["NACA 4415 mm\n", ""])
def test_mm_selig_whose_first_point_is_whole_numbers(tmp_path, name_line):
    p = mm_section("4415", 150.0, (150, 20))
    path = tmp_path / "mm.dat"
    path.write_text(name_line + whole(p[0]) + rows(p[1:]))
    name, points, fmt = parse_airfoil_dat(path.read_text())
    assert fmt == "selig" and np.allclose(points, p, atol=1e-8)
    a = read_airfoil(path)
    assert a.chord == pytest.approx(150.0, rel=1e-3) and not a.sharp_te and not a.reversed
    # '150.0 20.0', and a sharp TE at '150.0 0.0' (the y of 0 was never a count).
    path.write_text(name_line + "150.0 20.0\n" + rows(p[1:]))
    assert parse_airfoil_dat(path.read_text())[2] == "selig"
    s = mm_section("0012", 150.0, (150, 0), sharp_te=True)
    path.write_text(name_line + "150.0 0.0\n" + rows(s[1:-1]) + "150.0 0.0\n")
    assert read_airfoil(path).sharp_te


def test_mm_selig_whose_first_point_matches_the_line_count(tmp_path):
    # 2K - 1 points: the first '60 18' says 60 + 18 = 78 = the lines after it. Counts that match,
    # but the blocks would start at the TE (Lednicer's start at the LE): it is Selig.
    p = mm_section("2412", 60.0, (60, 18))
    assert len(p) - 1 == 78
    name, points, fmt = parse_airfoil_dat("X\n" + whole(p[0]) + rows(p[1:]))
    assert fmt == "selig" and np.allclose(points, p, atol=1e-8)


def test_lednicer_in_mm_and_counts_that_could_be_a_point(tmp_path):
    # A Lednicer file in mm, moved so that its count line '40 40' lies among the coordinates'
    # range: matching counts and both blocks from the LE make it Lednicer.
    p = NacaSection("4415").contour(K, sharp_te=False) * 100.0 + [0.0, 38.0]
    upper, lower = p[:K][::-1], p[K - 1:]
    for sep in ("\n", ""):
        name, points, fmt = parse_airfoil_dat(f"N\n{K} {K}\n{sep}" + rows(upper) + sep + rows(lower))
        assert fmt == "lednicer" and np.allclose(points, p, atol=1e-8)
    path = tmp_path / "led.dat"
    path.write_text(f"N\n{K}. {K}.\n\n" + rows(upper) + "\n" + rows(lower))
    assert read_airfoil(path).chord == pytest.approx(100.0, rel=1e-3)


@pytest.mark.parametrize("text,match", [
    # Counts that do not match, off the contour: the Lednicer count error, as before.
    ("N\n3. 3.\n0.0 0.0\n0.5 0.06\n1.0 0.0\n0.0 0.0\n0.5 -0.06\n", r"line 2: .*3 upper and 3 lower.*5 coordinate"),
    ("N\n61 61\n" + "".join(f"{x:.4f} 0.0\n" for x in np.linspace(0, 1, 50)), r"61 upper and 61 lower.*not the first"),
    # Whole numbers that continue the contour, but a blank line splits it: Selig's block error.
    ("N\n150 20\n140 22\n100 30\n0 20\n\n100 10\n140 18\n150 19\n", r"line 6: blank line between coordinates"),
])
def test_files_that_are_neither(tmp_path, text, match):
    path = tmp_path / "bad.dat"
    path.write_text(text)
    with pytest.raises(meshloom.InputError, match=match):
        read_airfoil(path)
