import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meshloom
from meshloom.examples import hyperbolic as hx
from meshloom.structured import StructuredGrid, grid_quality, hyperbolic_3d, layer_distances


def wall_angle_deg(p):
    """Angle between the first grid-line step and the surface normal from centred differences
    (interior surface points only)."""
    s = p[:, :, 0]
    n = np.cross(s[2:, 1:-1] - s[:-2, 1:-1], s[1:-1, 2:] - s[1:-1, :-2])
    step = p[1:-1, 1:-1, 1] - s[1:-1, 1:-1]
    cos = np.einsum("...i,...i->...", n, step) / np.linalg.norm(n, axis=-1) / np.linalg.norm(step, axis=-1)
    return np.degrees(np.arccos(np.clip(cos, -1, 1)))


def test_sphere_band_stays_spherical_with_growing_shell_volumes(hex_jacobians, corner_jacobians):
    d = layer_distances(33, 1e-3, 1.0)
    g = hyperbolic_3d(hx.sphere_band_surface(64, 25), d, periodic=(True, False))
    p = g.points
    assert isinstance(g, StructuredGrid) and p.shape == (65, 25, 33, 3)
    assert np.array_equal(p[-1], p[0])  # the periodic seam is closed point for point
    assert corner_jacobians(p).min() > 0 and hex_jacobians(p).min() > 0
    r = np.linalg.norm(p, axis=-1)
    mean = r.mean(axis=(0, 1))
    assert np.allclose(mean[1:] - 1.0, d, rtol=0.02)  # each layer at its distance
    assert np.all(np.ptp(r, axis=(0, 1))[1:] < 0.03 * d)  # and spherical
    # Cell volumes follow the shells: V_k / V_0 = ((1 + d_k+1)^3 - (1 + d_k)^3) / ((1 + d_1)^3 - 1).
    vol = hex_jacobians(p)[:, 12].mean(axis=0)  # equatorial cells, by longitude symmetry
    rk = 1.0 + np.concatenate([[0.0], d])
    shell = rk[1:] ** 3 - rk[:-1] ** 3
    assert np.allclose(vol / vol[0], shell / shell[0], rtol=0.05)
    # First layer: the requested height, along the sphere's normal.
    first = np.linalg.norm(p[:, :, 1] - p[:, :, 0], axis=-1)
    assert np.allclose(first, 1e-3, rtol=1e-6)
    radial = np.einsum("...i,...i->...", p[:, :, 1] - p[:, :, 0], p[:, :, 0]) / first
    assert np.degrees(np.arccos(np.clip(radial.min(), -1, 1))) < 1.0


def test_cube_sphere_face_with_free_edges(corner_jacobians):
    d = layer_distances(25, 1e-3, 0.5)
    g = hx.cube_sphere_face(21, 25, 1e-3, 0.5)
    p = g.points
    assert p.shape == (21, 21, 25, 3)
    assert corner_jacobians(p).min() > 0
    r = np.linalg.norm(p, axis=-1)
    assert np.all(np.ptp(r, axis=(0, 1))[1:] < 0.05 * d)
    assert wall_angle_deg(p).max() < 0.01


def test_wing_root_stays_on_the_symmetry_plane(corner_jacobians):
    g = hx.wing(n=81, nj=11, nk=25, first_cell=1e-4, distance=0.5)
    p = g.points
    assert p.shape == (len(hx.wing_surface(81, 11)) + 1, 11, 25, 3)
    assert np.array_equal(p[-1], p[0])
    assert np.all(p[:, 0, :, 2] == 0.0)  # the root marches in z = 0
    assert corner_jacobians(p).min() > 0
    assert wall_angle_deg(p).max() < 0.01
    step = np.linalg.norm(p[:, :, 1] - p[:, :, 0], axis=-1)
    assert np.allclose(step, 1e-4, rtol=1e-3)


@settings(max_examples=12)
@given(a=st.floats(-0.08, 0.08), b=st.floats(-0.08, 0.08), k=st.integers(1, 3))
def test_bumpy_plate_between_symmetry_planes(a, b, k, corner_jacobians):
    x, y = np.meshgrid(np.linspace(0, 1, 17), np.linspace(0, 1, 13), indexing="ij")
    # Bumps with zero slope across the edges, so that the surface meets the planes at right angles.
    z = a * np.cos(k * np.pi * x) + b * np.cos(np.pi * x) * np.cos(2 * np.pi * y)
    d = layer_distances(20, 1e-3, 0.5)
    p = hyperbolic_3d(np.stack([x, y, z], axis=-1), d,
                      edges=("constant-x", "constant-x", "constant-y", "constant-y")).points
    assert corner_jacobians(p).min() > 0
    assert np.all(p[0, :, :, 0] == 0) and np.all(p[-1, :, :, 0] == 1)
    assert np.all(p[:, 0, :, 1] == 0) and np.all(p[:, -1, :, 1] == 1)
    assert wall_angle_deg(p).max() < 0.01


def torus(n_u=64, n_v=32, R=3.0, r=1.0):
    """i around the z axis, j around the tube (both periodic, not repeated); r_i x r_j points out
    of the tube."""
    u, v = np.meshgrid(2 * np.pi * np.arange(n_u) / n_u, 2 * np.pi * np.arange(n_v) / n_v, indexing="ij")
    return np.stack([(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)], axis=-1)


def test_torus_periodic_in_both_directions(corner_jacobians):
    d = layer_distances(30, 1e-3, 0.5)
    p = hyperbolic_3d(torus(), d, periodic=(True, True)).points
    assert p.shape == (65, 33, 30, 3)
    assert np.array_equal(p[-1], p[0]) and np.array_equal(p[:, -1], p[:, 0])
    assert corner_jacobians(p).min() > 0
    assert wall_angle_deg(p).max() < 0.01
    # Every layer is a torus of the same centre circle and tube radius 1 + d.
    tube = np.hypot(np.hypot(p[..., 0], p[..., 1]) - 3.0, p[..., 2])
    assert np.allclose(tube.mean(axis=(0, 1))[1:] - 1.0, d, rtol=0.02)
    assert np.all(np.ptp(tube, axis=(0, 1))[1:] < 0.03 * d)


def test_smoothing_keeps_a_concave_valley_from_folding(corner_jacobians):
    x, y = np.meshgrid(np.linspace(-1, 1, 41), np.linspace(0, 1, 11), indexing="ij")
    valley = np.stack([x, y, 0.5 * np.abs(x)], axis=-1)  # a 53-degree concave crease along y
    d = layer_distances(60, 1e-3, 1.5)
    edges = ("free", "free", "constant-y", "constant-y")
    with pytest.raises(meshloom.MeshingError, match="folds at layer"):
        hyperbolic_3d(valley, d, edges=edges, dissipation=0, volume_smoothing=0)
    p = hyperbolic_3d(valley, d, edges=edges).points
    assert corner_jacobians(p).min() > 0
    # The crease's grid line rises straight up, past the requested distance (lines spread there).
    assert np.allclose(p[20, :, :, 0], 0.0, atol=1e-12) and p[20, 5, -1, 2] > 1.5


def test_whole_sphere_marches_through_its_poles(hex_jacobians):
    d = layer_distances(41, 1e-3, 2.0)
    g = hx.sphere(64, 33, 41, 1e-3, 2.0)
    p = g.points
    assert p.shape == (65, 33, 41, 3) and hex_jacobians(p).min() > 0 and grid_quality(g).folded == 0
    # Each pole stays one point, on the axis, at exactly each layer distance.
    for j, sign in ((0, -1.0), (-1, 1.0)):
        assert np.abs(p[:, j] - p[:1, j]).max() == 0.0
        assert np.abs(p[0, j, :, :2]).max() < 1e-12
        assert np.allclose(sign * p[0, j, 1:, 2], 1.0 + d, rtol=1e-12)
    # Every point within 1.5 % of its layer's distance (the latitude band's own tolerance is 2 %),
    # the rings next to the poles included: averaging volumes into the pole drove them 16 % ahead.
    r = np.linalg.norm(p, axis=-1)
    assert np.abs(r[:, :, 1:] - 1.0 - d).max() < 0.015 * d.max()
    assert (np.abs(r[:, :, 1:] - 1.0 - d) / d).max() < 0.015
    # The first layer leaves the sphere along its normal, at the ring next to each pole too.
    step = p[:, :, 1] - p[:, :, 0]
    angle = np.arctan2(np.linalg.norm(np.cross(step, p[:, :, 0]), axis=-1), np.einsum("...i,...i->...", step, p[:, :, 0]))
    assert np.degrees(angle).max() < 1e-8


def test_ogive_body_marches_from_its_sharp_nose_tip(hex_jacobians):
    """A projectile-like body: the nose tip is a sharp pole (the ogive meets the axis at 19 deg)."""
    g = hx.ogive_body(48, 81, 41, 1e-4, 5.0)
    p = g.points
    d = layer_distances(41, 1e-4, 5.0)
    assert hex_jacobians(p).min() > 0
    for j in (0, -1):  # the poles stay one point on the axis, the layer distances apart along it
        assert np.abs(p[:, j] - p[:1, j]).max() == 0.0 and np.abs(p[0, j, :, 1:]).max() < 1e-8
    # The first cell exactly ahead of the tip and behind the base; further out the poles follow
    # their layers (the tip lags up to 6 %, its ring fanning out sideways around it; the base up to 3 %).
    assert -p[0, 0, 1, 0] == pytest.approx(d[0], rel=1e-12)
    assert p[0, -1, 1, 0] - 10.5 == pytest.approx(d[0], rel=1e-12)
    assert np.allclose(-p[0, 0, 1:, 0], d, rtol=0.08) and np.allclose(p[0, -1, 1:, 0] - 10.5, d, rtol=0.04)
    # The outer layer meets the axis ahead of the tip nearly square: its ring sits 0.31 of its
    # radius behind the pole (1.3 with the pole marched straight, a spike of 39 degrees off the axis).
    ring, pole = p[0, 1, -1], p[0, 0, -1]
    assert ring[0] - pole[0] < 0.4 * np.hypot(ring[1], ring[2])
    # Off the cylinder (x = 5) the layers are coaxial circles at radius 0.5 + d.
    mid = np.argmin(np.abs(p[0, :, 0, 0] - 5.0))
    radius = np.hypot(p[:-1, mid, 1:, 1], p[:-1, mid, 1:, 2])
    assert np.allclose(radius, 0.5 + d, rtol=0.02) and np.ptp(radius, axis=0).max() < 1e-9


@pytest.mark.parametrize("n_lat", [5, 6, 7])
def test_a_pole_beside_coarse_rings_does_not_run_ahead_of_its_layer(n_lat):
    # The paraboloid through two rings far off the axis overshot it: 5 times the layer distance
    # on a 5-point meridian, with no fold to tell.
    d = layer_distances(21, 1e-3, 1.0)
    p = hyperbolic_3d(hx.sphere_surface(16, n_lat), d, periodic=(True, False)).points
    assert np.allclose(-p[0, 0, 1:, 2], 1.0 + d, rtol=1e-12) and np.allclose(p[0, -1, 1:, 2], 1.0 + d, rtol=1e-12)


def test_poles_on_i_edges_march_as_on_j_edges():
    d = layer_distances(21, 1e-3, 1.0)
    s = hx.sphere_surface(32, 17)
    along_j = hyperbolic_3d(s, d, periodic=(True, False)).points
    # The same sphere with i and j swapped (j around, i along the meridian; the normal flipped back
    # by reversing the meridian so that r_i x r_j still points out).
    along_i = hyperbolic_3d(s.transpose(1, 0, 2)[::-1], d, periodic=(False, True)).points
    assert np.abs(along_i[-1, :, 1:, 2] - along_i[-1, :1, 1:, 2]).max() == 0.0  # the pole stays one point
    assert np.allclose(along_i[-1, 0, 1:, 2], -1.0 - d, rtol=1e-12)  # the south pole, at i_max now
    r_i, r_j = np.linalg.norm(along_i, axis=-1), np.linalg.norm(along_j, axis=-1)
    assert np.abs(np.sort(r_i[:, :-1].ravel()) - np.sort(r_j[:-1].ravel())).max() < 0.03


def test_a_pole_needs_two_rings_beside_it():
    with pytest.raises(meshloom.InputError, match="a pole needs two rings of points beside it: 4 points in j"):
        hyperbolic_3d(hx.sphere_surface(16, 4), layer_distances(5, 1e-3, 0.05), periodic=(True, False))


def test_a_pole_found_by_itself_and_a_named_one_share_one_tolerance():
    d = layer_distances(11, 1e-3, 0.2)
    s = hx.sphere_surface(16, 9)
    s[:, 0, 0] += 1e-11 * np.arange(16)  # round-off scatter of the south pole
    found = hyperbolic_3d(s, d, periodic=(True, False)).points
    named = hyperbolic_3d(s, d, periodic=(True, False), edges={"j_min": "pole", "j_max": "pole"}).points
    assert np.array_equal(found, named)


def test_a_collapsed_edge_across_a_periodic_direction_is_a_pole():
    d = layer_distances(21, 1e-3, 1.0)
    s = hx.sphere_surface(32, 17)
    auto = hyperbolic_3d(s, d, periodic=(True, False)).points
    explicit = hyperbolic_3d(s, d, periodic=(True, False), edges={"j_min": "pole", "j_max": "pole"}).points
    assert np.array_equal(auto, explicit)


@settings(max_examples=8, deadline=None)
@given(st.floats(0.3, 3.0), st.floats(0.3, 3.0), st.floats(0.3, 3.0))
def test_ellipsoid_poles_march_unfolded_on_the_axis(a, b, c):
    """An ellipsoid's poles on the z axis: by the surface's mirror symmetries they stay on it."""
    s = hx.sphere_surface(48, 25) * np.array([a, b, c])
    g = hyperbolic_3d(s, layer_distances(31, 1e-3, 2.0), periodic=(True, False))
    assert grid_quality(g).folded == 0
    assert np.abs(g.points[0, [0, -1], :, :2]).max() < 1e-9 * max(a, b, c)


def test_progress_and_ctrl_c():
    seen = []
    s = hx.sphere_band_surface(16, 9)
    hyperbolic_3d(s, layer_distances(10, 1e-3, 0.2), periodic=(True, False), progress=lambda f, st_: seen.append(f))
    assert seen and seen[-1] == 1.0 and seen == sorted(seen)

    def stop(fraction, stage):
        if fraction > 0.3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        hyperbolic_3d(s, layer_distances(30, 1e-3, 0.5), periodic=(True, False), progress=stop)


def test_folds_are_meshing_errors():
    inward = hx.sphere_band_surface(24, 9, 40.0)[:, ::-1]  # r_i x r_j points into the sphere
    with pytest.raises(meshloom.MeshingError, match="folds at layer"):
        hyperbolic_3d(inward, layer_distances(30, 0.05, 5.0), periodic=(True, False), dissipation=0,
                      volume_smoothing=0)


def test_bad_input():
    s = hx.sphere_band_surface(16, 9)
    d = layer_distances(10, 1e-3, 0.2)
    with pytest.raises(meshloom.InputError, match="coordinates"):
        hyperbolic_3d(s[..., :2], d)
    with pytest.raises(meshloom.InputError, match="dimensions"):
        hyperbolic_3d(s[0], d)
    bad = s.copy()
    bad[3, 4, 1] = np.nan
    with pytest.raises(meshloom.InputError, match="NaN"):
        hyperbolic_3d(bad, d, periodic=(True, False))
    with pytest.raises(meshloom.InputError, match="increase strictly"):
        hyperbolic_3d(s, [0.1, 0.1, 0.2], periodic=(True, False))
    x, y = np.meshgrid(np.linspace(0, 1, 2), np.linspace(0, 1, 6), indexing="ij")  # a flat 2 x 6 plate
    with pytest.raises(meshloom.InputError, match="at least 3 surface points in i, got 2"):
        hyperbolic_3d(np.stack([x, y, np.zeros_like(x)], -1), d)
    with pytest.raises(meshloom.InputError, match="positive"):
        hyperbolic_3d(s, [-0.1, 0.2], periodic=(True, False))
    # Coincident points other than a whole edge across a periodic direction (a pole).
    pinched = s.copy()
    pinched[5, 4] = pinched[6, 4]
    with pytest.raises(meshloom.InputError, match="coincide"):
        hyperbolic_3d(pinched, d, periodic=(True, False))
    sphere = hx.sphere_surface(16, 9)
    with pytest.raises(meshloom.InputError, match="coincide"):  # a collapsed edge, not around a periodic direction
        hyperbolic_3d(sphere, d)
    with pytest.raises(meshloom.InputError, match="pole: the surface must be periodic in i"):
        hyperbolic_3d(sphere, d, edges={"j_min": "pole"})
    with pytest.raises(meshloom.InputError, match="j_max is a pole, but its points do not coincide"):
        hyperbolic_3d(s, d, periodic=(True, False), edges={"j_max": "pole"})
    with pytest.raises(meshloom.InputError, match="pole"):
        hyperbolic_3d(sphere, d, periodic=(True, False), edges={"i_min": "pole"})  # i is the periodic direction
    with pytest.raises(meshloom.InputError, match="repeat its first"):
        hyperbolic_3d(np.concatenate([s, s[:1]]), d, periodic=(True, False))
    with pytest.raises(meshloom.InputError, match="edge condition"):
        hyperbolic_3d(s, d, edges=("free", "wall", "free", "free"))
    with pytest.raises(meshloom.InputError, match="unknown edge"):
        hyperbolic_3d(s, d, edges={"top": "free"})
    with pytest.raises(meshloom.InputError, match="plane"):
        hyperbolic_3d(s, d, edges={"j_min": "constant-x"})  # the j_min edge is a circle
    with pytest.raises(meshloom.InputError, match="periodic"):
        hyperbolic_3d(s, d, periodic=(True, False), edges={"i_min": "constant-z"})
    with pytest.raises(meshloom.InputError, match="periodic"):
        hyperbolic_3d(s, d, periodic=True)


