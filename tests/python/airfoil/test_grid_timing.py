"""Airfoil and cascade grid seconds cover the grid's work, not imports (issue 3, hyperbolic <= 0.1 s):
no import inside the timed region, and the farfield distances without scipy.spatial."""
import subprocess
import sys

import numpy as np
import pytest

from meshloom.airfoil.farfield_reach import nearest_distances


def test_nearest_distances_is_exact_against_a_kd_tree():
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(3)
    points, queries = rng.normal(size=(3001, 2)), 5 * rng.normal(size=(2500, 2))
    # 2500 queries x 3001 points: more than one chunk of 4M pairs.
    assert np.array_equal(nearest_distances(points, queries), cKDTree(points).query(queries)[0])
    assert nearest_distances(points, points[:7]).tolist() == [0.0] * 7


@pytest.mark.parametrize("call", [
    "airfoil_grid(naca('0012'), 'C', 120, 40, first_cell=1e-4, progress=True)",
    "airfoil_grid(naca('0012'), 'H', 120, 30, first_cell=1e-3, progress=True)",
    "cascade_grid('0012', 1.0, stagger=30, topology='O', progress=True)",
])
def test_a_fresh_process_grid_imports_nothing_while_timed(call):
    # In a fresh process the timed region used to import scipy.spatial (0.34 s) and tqdm (30-95 ms)
    # for a 17 ms grid. Every module the call needs is loaded before its clock starts: after the
    # call, scipy.spatial is still not loaded and the modules loaded during the call are only the
    # ones prepared before the clock (tqdm's).
    code = f"""
import sys, time
import importlib
from meshloom.airfoil import airfoil_grid, naca
from meshloom.cascade import cascade_grid
import meshloom.progress as progress
seen = []
real = progress.prepare
def prepare(p):
    real(p)
    seen.append(set(sys.modules))
progress.prepare = prepare
# the modules, by import_module: the packages' names airfoil_grid and cascade_grid are the functions
ag = importlib.import_module('meshloom.airfoil.airfoil_grid')
cg = importlib.import_module('meshloom.cascade.cascade_grid')
ag.prepare_progress = cg.prepare_progress = prepare
{call}
assert 'scipy.spatial' not in sys.modules
late = set(sys.modules) - seen[-1]
print(sorted(late))
assert not late, late
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]
