"""Shared helpers: independent numpy checks of grid geometry, so tests do not grade meshloom
with meshloom."""
import shutil
import subprocess

import numpy as np
import pytest
from hypothesis import settings

# Same input, same output: property tests draw the same examples on every run (and in CI).
settings.register_profile("meshloom", derandomize=True, deadline=None)
settings.load_profile("meshloom")


def signed_cell_areas(points: np.ndarray) -> np.ndarray:
    """Signed area of each planar cell from its diagonals (positive = counter-clockwise)."""
    p = np.asarray(points)[..., :2]
    d1 = p[1:, 1:] - p[:-1, :-1]
    d2 = p[:-1, 1:] - p[1:, :-1]
    return 0.5 * (d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0])


def hex_center_jacobians(points: np.ndarray) -> np.ndarray:
    """Determinant of the trilinear map's Jacobian at each hexahedral cell centre."""
    p = np.asarray(points)
    c = lambda a, b, c_: p[a:p.shape[0] - 1 + a, b:p.shape[1] - 1 + b, c_:p.shape[2] - 1 + c_]  # noqa: E731
    corners = {(a, b, k): c(a, b, k) for a in (0, 1) for b in (0, 1) for k in (0, 1)}
    dx = sum(corners[(1, b, k)] - corners[(0, b, k)] for b in (0, 1) for k in (0, 1)) / 4
    dy = sum(corners[(a, 1, k)] - corners[(a, 0, k)] for a in (0, 1) for k in (0, 1)) / 4
    dz = sum(corners[(a, b, 1)] - corners[(a, b, 0)] for a in (0, 1) for b in (0, 1)) / 4
    return np.einsum("...i,...i->...", np.cross(dx, dy), dz)


def hex_corner_jacobians(points: np.ndarray) -> np.ndarray:
    """det[E_i, E_j, E_k] at the 8 corners of every hexahedron, the edges along increasing index,
    shape (ni-1, nj-1, nk-1, 8); all positive for an unfolded right-handed grid."""
    p = np.asarray(points)
    at = lambda x, y, z: p[x:p.shape[0] - 1 + x, y:p.shape[1] - 1 + y, z:p.shape[2] - 1 + z]  # noqa: E731
    out = []
    for a in (0, 1):
        for b in (0, 1):
            for c in (0, 1):
                ei, ej, ek = at(1, b, c) - at(0, b, c), at(a, 1, c) - at(a, 0, c), at(a, b, 1) - at(a, b, 0)
                out.append(np.einsum("...i,...i->...", np.cross(ei, ej), ek))
    return np.stack(out, axis=-1)


@pytest.fixture(scope="session")  # a pure function: hypothesis tests may share it across examples
def corner_jacobians():
    return hex_corner_jacobians


@pytest.fixture
def cell_areas():
    return signed_cell_areas


@pytest.fixture
def hex_jacobians():
    return hex_center_jacobians


def cgnscheck_verdict(path) -> str:
    """cgnscheck's verdict on a CGNS file: no errors, no warnings (skips where it is not installed)."""
    exe = shutil.which("cgnscheck")
    if exe is None:
        pytest.skip("cgnscheck (Debian package cgns-convert, installed by scripts/install-system-deps.sh) is missing")
    run = subprocess.run([exe, str(path)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "ERROR" not in run.stdout.upper() and "WARNING" not in run.stdout.upper(), run.stdout
    assert "checking complete" in run.stdout, run.stdout
    return run.stdout


@pytest.fixture
def cgnscheck():
    return cgnscheck_verdict


def corner_cross_products(p):
    """z-component of the edge cross product at each of the four corners of every cell: all of them
    positive means no cell is folded or inverted (a stricter check than the diagonal area)."""
    a, b, c, d = p[:-1, :-1], p[1:, :-1], p[1:, 1:], p[:-1, 1:]  # counter-clockwise in (i, j)
    cross = lambda u, v: u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]  # noqa: E731
    return np.stack([cross(b - a, d - a), cross(c - b, a - b), cross(d - c, b - c), cross(a - d, c - d)])
