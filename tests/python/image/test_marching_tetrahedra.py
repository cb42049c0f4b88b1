import numpy as np
import pytest

import meshloom
from meshloom.image import marching_tetrahedra


def field(shape, spacing, origin, f):
    k, j, i = np.meshgrid(*(np.arange(n) for n in shape), indexing="ij")
    x, y, z = origin[0] + i * spacing[0], origin[1] + j * spacing[1], origin[2] + k * spacing[2]
    return f(x, y, z).astype(np.float32)


def test_sphere_surface_is_closed_oriented_and_close_to_the_truth():
    spacing, origin = (0.6, 0.5, 0.8), (-8.0, -8.0, -8.0)
    vol = field((21, 33, 27), spacing, origin, lambda x, y, z: 5.0 - np.sqrt(x**2 + y**2 + z**2))
    s = marching_tetrahedra(vol, 0.0, spacing=spacing, origin=origin)
    assert s.is_closed_manifold() and s.is_consistently_oriented()
    assert s.euler_characteristic() == 2
    assert s.volume() == pytest.approx(4 / 3 * np.pi * 125, rel=0.01)
    rms = np.sqrt(np.mean((np.linalg.norm(s.points, axis=1) - 5.0) ** 2))
    assert rms < 0.05 * min(spacing)


def test_direction_and_origin_place_the_surface_in_patient_space():
    # LPS-like frame: i runs along -x, j along -y.
    direction = np.diag([-1.0, -1.0, 1.0])
    mask = np.zeros((10, 12, 14), dtype=bool)
    mask[3:7, 4:8, 5:9] = True
    s = marching_tetrahedra(mask, 0.5, spacing=(1, 1, 2), origin=(100, 50, -20), direction=direction)
    assert s.is_closed_manifold() and s.volume() > 0
    lo, hi = s.points.min(axis=0), s.points.max(axis=0)
    # Voxel i in [5, 8] (plus half a voxel) maps to x = 100 - i.
    assert lo[0] == pytest.approx(100 - 8.5, abs=1e-3) and hi[0] == pytest.approx(100 - 4.5, abs=1e-3)
    assert lo[2] == pytest.approx(-20 + 2 * 2.5, abs=1e-3)


def test_torus_keeps_its_genus():
    vol = field((16, 40, 40), (0.5, 0.5, 0.5), (-10, -10, -4),
                lambda x, y, z: 2.0 - np.sqrt((np.sqrt(x**2 + y**2) - 6) ** 2 + z**2))
    s = marching_tetrahedra(vol, 0.0, spacing=(0.5, 0.5, 0.5), origin=(-10, -10, -4))
    assert s.euler_characteristic() == 0


@pytest.mark.parametrize("bad,match", [
    (np.zeros((3, 3)), "3-D"),
    (np.zeros((3, 3, 3), dtype=complex), "numbers"),
    (np.full((3, 3, 3), np.nan, dtype=np.float32), "non-finite"),
])
def test_bad_volumes(bad, match):
    with pytest.raises(meshloom.InputError, match=match):
        marching_tetrahedra(bad, 0.5)
    with pytest.raises(meshloom.InputError, match="spacing"):
        marching_tetrahedra(np.zeros((3, 3, 3)), 0.5, spacing=(1, 0, 1))


@pytest.mark.parametrize("kind,chi", [("tube", 2), ("torus", 0)])
def test_phantom_surfaces_match_the_exact_geometry(kind, chi):
    from meshloom.examples.phantoms import make_phantom

    phantom = make_phantom(kind, shape=(72, 72, 48), spacing=(0.4, 0.4, 0.5), noise=0.0, blur=0.0, clutter=0.0, seed=1)
    s = marching_tetrahedra(phantom.volume, 0.5)  # the half-coverage level of the partial-volume image
    assert s.is_closed_manifold() and s.is_consistently_oriented() and s.volume() > 0
    assert s.euler_characteristic() == chi
    rms = np.sqrt(np.mean(phantom.truth.signed_distance(s.points) ** 2))
    assert rms < 0.15 * 0.4  # the bound: 0.15 voxel
