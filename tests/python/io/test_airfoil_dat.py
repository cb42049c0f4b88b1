"""Airfoil coordinate files: Selig and Lednicer round trips, format detection, bad files."""
import numpy as np
import pytest

import meshloom
from meshloom.airfoil import NacaSection, naca
from meshloom.io import read_airfoil, write_airfoil

K = 40  # points per side


def farthest_from_te(points):
    return int(np.argmax(np.linalg.norm(points - 0.5 * (points[0] + points[-1]), axis=1)))


def rows(points):
    return "".join(f"{x:.15f} {y:.15f}\n" for x, y in points)


@pytest.fixture
def section():
    return NacaSection("4415").contour(K, sharp_te=False)  # Selig order, blunt TE


def test_selig_round_trip(tmp_path, section):
    path = tmp_path / "n4415.dat"
    path.write_text("NACA 4415 (blunt)\n" + rows(section) + "\n\n")
    a = read_airfoil(path)
    assert a.name == "NACA 4415 (blunt)"
    assert np.allclose(a.points, section, atol=1e-14)
    assert not a.sharp_te and not a.reversed and a.le_index == farthest_from_te(section)
    assert a.le_index in (K - 2, K - 1)  # camber moves the LE a little off the x = 0 station
    assert a.te_gap == pytest.approx(0.021 * 0.15, abs=1e-12)
    assert meshloom.io.read_airfoil(path).points.tolist() == a.points.tolist()


def test_lednicer_round_trip(tmp_path, section):
    upper, lower = section[:K][::-1], section[K - 1:]  # both LE -> TE, sharing the LE
    path = tmp_path / "n4415.dat"
    path.write_text(f"NACA 4415\n{K}.  {K}.\n\n" + rows(upper) + "\n" + rows(lower))
    a = read_airfoil(path)
    assert a.name == "NACA 4415"
    assert np.allclose(a.points, section, atol=1e-14)  # the shared LE appears once
    assert a.le_index == farthest_from_te(section)
    # Without blank lines, with Fortran exponents and commas.
    text = f"NACA 4415\n{K} {K}\n" + "".join(f"{x:.15E}, {y:.15E}\n".replace("E", "D") for x, y in upper) + rows(lower)
    path.write_text(text)
    assert np.allclose(read_airfoil(path).points, section, atol=1e-14)


def test_write_airfoil_round_trips_both_formats(tmp_path):
    a = naca("23012", n=121)
    for fmt in ("selig", "lednicer"):
        path = tmp_path / f"{fmt}.dat"
        write_airfoil(path, a, file_format=fmt)
        b = read_airfoil(path)
        assert np.allclose(b.points, a.points, atol=1e-12) and b.sharp_te and b.le_index == a.le_index
        assert b.name == "NACA 23012"
    with pytest.raises(meshloom.InputError, match="format"):
        write_airfoil(tmp_path / "x.dat", a, file_format="xfoil")


def test_selig_without_name_and_clockwise(tmp_path, section):
    path = tmp_path / "mine.dat"
    path.write_text(rows(section[::-1]))
    a = read_airfoil(path)
    assert a.name == "mine"
    assert a.reversed and any("clockwise" in n for n in a.notes)
    assert np.allclose(a.points, section, atol=1e-14)


@pytest.mark.parametrize("text,match", [
    ("", "empty"),
    ("NACA 0012\n\n", "no coordinates"),
    ("NACA 0012\n1.0 0.0\n0.5 0.06\n0.0 0.0\nhello world\n0.5 -0.06\n1.0 0.0\n", r"line 5: .*text"),
    ("NACA 0012\n1.0 0.0\n0.5 0.06 7\n0.0 0.0\n0.5 -0.06\n1.0 0.0\n", r"line 3: .*3 values"),
    ("NACA 0012\n1.0 0.0\n0.5 abc\n0.0 0.0\n0.5 -0.06\n1.0 0.0\n", r"line 3"),
    ("NACA 0012\n1.0 0.0\n0.5 nan\n0.0 0.0\n0.5 -0.06\n1.0 0.0\n", r"line 3: .*finite"),
    ("NACA 0012\n61.\n0.0 0.0\n", r"line 2: .*counts"),
    ("NACA 0012\n3. 3.\n0.0 0.0\n0.5 0.06\n1.0 0.0\n0.0 0.0\n0.5 -0.06\n", r"line 2: .*3 upper and 3 lower.*5"),
    # Lednicer blocks without the count line, with and without the blank line between them.
    ("NACA 0012\n0.0 0.0\n0.5 0.06\n1.0 0.0\n\n0.0 0.0\n0.5 -0.06\n1.0 0.0\n", r"line 5: .*Lednicer"),
    ("NACA 0012\n0.0 0.0\n0.5 0.06\n1.0 0.0\n0.1 -0.03\n0.5 -0.06\n0.9 -0.01\n", "leading edge.*Lednicer"),
    # Contour problems are reported with the file name.
    ("X\n1.0 0.0\n0.75 0.1\n0.5 -0.1\n0.25 -0.1\n0.0 0.0\n0.25 0.1\n0.5 0.1\n0.75 -0.1\n1.0 0.0\n",
     r"bad\.dat: .*intersects itself"),
    ("X\n1.0 0.0\n0.5 0.06\n0.5 0.06\n0.0 0.0\n0.5 -0.06\n1.0 0.0\n", "points 1 and 2 coincide"),
])
def test_bad_files(tmp_path, text, match):
    path = tmp_path / "bad.dat"
    path.write_text(text)
    with pytest.raises(meshloom.InputError, match=match):
        read_airfoil(path)


def test_binary_and_missing_files(tmp_path):
    path = tmp_path / "grid.x"
    path.write_bytes(b"\x01\x00\x00\x00\x10\x00\x00\x00" * 8)
    with pytest.raises(meshloom.InputError, match="not a text file"):
        read_airfoil(path)
    with pytest.raises(meshloom.InputError, match="not found"):
        read_airfoil(tmp_path / "nothing.dat")


def test_parse_airfoil_dat_tells_the_format(section):
    from meshloom.io.airfoil_dat import parse_airfoil_dat

    name, points, fmt = parse_airfoil_dat("A\n" + rows(section))
    assert (name, fmt) == ("A", "selig") and np.allclose(points, section, atol=1e-14)
    upper, lower = section[:K][::-1], section[K - 1:]
    name, points, fmt = parse_airfoil_dat(f"B\n{K}. {K}.\n" + rows(upper) + "\n" + rows(lower))
    assert (name, fmt) == ("B", "lednicer") and np.allclose(points, section, atol=1e-14)
