import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.structured import StructuredGrid, elliptic
from meshloom.structured.quality import cut_kink


def signed_areas(p):
    d1 = p[1:, 1:] - p[:-1, :-1]
    d2 = p[:-1, 1:] - p[1:, :-1]
    return d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]


def annulus(ni=61, nj=21, wobble=0.15, cut_shift=0.0):
    """Clockwise annulus O-grid, radii 1 and 4, interior perturbed by `wobble`; `cut_shift` moves
    the interior points of the cut column (i = 0 and ni-1) tangentially."""
    t = -2 * np.pi * (np.arange(ni) % (ni - 1)) / (ni - 1)
    s = np.linspace(0, 1, nj)
    T, S = np.meshgrid(t, s, indexing="ij")
    bump = S * (1 - S)
    dt = wobble * np.sin(3 * T) * bump
    dt[[0, -1]] += cut_shift * bump[0]
    r = 1 + 3 * S ** 2
    return np.stack([r * np.cos(T + dt), r * np.sin(T + dt)], axis=-1)


def test_annulus_converges_stays_periodic_and_holds_the_wall():
    p0 = annulus()
    r = elliptic(p0, periodic_i=True, first_cell=0.02)
    p = r.grid.points
    assert r.converged and r.residual < 1e-8 < r.initial_residual
    assert (signed_areas(p) > 0).all()
    np.testing.assert_array_equal(p[0], p[-1])
    # Hilgenstock-White control settles at 1e-4 of the first height (0.02).
    radius = np.linalg.norm(p[:, 1], axis=-1)
    np.testing.assert_allclose(radius, 1.02, atol=2e-5)
    # First line on the radial normals: the wall point and its j = 1 point are collinear with 0.
    cross = p[:, 0, 0] * p[:, 1, 1] - p[:, 0, 1] * p[:, 1, 0]
    np.testing.assert_allclose(cross, 0, atol=2e-5)
    np.testing.assert_array_equal(p[:, [0, -1]], p0[:, [0, -1]])


def test_elliptic_smooths_the_perturbed_annulus():
    # Plain Winslow removes the angular wobble: every ring becomes a circle of equally spaced points.
    p0 = annulus()
    r = elliptic(p0, periodic_i=True, wall_control=False, interior_control=False)
    assert r.converged
    p = r.grid.points
    radius = np.linalg.norm(p, axis=-1)
    np.testing.assert_allclose(np.ptp(radius, axis=0), 0, atol=1e-7)  # 1e-8 of the spacing

    def steps(q):
        return np.diff(np.unwrap(np.arctan2(q[..., 1], q[..., 0]), axis=0), axis=0) + 2 * np.pi / 60

    assert np.abs(steps(p0)).max() > 1e-2
    np.testing.assert_allclose(steps(p), 0, atol=1e-6)
    assert (radius[:, 1:] > radius[:, :-1]).all()


def test_periodic_cut_gives_smooth_lines_dirichlet_cut_a_kink():
    # Lecture 3.4: a cut held in place (Dirichlet) leaves a kink where the lines cross it; solved
    # as a periodic condition the lines cross smoothly.
    p0 = annulus(wobble=0.0, cut_shift=0.4)
    periodic = elliptic(p0, periodic_i=True, wall_control=False, interior_control=False)
    dirichlet = elliptic(p0, periodic_i=True, wall_control=False, interior_control=False, periodic_cut=False)
    assert periodic.converged and dirichlet.converged
    np.testing.assert_array_equal(dirichlet.grid.points[0], p0[0])
    kink_p, typical_p = cut_kink(periodic.grid.points)
    kink_d, _ = cut_kink(dirichlet.grid.points)
    assert kink_p < 1.5 * typical_p
    assert kink_d > 3 * kink_p


@pytest.fixture(scope="module")
def naca_c():
    return airfoil_grid(naca("0012"), "C", 175, 50, 1.04e-5, 15.0, method="elliptic")


def test_naca_c_grid_elliptic_targets(naca_c):
    rep = naca_c.report()
    assert rep["method"] == "elliptic"
    assert rep["converged"] is True and rep["elliptic_residual"] <= 1e-8
    assert rep["folded_cells"] == 0
    assert rep["wall_orthogonality_max_deviation_deg"] < 0.5
    assert abs(rep["first_cell_min"] / 1.04e-5 - 1) < 0.01 and abs(rep["first_cell_max"] / 1.04e-5 - 1) < 0.01
    p = naca_c.grid.points
    assert (signed_areas(p) > 0).all() or (signed_areas(p) < 0).all()
    (a0, a1), (b0, b1) = naca_c.cuts[0]
    np.testing.assert_array_equal(p[a0:a1 + 1, 0], p[b1:b0 + 1, 0][::-1])
    assert not any("not converged" in n for n in naca_c.notes)


def test_naca_c_grid_direct_call_converges():
    g = airfoil_grid(naca("2412"), "C", 175, 50, 1e-4, 15.0)
    wake = g.cuts[0][0][1] + 1
    r = elliptic(g.grid, wake_points=wake, first_cell=1e-4)
    assert r.converged and r.residual < 1e-8
    assert isinstance(r.grid, StructuredGrid) and r.grid.points.shape == g.grid.points.shape
    p = r.grid.points
    assert (np.sign(signed_areas(p)) == np.sign(signed_areas(g.grid.points).sum())).all()
    np.testing.assert_array_equal(p[:wake, 0], p[::-1][:wake, 0])


@pytest.mark.parametrize("kwargs, match", [
    (dict(periodic_i=True, wake_points=3), "either a periodic"),
    (dict(wake_points=5), "wake cut"),
    (dict(tolerance=0.0), "tolerance"),
    (dict(first_cell=-1.0), "first_cell"),
    (dict(wake_points=-2), "wake_points"),
    (dict(max_iterations=0), "max_iterations"),
])
def test_bad_options(kwargs, match):
    with pytest.raises(meshloom.InputError, match=match):
        elliptic(annulus(21, 7), **kwargs)


def test_bad_grids():
    with pytest.raises(meshloom.InputError):
        elliptic(np.zeros((2, 5, 2)))
    p = annulus(21, 7)
    p[5, 3], p[6, 3] = p[6, 3].copy(), p[5, 3].copy()
    with pytest.raises(meshloom.InputError, match="folded"):
        elliptic(p, periodic_i=True)
    q = annulus(21, 7)
    q[-1, 3] += 0.1
    with pytest.raises(meshloom.InputError, match="coincide"):
        elliptic(q, periodic_i=True)
    r = annulus(21, 7)
    r[4, 2] = np.nan
    with pytest.raises(meshloom.InputError):
        elliptic(r, periodic_i=True)


def wall_figures(p, i0, i1, height):
    """Largest deviation from 90 deg and largest relative first-height error of the lines leaving
    j = 0 at wall points i0..i1 (central tangent), from the grid alone."""
    wall = p[:-1, 0]  # the periodic annulus: column ni-1 is column 0
    tangent = (np.roll(wall, -1, axis=0) - np.roll(wall, 1, axis=0))[i0:i1 + 1]
    off = p[i0:i1 + 1, 1] - p[i0:i1 + 1, 0]
    cross = tangent[:, 0] * off[:, 1] - tangent[:, 1] * off[:, 0]
    along = np.einsum("ij,ij->i", tangent, off)
    angle = np.degrees(np.arctan2(np.abs(along), np.abs(cross)))
    h = np.abs(cross) / np.linalg.norm(tangent, axis=1)
    return angle.max(), np.abs(h / height - 1).max()


def test_hilgenstock_white_moves_the_first_line_to_the_request():
    # The annulus starts with a first spacing of 0.0075 and wobbly lines; the control brings the
    # first line to 0.02 and 90 degrees without holding it, and the corrections reach beyond it.
    p0 = annulus()
    hw = elliptic(p0, periodic_i=True, first_cell=0.02)
    hold = elliptic(p0, periodic_i=True, first_cell=0.02, wall_control="hold")
    assert hw.converged and hold.converged
    angle, error = wall_figures(hw.grid.points, 0, 59, 0.02)
    angle0, error0 = wall_figures(p0, 0, 59, 0.02)
    assert error0 > 0.5 and angle < 0.05 and error < 1e-3
    assert angle == pytest.approx(hw.wall_angle_max_deg, abs=1e-9)
    assert error == pytest.approx(hw.first_cell_max_error, abs=1e-9)
    assert np.abs(hw.grid.points[:, 2:] - hold.grid.points[:, 2:]).max() > 1e-4
    assert (signed_areas(hw.grid.points) > 0).all()
    # A steeper decay keeps the corrections nearer the wall: the third line moves less from the
    # held-line solution.
    steep = elliptic(p0, periodic_i=True, first_cell=0.02, wall_decay=2.0)
    assert steep.converged
    far = (slice(None), slice(4, -1))
    assert np.abs(steep.grid.points[far] - hold.grid.points[far]).max() < \
        np.abs(hw.grid.points[far] - hold.grid.points[far]).max()


def stretched_rectangle(ni=25, nj=17, wobble=0.3):
    def geometric(n, ratio, length):
        v = np.concatenate([[0.0], np.cumsum(ratio ** np.arange(1, n))])
        return v * length / v[-1]
    xs, ys = geometric(ni, 1.15, 2.0), geometric(nj, 1.2, 1.0)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    p = np.stack([X, Y], axis=-1)
    # Each interior point moves by up to `wobble` of its next spacing in x and y.
    i, j = np.meshgrid(np.arange(1, ni - 1), np.arange(1, nj - 1), indexing="ij")
    d = wobble * np.sin(7.0 * i) * np.cos(5.0 * j)
    p[1:-1, 1:-1, 0] += d * np.diff(xs)[1:, None]
    p[1:-1, 1:-1, 1] += d * np.diff(ys)[None, 1:]
    return p, np.stack([X, Y], axis=-1)


def test_thomas_middlecoff_keeps_the_boundary_point_distributions():
    p0, tensor = stretched_rectangle()
    tm = elliptic(p0, wall_control=False, interior_control="thomas-middlecoff", smoothing_passes=0)
    plain = elliptic(p0, wall_control=False, interior_control="none")
    initial = elliptic(p0, wall_control=False, interior_control="initial", smoothing_passes=0)
    assert tm.converged and plain.converged and initial.converged
    assert np.abs(tm.grid.points - tensor).max() < 1e-7
    assert np.abs(plain.grid.points - tensor).max() > 1e-3
    assert np.abs(initial.grid.points - tensor).max() > 1e-3  # keeps the perturbation


def diverging_channel(ni=31, nj=16):
    x = np.linspace(0, 2, ni)
    s = np.linspace(0, 1, nj)
    X, S = np.meshgrid(x, s, indexing="ij")
    return np.stack([X, S * (1 + 0.5 * X)], axis=-1)


def outflow_angle(p):
    b, inner = p[-1, 1:-1], p[-2, 1:-1]
    tangent = p[-1, 2:] - p[-1, :-2]
    d = b - inner
    c = np.abs(np.einsum("ij,ij->i", tangent, d)) / np.linalg.norm(tangent, axis=1) / np.linalg.norm(d, axis=1)
    return (90 - np.degrees(np.arccos(c))).max()


def test_sliding_points_stay_on_the_outflow_and_meet_it_at_90_degrees():
    p0 = diverging_channel()
    fixed = elliptic(p0, wall_control=False, interior_control=False)
    slid = elliptic(p0, wall_control=False, interior_control=False, sliding=("i_max",))
    assert fixed.converged and slid.converged
    out = slid.grid.points[-1]
    np.testing.assert_allclose(out[:, 0], 2.0, atol=1e-12)
    assert (np.diff(out[:, 1]) > 0).all() and out[0, 1] == 0 and out[-1, 1] == 2
    assert outflow_angle(fixed.grid.points) > 5 and outflow_angle(slid.grid.points) < 0.1
    np.testing.assert_array_equal(slid.grid.points[0], p0[0])  # the other sides stay


def test_multigrid_gives_the_direct_solvers_grid():
    p0 = annulus(129, 49)
    kw = dict(periodic_i=True, wall_control=False, interior_control=False)
    direct = elliptic(p0, linear_solver="direct", **kw)
    mg = elliptic(p0, linear_solver="multigrid", **kw)
    assert direct.converged and mg.converged and mg.multigrid and not direct.multigrid
    assert mg.krylov_iterations > 0 == direct.krylov_iterations
    p, q = direct.grid.points, mg.grid.points
    spacing = np.minimum(np.linalg.norm(np.gradient(p, axis=0), axis=-1), np.linalg.norm(np.gradient(p, axis=1), axis=-1))
    assert (np.linalg.norm(p - q, axis=-1) / spacing).max() < 1e-6


def _relative_gap(p, q):
    spacing = np.minimum(np.linalg.norm(np.gradient(p, axis=0), axis=-1), np.linalg.norm(np.gradient(p, axis=1), axis=-1))
    return (np.linalg.norm(p - q, axis=-1) / spacing).max()


def test_multigrid_solves_the_airfoil_c_grid_under_strong_control():
    # The NACA C-grid's interior control reaches |P| ~ 200 near the outflow and its cells an aspect
    # ratio of 1e4 at the wall: multigrid (the default) stays on to the end, with a few Krylov
    # iterations per solve at both sizes, and converges to the LU's grid.
    per_solve = []
    for ni, nj in ((175, 50), (350, 100)):
        g = airfoil_grid(naca("0012"), "C", ni, nj, 1.04e-5, 15.0)
        wake = g.cuts[0][0][1] + 1
        mg = elliptic(g.grid, wake_points=wake, first_cell=1.04e-5)
        assert mg.converged and mg.multigrid and mg.krylov_iterations > 0
        per_solve.append(mg.krylov_iterations / (2 * mg.iterations))
        if ni == 175:
            direct = elliptic(g.grid, wake_points=wake, first_cell=1.04e-5, linear_solver="direct")
            assert direct.converged and not direct.multigrid and direct.krylov_iterations == 0
            # Same grid up to the wall control's freezing tolerance (1e-4 of the first cell). Marched
            # to 16.8 chords so that its nearest outer point is at 15, the grid's largest gap is
            # 1.4e-3 of the first cell (1.5e-8 chords, at a wake-cut point; 1e-3 held to 15).
            assert _relative_gap(mg.grid.points, direct.grid.points) < 2e-3
    assert max(per_solve) < 4 and per_solve[1] < 1.5 * per_solve[0]


def test_multigrid_falls_back_to_the_direct_solver_when_a_step_fails():
    # Around the thin nose of NACA 0004 (O-grid 250 x 80, first cell 1e-4, the branch cut held) the
    # multigrid correction fails at some iteration: the LU's exact correction takes over and the
    # run converges to the LU's grid. (Which cases fail moves with the start grid and the wall
    # control: this one was found by a sweep over sections, sizes and first cells; its leading-edge
    # spacing is the one the sweep used, 0.4 / 250, not today's default.)
    g = airfoil_grid(naca("0004"), "O", 250, 80, 1e-4, 15.0, le_spacing=0.4 / 250)
    kw = dict(periodic_i=True, periodic_cut=False, first_cell=1e-4)
    mg = elliptic(g.grid, **kw)
    direct = elliptic(g.grid, linear_solver="direct", **kw)
    assert mg.converged and not mg.multigrid and mg.krylov_iterations > 0
    assert direct.converged and _relative_gap(mg.grid.points, direct.grid.points) < 1e-3


@pytest.mark.parametrize("code", ["0012", "4415"])
def test_blunt_o_grid_base_corners_are_left_out_of_wall_control(code, cell_areas):
    # The base corners have no normal: under wall control they folded the corner cells (NACA 4415
    # with either solver); left to the interior equations, both sections converge unfolded.
    g = airfoil_grid(naca(code, sharp_te=False), "O", 176, 50, 1e-5, 15.0)
    for solver in ("multigrid", "direct"):
        r = elliptic(g.grid, periodic_i=True, first_cell=1e-5, linear_solver=solver)
        assert r.converged and r.wall_angle_max_deg < 0.5 and r.first_cell_max_error < 0.01
        area = cell_areas(r.grid.points)
        assert (np.sign(area) == np.sign(area.sum())).all()


def test_multigrid_work_per_solve_does_not_grow_with_the_grid():
    # The scaling check without timing: BiCGSTAB iterations per linear solve stay about constant
    # when ni and nj double twice, so the cost per outer iteration grows like N.
    per_solve = []
    for ni, nj in ((65, 25), (129, 49), (257, 97)):
        r = elliptic(annulus(ni, nj), periodic_i=True, wall_control=False, interior_control=False,
                     linear_solver="multigrid")
        assert r.converged and r.multigrid
        per_solve.append(r.krylov_iterations / (2 * r.iterations))
    assert per_solve[-1] < 1.5 * per_solve[0] + 1


@pytest.mark.parametrize("kwargs, match", [
    (dict(wall_control="sorenson"), "wall_control"),
    (dict(interior_control="tm"), "interior_control"),
    (dict(sliding=("outflow",)), "sliding"),
    (dict(sliding=("i_min",)), "branch cut"),
    (dict(sliding=("j_max", "j_max")), "twice"),
    (dict(linear_solver="lu"), "linear_solver"),
    (dict(wall_decay=-1.0), "wall_decay"),
    (dict(smoothing_passes=(5,)), "pair of them"),
    (dict(smoothing_passes=(5, -1)), "pair of them"),
    (dict(smoothing_passes=(5, 1.5)), "pair of them"),
    (dict(smoothing_passes=True), "pair of them"),
    (dict(wall_range=(3, 9)), "without a wake or branch cut"),
    (dict(wall_range=(9, 3)), r"i0 \+ 2 <= i1"),
    (dict(wall_range=(3, 4)), r"i0 \+ 2 <= i1"),
    (dict(wall_range=(3, 9), wall_control=False), "wall control, which is off"),
    (dict(wall_range=(3,)), "two non-negative integers"),
    (dict(wall_range=(-1, 5)), "two non-negative integers"),
    (dict(wall_range=("a", 5)), "two non-negative integers"),
    (dict(wall_range=(3, 5.5)), "two non-negative integers"),
])
def test_bad_new_options(kwargs, match):
    with pytest.raises(meshloom.InputError, match=match):
        elliptic(annulus(21, 7), periodic_i=True, **kwargs)


def test_thomas_middlecoff_on_coincident_boundary_points_is_an_input_error():
    # A C-grid whose wake-cut halves lie on one segment: the boundary's 1-D control is 0 / 0
    # there, which is named instead of failing later as a singular system.
    p = np.zeros((5, 4, 2))
    for j in range(4):
        p[:, j] = [(2 + 0.1 * j, -j), (1, -j), (-j, 0.0), (1, j), (2 + 0.1 * j, j)]
    for solver in ("multigrid", "direct"):
        with pytest.raises(meshloom.InputError, match=r"not finite at point \(2, 1\)"):
            elliptic(p, wake_points=2, wall_control=False, interior_control="thomas-middlecoff", linear_solver=solver)


def test_q_smoothing_passes_apart_from_p():
    # (P passes, Q passes): with Q unsmoothed the grid differs from the fully smoothed one, and
    # (5, 5) is the same as 5.
    g = annulus(41, 15)
    both = elliptic(g, periodic_i=True, smoothing_passes=5)
    same = elliptic(g, periodic_i=True, smoothing_passes=(5, 5))
    p_only = elliptic(g, periodic_i=True, smoothing_passes=(5, 0))
    assert both.converged and p_only.converged
    np.testing.assert_array_equal(both.grid.points, same.grid.points)
    assert np.abs(p_only.grid.points - both.grid.points).max() > 1e-6
