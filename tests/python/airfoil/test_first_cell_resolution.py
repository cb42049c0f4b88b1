"""A first cell below what double precision resolves at the grid's size is an InputError up front,
naming the first cell, the grid's extent and the smallest first cell (airfoil_grid, cascade_grid)."""
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.airfoil.wall_spacing import FIRST_CELL_RESOLUTION
from meshloom.cascade import cascade_grid


@pytest.fixture(scope="module")
def foil():
    return naca("0012")


@pytest.mark.parametrize("topology", ["C", "O", "H"])
@pytest.mark.parametrize("first_cell", [1e-20, 1e-17])
def test_airfoil_first_cell_below_double_precision(foil, topology, first_cell):
    # Before: 1e-20 gave a MeshingError advising more smoothing, 1e-17 a C-grid 35 % off with a note,
    # the H-grid an InputError from tanh_one_sided that named no first cell.
    with pytest.raises(meshloom.InputError, match=rf"first cell {first_cell:g} chords is below what double "
                       r"precision resolves.*\(16 chords\).*at least 1e-11 of that extent, 1\.6e-10 chords"):
        airfoil_grid(foil, topology, 120, 40, first_cell=first_cell)


def test_airfoil_bound_follows_the_farfield(foil):
    # 3e-10 chords is resolved in a grid to 15 chords (bound 1.6e-10), not in one to 50 (5.1e-10).
    with pytest.raises(meshloom.InputError, match=r"\(51 chords\).*5\.1e-10 chords"):
        airfoil_grid(foil, "C", 120, 40, first_cell=3e-10, farfield=50)
    r = airfoil_grid(foil, "C", 200, 60, first_cell=3e-10).report()
    assert r["folded_cells"] == 0
    assert r["first_cell_min"] == pytest.approx(3e-10, rel=1e-3) and r["first_cell_max"] == pytest.approx(3e-10, rel=1e-3)


def test_airfoil_bound_is_in_chords_of_the_section(foil, tmp_path):
    # A section in mm (chord 150): the bound is the same in chords, the coordinates scale with it.
    big = meshloom.airfoil.airfoil_from_points(foil.points * 150.0, "mm")
    with pytest.raises(meshloom.InputError, match=r"1\.6e-10 chords"):
        airfoil_grid(big, "O", 120, 40, first_cell=1e-10)
    assert airfoil_grid(big, "O", 160, 60, first_cell=2e-10).report()["folded_cells"] == 0


@pytest.mark.parametrize("topology", ["H", "O", "C"])
def test_cascade_first_cell_below_double_precision(topology):
    # Before: the H passage at 1e-20 gave tanh_two_sided's InputError, which named no first cell.
    # upstream 1 + downstream 1.5 + chord 1 + pitch 1 = 4.5 chords.
    with pytest.raises(meshloom.InputError, match=r"first cell 1e-20 chords is below what double precision "
                       r"resolves.*\(4\.5 chords\).*4\.5e-11 chords"):
        cascade_grid("0012", 1.0, stagger=30, topology=topology, first_cell=1e-20)
    with pytest.raises(meshloom.InputError, match=r"\(9 chords\).*9e-11 chords"):
        cascade_grid("0012", 2.5, stagger=30, topology=topology, first_cell=5e-11, upstream=2.0, downstream=3.5)


def test_cascade_just_above_the_bound_builds_within_one_percent():
    r = cascade_grid("0012", 1.0, stagger=30, topology="O", first_cell=1e-10).report()
    assert r["folded_cells"] == 0
    assert r["first_cell_min"] == pytest.approx(1e-10, rel=0.01) and r["first_cell_max"] == pytest.approx(1e-10, rel=0.01)
    assert FIRST_CELL_RESOLUTION * 4.5 < 1e-10
