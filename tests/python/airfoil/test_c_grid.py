"""The C-grid around a blunt trailing edge (airfoil/c_grid.py): the C block and the base block,
the base resolved like the wall (airfoil/base_block.py)."""

import numpy as np
import pytest

from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid

from conftest import corner_cross_products


@pytest.mark.parametrize("method", ["hyperbolic", "elliptic", "layers"])
def test_blunt_c_grid_has_a_base_block(method):
    foil = naca("0012", sharp_te=False)
    r = airfoil_grid(foil, "C", ni=201, nj=50, first_cell=1e-4, farfield=10, method=method)
    multi = r.multiblock()
    c, base = (b.points for b in multi.blocks)
    n_wake = base.shape[0]
    for p in (c, base):
        assert corner_cross_products(p).min() > 0
    # The base block fills the wake between the two trailing-edge points: its imin line is the
    # base, its jmin / jmax lines are the C block's lower and upper wake lines point for point.
    assert np.array_equal(base[0, 0], foil.points[-1]) and np.array_equal(base[0, -1], foil.points[0])
    assert np.array_equal(base[:, 0], c[:n_wake, 0][::-1])
    assert np.array_equal(base[:, -1], c[-n_wake:, 0])
    assert base[0, -1, 1] - base[0, 0, 1] == pytest.approx(foil.te_gap, rel=1e-9)
    multi.check(1e-15)
    rep = r.report()
    assert rep["folded_cells"] == 0
    assert abs(rep["first_cell_min"] / 1e-4 - 1) < 0.02 and abs(rep["first_cell_max"] / 1e-4 - 1) < 0.02
    # The base is a wall: the wake lines leave it with the first cell, as the surface meets it.
    assert rep["base_first_cell"] == pytest.approx(1e-4, rel=0.01)
    assert np.linalg.norm(c[n_wake, 0] - c[n_wake - 1, 0]) == pytest.approx(1e-4, rel=0.01)


def sizes_off(block, j, step):
    """Per edge of the i-line j: the normal size (area / edge length) of the cell toward j + step."""
    a, b, c, d = block[:-1, j], block[1:, j], block[1:, j + step], block[:-1, j + step]
    u, v = c - a, d - b
    return 0.5 * np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]) / np.linalg.norm(b - a, axis=1)


@pytest.mark.parametrize("code,first", [("0012", 1e-5), ("2412", 1e-4)])
@pytest.mark.parametrize("method", ["hyperbolic", "elliptic", "layers"])
def test_blunt_c_grid_base_is_resolved_like_the_wall(code, first, method):
    foil = naca(code, sharp_te=False)
    r = airfoil_grid(foil, "C", ni=176, nj=50, first_cell=first, method=method)
    multi = r.multiblock()
    c, base = (b.points for b in multi.blocks)
    n_wake, m = base.shape[:2]
    assert c.shape[:2] == (176, 50)  # ni stays the C block's
    across = np.linalg.norm(np.diff(base[0], axis=0), axis=1)
    # Clustered from both corners with the first cell (to the geometric ratio's bisection, ~1e-4),
    # growing by at most 1.2 toward the middle.
    assert across[0] == pytest.approx(first, rel=1e-3) and across[-1] == pytest.approx(first, rel=1e-3)
    growth = across[1:] / across[:-1]
    half = (m - 1) // 2
    assert growth[:half].max() <= 1.2 + 1e-3 and (1 / growth[half:]).max() <= 1.2 + 1e-3
    assert across.sum() == pytest.approx(foil.te_gap, rel=1e-12)
    rep = r.report()
    # Along the wake from the base; 2412's base leans by 3.8 degrees to the wake lines.
    assert rep["base_first_cell"] == pytest.approx(first, rel=0.01)
    # No size jump across the wake lines: the cells on either side are about equally thick.
    ratios = np.concatenate([sizes_off(c[:n_wake][::-1], 0, 1) / sizes_off(base, 0, 1),
                             sizes_off(c[-n_wake:], 0, 1) / sizes_off(base, -1, -1)])
    worst = np.maximum(ratios, 1 / ratios).max()
    assert worst < 1.2
    assert rep["base_interface_size_ratio"] == pytest.approx(worst, rel=1e-12)
    assert rep["folded_cells"] == 0
    assert np.array_equal(base[:, 0], c[:n_wake, 0][::-1]) and np.array_equal(base[:, -1], c[-n_wake:, 0])
    multi.check(1e-15)


def test_blunt_c_grid_with_a_coarse_te_spacing_says_so():
    r = airfoil_grid(naca("0012", sharp_te=False), "C", ni=176, nj=50, first_cell=1e-4, te_spacing=4e-4)
    assert any("jumps 4x" in n and "te_spacing" in n for n in r.notes)
    assert not any("jumps" in n for n in airfoil_grid(naca("0012", sharp_te=False), "C", ni=176, nj=50,
                                                       first_cell=1e-4).notes)


def test_blunt_c_grid_round_trips_through_cgns(tmp_path, cgnscheck):
    from meshloom.io import read_cgns, write_cgns, write_su2

    r = airfoil_grid(naca("0012", sharp_te=False), "C", ni=161, nj=40, first_cell=1e-4, farfield=10)
    write_cgns(tmp_path / "c.cgns", r.multiblock())
    back = read_cgns(tmp_path / "c.cgns")
    assert sorted(c.name for c in back.connections) == ["wake-lower", "wake-upper"]
    assert sum(p.kind == "wall" for p in back.boundaries) == 2  # the surface and the base
    back.check(1e-6)
    cgnscheck(tmp_path / "c.cgns")
    write_su2(tmp_path / "c.su2", r.multiblock())
    text = (tmp_path / "c.su2").read_text()
    assert text.count("MARKER_TAG= wall") == 1  # one marker, surface and base
    # The wake lines are shared: the base block adds its points off them only.
    c, base = (b.points for b in r.multiblock().blocks)
    npoin = int(text.split("NPOIN=")[1].split()[0])
    assert npoin == c.shape[0] * c.shape[1] + base.shape[0] * (base.shape[1] - 2)


@pytest.mark.parametrize("gap,first", [(0.0025, 1e-5), (0.0025, 1e-4), (0.013, 1e-3), (0.0025, 1e-3),
                                       (0.0025, 7e-4), (0.0025, 5e-3)])
def test_base_across_is_clustered_from_both_corners_with_the_fewest_points(gap, first):
    from meshloom.airfoil.base_block import BASE_GROWTH, base_across
    from meshloom.structured.stretching import geometric_ratio

    s = base_across(gap, first)
    assert s[0] == 0 and s[-1] == 1 and len(s) % 2 == 1
    ds = np.diff(s) * gap
    assert np.allclose(ds, ds[::-1], rtol=1e-12, atol=0)  # mirrored about the middle
    half = len(ds) // 2
    if np.allclose(ds, ds[0], rtol=1e-12):  # a base of about two first cells or less: uniform
        # The whole count of cells per half whose spacing is nearest first, as a ratio.
        off = lambda n: abs(np.log(gap / 2 / n / first))  # noqa: E731
        assert off(half) <= off(half + 1) and (half == 1 or off(half) <= off(half - 1))
        return
    assert ds[0] == pytest.approx(first, rel=1e-3)
    ratio = ds[1:half] / ds[:half - 1]
    assert ratio.max() <= BASE_GROWTH + 1e-3 and ratio.min() >= 1 - 1e-9
    # One cell fewer per half would grow faster than BASE_GROWTH.
    assert half == 1 or geometric_ratio(half, first, gap / 2) > BASE_GROWTH
