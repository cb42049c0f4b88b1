"""Thomas-Middlecoff interior control of the 3-D elliptic solver (issue 3): P, Q, R from the point
distributions of the boundary faces, whatever the initial interior."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meshloom
from meshloom.examples import elliptic as elliptic_examples
from meshloom.examples.hyperbolic import sphere
from meshloom.structured import elliptic_3d
from meshloom.structured.stretching import tanh_one_sided


def tensor_grid(x, y, z):
    return np.stack(np.meshgrid(x, y, z, indexing="ij"), axis=-1)


def wobbled(p, amount):
    """``p`` with its interior moved by a smooth bump that vanishes on the boundary."""
    n = p.shape[:3]
    U, V, W = np.meshgrid(*(np.linspace(0, 1, k) for k in n), indexing="ij")
    bump = amount * np.sin(np.pi * U) * np.sin(np.pi * V) * np.sin(np.pi * W)
    return p + np.stack([bump * np.sin(3 * V), bump * np.cos(2 * W), bump * np.sin(2 * U)], axis=-1)


def geometric(n, ratio):
    s = np.concatenate([[0], np.cumsum(ratio ** np.arange(n - 1))])
    return s / s[-1]


@settings(max_examples=15, deadline=None)
@given(st.tuples(*(st.integers(5, 10) for _ in range(3))), st.tuples(*(st.floats(0.85, 1.2) for _ in range(3))),
       st.floats(0.02, 0.05))
def test_the_tensor_grid_of_the_face_distributions_is_recovered(n, ratios, amount):
    # Any three 1-D distributions: the boundary faces carry them, the interior starts bent; the
    # controls from the faces make their tensor grid the solution (to the solver's tolerance).
    exact = tensor_grid(*(geometric(k, r) for k, r in zip(n, ratios)))
    start = wobbled(exact, amount)
    r = elliptic_3d(start, control="thomas-middlecoff", smoothing_passes=0)
    assert r.converged
    np.testing.assert_allclose(r.grid.points, exact, atol=1e-7)


def test_cube_clustering_reaches_the_interior_from_a_uniform_start(corner_jacobians):
    # Faces clustered toward x = 0 (first spacing 0.005), the interior uniform in x: the
    # boundary-derived control carries the clustering in, plain Winslow spreads the lines evenly.
    # (The initial grid's control, taken from that kinked interior, folds it.)
    n = 17
    c, u = tanh_one_sided(n, 0.005), np.linspace(0, 1, n)
    p = tensor_grid(c, u, u)
    p[1:-1, 1:-1, 1:-1, 0] = u[1:-1, None, None]
    first = {}
    for control in ("thomas-middlecoff", "none"):
        r = elliptic_3d(p, control=control)
        assert r.converged and (corner_jacobians(r.grid.points) > 0).all()
        first[control] = r.grid.points[1, n // 2, n // 2, 0] - r.grid.points[0, n // 2, n // 2, 0]
    assert abs(first["thomas-middlecoff"] / 0.005 - 1) < 0.05
    assert first["none"] > 5 * 0.005


@pytest.mark.parametrize("name, periodic", [("elliptic-cube", (False, False, False)),
                                            ("elliptic-cylinder", (False, False, False)),
                                            ("elliptic-sphere", (False, False, False)),
                                            ("elliptic-annulus-3d", (True, False, False))])
def test_exercise_domains_converge_unfolded(name, periodic, corner_jacobians):
    initial = elliptic_examples.ALL[name](smooth=False).points
    r = elliptic_3d(initial, periodic=periodic, control="thomas-middlecoff")
    assert r.converged and r.residual < 1e-8
    assert (corner_jacobians(r.grid.points) > 0).all()


def test_torus_shell_with_two_periodic_directions_takes_the_radial_control_from_the_cuts(corner_jacobians):
    # theta (i) and phi (k) periodic: no face carries the radial lines, the line where the two cuts
    # meet gives them its control; the theta wobble (zero on both tori) is smoothed out.
    theta, r, phi = np.linspace(0, 2 * np.pi, 33), 0.3 + 0.3 * geometric(7, 1.2), np.linspace(0, 2 * np.pi, 17)
    T, R, F = np.meshgrid(theta, r, phi, indexing="ij")
    T = T + 0.05 * np.sin(3 * T) * np.sin(np.pi * (R - 0.3) / 0.3)
    p = np.stack([(2 + R * np.cos(F)) * np.cos(T), (2 + R * np.cos(F)) * np.sin(T), R * np.sin(F)], axis=-1)
    p[-1], p[:, :, -1] = p[0], p[:, :, 0]
    res = elliptic_3d(p, periodic=(True, False, True), control="thomas-middlecoff")
    q = res.grid.points
    assert res.converged
    J = corner_jacobians(q)
    assert (np.sign(J) == np.sign(J.flat[0])).all() and (J != 0).all()
    angle = np.unwrap(np.arctan2(q[..., 1], q[..., 0]), axis=0)
    np.testing.assert_allclose(np.diff(angle, axis=0), 2 * np.pi / 32, atol=1e-6)


def test_grid_with_poles_is_an_input_error_naming_the_collapsed_line():
    # At a pole the lines around collapse to a point: they carry no distribution to take.
    g = sphere(n_lon=16, n_lat=9, nk=6, distance=1.0)
    with pytest.raises(meshloom.InputError, match="Thomas-Middlecoff.*coincident points"):
        elliptic_3d(g, periodic=(True, False, False), control="thomas-middlecoff")
    assert elliptic_3d(g, periodic=(True, False, False), control="initial").converged


def test_unknown_control_is_an_input_error():
    with pytest.raises(meshloom.InputError, match="thomas-middlecoff"):
        elliptic_3d(tensor_grid(*(np.linspace(0, 1, 5),) * 3), control="thomas")


@pytest.mark.parametrize("case, periodic, wall, first", [("sheared_annulus", (True, False, False), "jmin", 0.02),
                                                        ("twisted_shell", (False, False, False), "kmin", 0.025)])
def test_wall_control_on_top_of_the_boundary_control(case, periodic, wall, first, corner_jacobians):
    # Hilgenstock-White corrections act on the Thomas-Middlecoff control as on the initial grid's:
    # lines 45-51 degrees off the wall leave it at 90 with the requested first cell.
    from meshloom.examples import elliptic_3d_walls as wx

    r = elliptic_3d(getattr(wx, case)(), periodic=periodic, walls=wall, first_cell=first, control="thomas-middlecoff")
    assert r.converged and (corner_jacobians(r.grid.points) > 0).all()
    assert r.wall_angle_max_deg < 0.01 and r.first_cell_max_error < 1e-4
