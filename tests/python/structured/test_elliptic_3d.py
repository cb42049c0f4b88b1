import numpy as np
import pytest

import meshloom
from meshloom.examples import elliptic as elliptic_examples
from meshloom.examples.registry import ALL
from meshloom.structured import StructuredGrid, elliptic_3d, grid_quality


def box(n=(11, 9, 8), wobble=0.0):
    u, v, w = (np.linspace(0, 1, k) for k in n)
    U, V, W = np.meshgrid(u, v, w, indexing="ij")
    bump = wobble * np.sin(np.pi * U) * np.sin(np.pi * V) * np.sin(np.pi * W)
    return np.stack([2 * (U + bump * np.sin(3 * V)), V + bump * np.cos(2 * W), 1.5 * (W + bump * np.sin(2 * U))], axis=-1)


def test_plain_winslow_makes_a_box_with_uniform_boundary_points_uniform(corner_jacobians):
    r = elliptic_3d(box(wobble=0.08), control="none")
    assert r.converged and r.residual < 1e-8 < r.initial_residual
    assert (corner_jacobians(r.grid.points) > 0).all()
    np.testing.assert_allclose(r.grid.points, box(), atol=1e-7)


def test_periodic_annulus_gets_radial_lines_with_the_log_distribution(corner_jacobians):
    g = elliptic_examples.elliptic_annulus_3d(smooth=False)
    p0 = g.points.copy()
    r = elliptic_3d(g, periodic=(True, False, False), control="none")
    p = r.grid.points
    assert r.converged
    assert (corner_jacobians(p) > 0).all()
    np.testing.assert_array_equal(p[0], p[-1])  # the seam: one set of points
    radius = np.linalg.norm(p[..., :2], axis=-1)
    s = np.linspace(0, 1, p.shape[1])[None, :, None]
    np.testing.assert_allclose(radius, 3.0 ** s * np.ones_like(radius), rtol=3e-3)
    assert np.abs(np.linalg.norm(p0[..., :2], axis=-1) - 3.0 ** s).max() > 0.2  # it did move
    angle = np.arctan2(p[..., 1], p[..., 0])
    np.testing.assert_allclose(np.ptp(np.unwrap(angle, axis=1), axis=(1, 2)), 0, atol=1e-7)  # radial lines


def test_seam_is_smooth_like_the_interior():
    # Second differences across the cut are as small as anywhere else around the ring.
    p = elliptic_examples.elliptic_annulus_3d(nk=5).points
    ring = p[:-1, 8, 2]
    second = np.linalg.norm(np.roll(ring, 1, axis=0) - 2 * ring + np.roll(ring, -1, axis=0), axis=-1)
    assert second[0] == pytest.approx(np.median(second), rel=1e-6)


def test_initial_control_reproduces_a_smooth_stretched_grid():
    u, v, w = np.linspace(0, 1, 15), np.linspace(0, 1, 13), np.linspace(0, 1, 11)
    U, V, W = np.meshgrid(u, v, w, indexing="ij")
    p0 = np.stack([np.expm1(2 * U) / np.expm1(2), np.sinh(2 * V) / np.sinh(2), W * W + 0.5 * W], axis=-1)
    r = elliptic_3d(p0)
    assert r.converged
    np.testing.assert_allclose(r.grid.points, p0, atol=1e-8)
    plain = elliptic_3d(p0, control="none")
    assert np.abs(plain.grid.points - p0).max() > 1e-2


@pytest.mark.parametrize("name, fixed_axes", [("elliptic-cube", (0, 1, 2)), ("elliptic-cylinder", (0, 1, 2)),
                                              ("elliptic-sphere", (0, 1, 2)), ("elliptic-annulus-3d", (1, 2))])
def test_3d_exercise_domains_are_unfolded_and_keep_their_boundary(name, fixed_axes, corner_jacobians):
    build = elliptic_examples.ALL[name]
    assert ALL[name] is build
    initial = build(smooth=False).points
    p = build().points
    assert p.shape == initial.shape
    assert (corner_jacobians(p) > 0).all()
    for axis in fixed_axes:  # the periodic cut of the annulus is not a boundary: it moves
        for index in (0, -1):
            np.testing.assert_array_equal(np.take(p, index, axis=axis), np.take(initial, index, axis=axis))
    assert np.abs(p - initial).max() > 1e-4  # the solve changed the interior


def test_sphere_and_cylinder_boundaries_lie_on_their_surfaces():
    s = elliptic_examples.elliptic_sphere(n=9).points
    for axis in range(3):
        for index in (0, -1):
            np.testing.assert_allclose(np.linalg.norm(np.take(s, index, axis=axis), axis=-1), 1.0, rtol=1e-12)
    assert (np.linalg.norm(s, axis=-1) <= 1 + 1e-12).all()
    c = elliptic_examples.elliptic_cylinder(n=9, nk=5).points
    for side in (c[0], c[-1], c[:, 0], c[:, -1]):
        np.testing.assert_allclose(np.linalg.norm(side[..., :2], axis=-1), 1.0, rtol=1e-12)


def test_2d_annulus_gets_the_log_distribution():
    p = elliptic_examples.elliptic_annulus_2d().points
    radius = np.linalg.norm(p, axis=-1)
    s = np.linspace(0, 1, p.shape[1])
    np.testing.assert_allclose(radius, np.broadcast_to(3.0 ** s, radius.shape), rtol=3e-3)
    np.testing.assert_array_equal(p[0], p[-1])


def test_cube_keeps_its_clustering_at_the_walls():
    initial = elliptic_examples.elliptic_cube(n=13, smooth=False).points
    p = elliptic_examples.elliptic_cube(n=13).points
    # First spacing off x = 0 in the middle of the block: the control holds the clustering.
    mid = p.shape[1] // 2
    first, first0 = p[1, mid, mid, 0] - p[0, mid, mid, 0], initial[1, mid, mid, 0] - initial[0, mid, mid, 0]
    assert first == pytest.approx(first0, rel=0.2)
    plain = elliptic_3d(initial, control="none").grid.points
    assert plain[1, mid, mid, 0] - plain[0, mid, mid, 0] > 1.5 * first0


def test_bad_input_raises_input_error():
    good = box()
    with pytest.raises(meshloom.InputError, match="at least"):
        elliptic_3d(good[:, :2])
    with pytest.raises(meshloom.InputError):
        elliptic_3d(good[..., :2])  # wrong shape
    nan = good.copy()
    nan[3, 3, 3, 1] = np.nan
    with pytest.raises(meshloom.InputError):
        elliptic_3d(nan)
    folded = good.copy()
    folded[5, 4, 4, 0] = folded[7, 4, 4, 0]
    with pytest.raises(meshloom.InputError, match="folded"):
        elliptic_3d(folded)
    with pytest.raises(meshloom.InputError, match="periodic"):
        elliptic_3d(good, periodic=(True, False, False))
    with pytest.raises(meshloom.InputError, match="control"):
        elliptic_3d(good, control="thomas")
    with pytest.raises(meshloom.InputError, match="periodic"):
        elliptic_3d(good, periodic=(True, False))
    with pytest.raises(meshloom.InputError, match="tolerance"):
        elliptic_3d(good, tolerance=-1.0)
    with pytest.raises(meshloom.InputError, match="max_iterations"):
        elliptic_3d(good, max_iterations=-1)


def test_progress_is_reported_and_keyboard_interrupt_stops_the_solve():
    seen = []
    r = elliptic_3d(box((17, 17, 17), wobble=0.08), control="none", progress=lambda f, stage: seen.append(f))
    assert r.converged and seen and seen[-1] == 1.0
    assert all(0 <= f <= 1 for f in seen)

    def interrupt(fraction, stage):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        elliptic_3d(box((17, 17, 17), wobble=0.08), control="none", progress=interrupt)


def test_accepts_a_structured_grid_and_keeps_its_name():
    r = elliptic_3d(StructuredGrid(box(wobble=0.05), name="b"), control="none")
    assert r.grid.name == "b" and r.iterations > 0 and r.linear_iterations >= r.iterations


def test_two_periodic_directions_torus_shell(corner_jacobians):
    # A toroidal shell: theta (i) and phi (k) both periodic, r (j) from 0.3 to 0.6; the interior
    # starts wobbled in theta and comes back to a smooth grid with exact seams.
    theta = np.linspace(0, 2 * np.pi, 33)
    r = np.linspace(0.3, 0.6, 7)
    phi = np.linspace(0, 2 * np.pi, 17)
    T, R, F = np.meshgrid(theta, r, phi, indexing="ij")
    wobble = 0.05 * np.sin(3 * T) * np.sin(np.pi * (R - 0.3) / 0.3)
    T = T + wobble
    p = np.stack([(2 + R * np.cos(F)) * np.cos(T), (2 + R * np.cos(F)) * np.sin(T), R * np.sin(F)], axis=-1)
    p[-1], p[:, :, -1] = p[0], p[:, :, 0]
    res = elliptic_3d(p, periodic=(True, False, True), control="none")
    q = res.grid.points
    assert res.converged
    np.testing.assert_array_equal(q[0], q[-1])
    np.testing.assert_array_equal(q[:, :, 0], q[:, :, -1])
    J = corner_jacobians(q)
    assert (np.sign(J) == np.sign(J.flat[0])).all() and (J != 0).all()
    # By symmetry the solution has no theta wobble left: points of one (j, k) share their angle step.
    angle = np.unwrap(np.arctan2(q[..., 1], q[..., 0]), axis=0)
    np.testing.assert_allclose(np.diff(angle, axis=0), 2 * np.pi / 32, atol=1e-6)


def test_dirichlet_cut_keeps_a_kink_that_the_periodic_cut_removes():
    # Lecture 3.4: cut points held fixed (periodic=False, the cut planes are then boundary) leave a
    # kink in the grid lines crossing the cut; solving through the cut smooths it.
    p0 = elliptic_examples.elliptic_annulus_3d(nk=5, smooth=False).points.copy()
    # Shift the cut's interior points around the axis (its edges are boundary, they stay).
    t = 0.08 * np.outer(np.sin(np.pi * np.linspace(0, 1, p0.shape[1])), np.sin(np.pi * np.linspace(0, 1, p0.shape[2])))
    c, s = np.cos(t), np.sin(t)
    cut = p0[0].copy()
    p0[0, ..., 0], p0[0, ..., 1] = c * cut[..., 0] - s * cut[..., 1], s * cut[..., 0] + c * cut[..., 1]
    p0[-1] = p0[0]

    def kink(points):
        ring = points[:-1, 8, 2]
        second = np.linalg.norm(np.roll(ring, 1, axis=0) - 2 * ring + np.roll(ring, -1, axis=0), axis=-1)
        return second[0] / np.median(second)

    dirichlet = elliptic_3d(p0, control="none").grid.points
    periodic = elliptic_3d(p0, periodic=(True, False, False), control="none").grid.points
    assert kink(dirichlet) > 3
    assert kink(periodic) == pytest.approx(1, rel=1e-6)


@pytest.mark.parametrize("walls", [dict(), dict(walls="kmin"), dict(walls="kmin", wall_control="hold")])
def test_grids_with_poles_are_smoothed_with_the_poles_fixed(walls):
    from meshloom.examples import hyperbolic as hx

    g = hx.sphere(32, 17, 17, 1e-2, 1.0)  # hyperbolic_3d through both poles: collapsed corners at the axis
    r = elliptic_3d(g, periodic=(True, False, False), max_iterations=300, **walls)
    p, p0 = r.grid.points, g.points
    assert r.converged and grid_quality(r.grid).folded == 0
    assert np.array_equal(p[:, [0, -1]], p0[:, [0, -1]])  # the poles' lines stay
    assert np.abs(p - p0).max() > 1e-3  # the rest is solved
