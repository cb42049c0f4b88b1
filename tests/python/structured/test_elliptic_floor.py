"""The elliptic residual's round-off floor: eps |r| / smaller local spacing (elliptic.residual_floor),
in the airfoil and cascade reports, and a note naming a tolerance that can be met when a solve
stalls at it (it used to advise more iterations, which do not help)."""
import re

import numpy as np
import pytest

from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.cascade import cascade_grid
from meshloom.structured.elliptic import floor_note, residual_floor

EPS = np.finfo(float).eps


def test_residual_floor_of_a_cartesian_grid_far_from_the_origin():
    # Spacings 1e-3 along x and 1e-6 along y, the farthest interior point at (100 + 0.008, 1e-6 * 8).
    x = 100.0 + 1e-3 * np.arange(10)
    y = 1e-6 * np.arange(10)
    p = np.stack(np.meshgrid(x, y, indexing="ij"), axis=-1)
    far = np.hypot(100.0 + 8e-3, 8e-6)
    assert residual_floor(p) == pytest.approx(EPS * far / 1e-6, rel=1e-9)
    assert residual_floor(p - [100.0, 0.0]) == pytest.approx(EPS * np.hypot(8e-3, 8e-6) / 1e-6, rel=1e-9)
    assert residual_floor(p[:2]) == 0.0  # no interior point


def test_floor_note_only_for_an_unconverged_solve_near_its_floor():
    near = {"converged": False, "residual": 3.4e-8, "residual_floor": 3.0e-8}
    note = floor_note(near, 1e-8)
    assert "tolerance 1e-08 is below the round-off floor" in note and "a tolerance of 2e-07 can be met" in note
    assert floor_note(dict(near, converged=True), 1e-8) is None
    assert floor_note(dict(near, residual=1e-6), 1e-8) is None  # far above: too few iterations, not the floor
    assert floor_note(dict(near, residual_floor=0.0), 1e-8) is None


@pytest.fixture(scope="module")
def stalled():
    # NACA 0012 O 176 x 70 at a first cell of 1e-9: its floor is ~1.9e-7, above the tolerance 1e-8.
    return airfoil_grid(naca("0012"), "O", 176, 70, first_cell=1e-9, method="elliptic", max_iterations=40)


def test_a_solve_below_its_floor_stalls_there_and_says_so(stalled):
    r = stalled.report()
    floor = r["elliptic_residual_floor"]
    assert not r["converged"] and r["elliptic_iterations"] == 40
    # The floor is eps |r| / spacing at the wall (|r| ~ 1 chord), not eps * farfield / first cell.
    assert 0.5 * EPS / 1e-9 < floor < 2 * EPS / 1e-9
    assert floor < r["elliptic_residual"] < 5 * floor  # stalled at the floor
    notes = [n for n in r["notes"] if "round-off floor" in n]
    assert len(notes) == 1 and "tolerance 1e-08" in notes[0]
    met = float(re.search(r"a tolerance of (\S+) can be met", notes[0]).group(1))
    assert met >= 4 * floor
    again = airfoil_grid(naca("0012"), "O", 176, 70, first_cell=1e-9, method="elliptic", max_iterations=40,
                         tolerance=met).report()
    assert again["converged"] and again["elliptic_residual"] <= met
    assert not any("round-off floor" in n for n in again["notes"])


def test_too_few_iterations_far_above_the_floor_gets_no_floor_note():
    r = airfoil_grid(naca("0012"), "C", 176, 60, first_cell=1e-5, method="elliptic", max_iterations=2).report()
    assert not r["converged"] and r["elliptic_residual"] > 100 * r["elliptic_residual_floor"]
    assert not any("round-off floor" in n for n in r["notes"])
    assert r["elliptic_residual_floor"] == pytest.approx(EPS * 16 / 1e-5, rel=0.3)  # the wake to ~16 chords


def test_h_grid_and_cascade_reports_carry_the_floor():
    h = airfoil_grid(naca("0012"), "H", 120, 30, first_cell=1e-4, method="elliptic").report()
    assert h["elliptic_residual_floor"] > 0 and h["converged"]
    assert airfoil_grid(naca("0012"), "C", 120, 30, first_cell=1e-4).report()["elliptic_residual_floor"] is None
    c = cascade_grid("0012", 1.0, stagger=30, first_cell=1e-4, method="elliptic", ni=81, nj=25)
    r = c.report()
    assert 0 < r["elliptic_residual_floor"] < 1e-9 and r["converged"]
    assert cascade_grid("0012", 1.0, stagger=30, first_cell=1e-4, ni=81, nj=25).report()["elliptic_residual_floor"] is None
