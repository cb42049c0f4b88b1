import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meshloom
from meshloom.examples import tfi as examples
from meshloom.structured import block_faces, grid_sides, tfi, tfi3d
from meshloom.structured.stretching import tanh_one_sided, uniform


def channel_sides(ni=41, nj=21, amplitude=0.2):
    """A channel with a wavy bottom wall y = a sin(2 pi x), x in [0, 2], top y = 1; sides straight."""
    x = np.linspace(0, 2, ni)
    bottom = np.stack([x, amplitude * np.sin(np.pi * x)], axis=-1)
    top = np.stack([x[::-1], np.ones(ni)], axis=-1)
    y = uniform(nj)
    right = np.stack([np.full(nj, 2.0), y], axis=-1)
    left = np.stack([np.zeros(nj), 1 - y], axis=-1)
    return bottom, right, top, left


@pytest.mark.parametrize("parametrization", ["arclength", "uniform"])
@pytest.mark.parametrize("make", [examples.two_ellipses, examples.annulus, examples.triangle])
def test_interpolation_orders_agree(make, parametrization):
    """Lecture 3.2: interpolating along xi then correcting along eta gives the same grid as the
    other order, and as the Boolean sum."""
    sides = grid_sides(make().points)
    grids = [tfi(*sides.values(), parametrization=parametrization, order=o).points
             for o in ("boolean", "xi-first", "eta-first")]
    assert np.allclose(grids[0], grids[1], atol=1e-12, rtol=0)
    assert np.allclose(grids[0], grids[2], atol=1e-12, rtol=0)


def test_boundaries_are_reproduced_exactly():
    bottom, right, top, left = channel_sides()
    g = tfi(bottom, right, top, left).points
    assert g.shape == (41, 21, 2)
    assert np.array_equal(g[:, 0], bottom)
    assert np.array_equal(g[::-1, -1], top)
    # Corners come from bottom and top; sides agree with them to round-off (sin(2 pi) != 0).
    assert np.array_equal(g[-1, 1:-1], right[1:-1]) and np.allclose(g[-1, [0, -1]], right[[0, -1]], atol=1e-15)
    assert np.array_equal(g[0, ::-1][1:-1], left[1:-1]) and np.allclose(g[0, [0, -1]], left[[-1, 0]], atol=1e-15)


def test_arclength_parametrization_carries_boundary_clustering_inside():
    bottom, right, top, left = channel_sides(amplitude=0.0)
    y = tanh_one_sided(21, 0.005)
    right[:, 1] = y
    left[:, 1] = y[::-1]
    g = tfi(bottom, right, top, left).points
    # On a rectangle every interior eta-line stays at the clustered height.
    assert np.allclose(g[:, :, 1], y[None, :], atol=1e-14)


@pytest.mark.parametrize("side,spacing", [("bottom", 2e-3), ("top", 5e-3)])
def test_hermite_blending_is_orthogonal_with_the_requested_height(side, spacing, cell_areas):
    # A gently wavy wall: Hermite blending carries the wall normal far into the domain, so strongly
    # concave walls fold it (their normals cross), as with any orthogonal algebraic method.
    bottom, right, top, left = channel_sides(amplitude=0.05)
    y = tanh_one_sided(21, spacing) if side == "bottom" else 1 - tanh_one_sided(21, spacing)[::-1]
    right[:, 1] = y
    left[:, 1] = y[::-1]
    g = tfi(bottom, right, top, left, orthogonal={side: spacing}).points
    wall, first = (g[:, 0], g[:, 1]) if side == "bottom" else (g[:, -1], g[:, -2])
    tangent = np.gradient(wall, axis=0)
    off = first - wall
    cos = np.abs(np.einsum("ij,ij->i", tangent, off)) / np.linalg.norm(tangent, axis=1) / np.linalg.norm(off, axis=1)
    angle = np.degrees(np.arcsin(np.clip(cos[1:-1], 0, 1)))
    assert angle.max() < 1e-8
    assert np.allclose(np.linalg.norm(off[1:-1], axis=1), spacing, rtol=1e-10)
    assert cell_areas(g).min() > 0


def test_hermite_on_left_side_uses_the_other_direction():
    sides = grid_sides(examples.annulus().points)
    # Rotate the roles: the inner circle becomes the left side.
    g = tfi(sides["right"], sides["top"], sides["left"], sides["bottom"], orthogonal={"left": 0.01}).points
    wall, first = g[0, :], g[1, :]
    radial = wall / np.linalg.norm(wall, axis=1)[:, None]
    off = first - wall
    assert np.allclose(np.linalg.norm(off[1:-1], axis=1), 0.01, rtol=1e-10)
    assert np.allclose(np.abs(np.einsum("ij,ij->i", off[1:-1], radial[1:-1])), 0.01, rtol=1e-9)


def test_annulus_o_grid_with_wall_spacing(cell_areas):
    g = examples.annulus(ni=129, nj=41, first_spacing=1e-3).points
    r = np.linalg.norm(g, axis=-1)
    assert np.allclose(r[:, 0], 1.0) and np.allclose(r[:, -1], 3.0)
    assert np.allclose(r[1:-1, 1] - 1.0, 1e-3, rtol=1e-9)
    assert cell_areas(g).min() > 0
    assert np.allclose(g[0], g[-1])  # the branch cut: first and last i-lines coincide


def test_triangle_has_no_folded_cells(cell_areas):
    g = examples.triangle().points
    areas = cell_areas(g)
    assert areas.min() > 0
    assert np.isclose(areas.sum(), 0.5 * 1.0 * 0.8)


def test_two_ellipses_region(cell_areas):
    g = examples.two_ellipses().points
    x, y = g[..., 0], g[..., 1]
    assert np.all(x**2 / 4 + y**2 / 9 <= 1 + 1e-9)
    assert np.all(x**2 / 9 + y**2 / 4 <= 1 + 1e-9)
    assert cell_areas(g).min() > 0


def test_3d_tfi_reproduces_trilinear_maps_and_faces(hex_jacobians):
    u, v, w = np.meshgrid(uniform(7), uniform(6), uniform(5), indexing="ij")
    exact = np.stack([2 * u + 0.3 * v * w, v + 0.2 * u, 1.5 * w - 0.1 * u * v], axis=-1)
    g = tfi3d(**block_faces(exact), parametrization="uniform").points
    assert np.allclose(g, exact, atol=1e-13)
    box = examples.curved_box()
    faces = block_faces(box.points)
    out = block_faces(tfi3d(**faces).points)
    for name in ("imin", "imax", "jmin", "jmax"):  # edges are taken from the k-faces
        assert np.array_equal(out[name][1:-1, 1:-1], faces[name][1:-1, 1:-1])
        assert np.allclose(out[name], faces[name], atol=1e-14)
    assert np.array_equal(out["kmin"], faces["kmin"]) and np.array_equal(out["kmax"], faces["kmax"])
    assert hex_jacobians(box.points).min() > 0


@pytest.mark.parametrize("face", ["imin", "jmax", "kmin"])
def test_3d_hermite_face(face, hex_jacobians):
    faces = block_faces(examples.curved_box(bulge=0.05).points)
    g = tfi3d(**faces, orthogonal={face: 0.01}).points
    axis = "ijk".index(face[0])
    wall = np.take(g, 0 if face.endswith("min") else -1, axis=axis)
    first = np.take(g, 1 if face.endswith("min") else -2, axis=axis)
    off = (first - wall)[1:-1, 1:-1]
    assert np.allclose(np.linalg.norm(off, axis=-1), 0.01, rtol=1e-9)
    a = np.gradient(wall, axis=0)[1:-1, 1:-1]
    b = np.gradient(wall, axis=1)[1:-1, 1:-1]
    n = np.cross(a, b)
    # Angle between the grid line and the face normal, from sine and cosine (arccos loses digits).
    angle = np.arctan2(np.linalg.norm(np.cross(n, off), axis=-1), np.abs(np.einsum("...i,...i", n, off)))
    assert np.degrees(angle).max() < 1e-6
    assert hex_jacobians(g).min() > 0


@settings(max_examples=40, deadline=None)
@given(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(0.5, 2.0), st.integers(3, 12), st.integers(3, 12))
def test_tfi_is_exact_for_affine_maps(shear, skew, scale, ni, nj):
    """Property: TFI of the boundary of an affinely mapped unit square is that affine map."""
    u, v = np.meshgrid(uniform(ni), uniform(nj), indexing="ij")
    g = np.stack([scale * u + shear * v, skew * u + v], axis=-1)
    out = tfi(*grid_sides(g).values(), parametrization="uniform").points
    assert np.allclose(out, g, atol=1e-12)
    out_arc = tfi(*grid_sides(g).values()).points  # uniform sides: arc length gives the same
    assert np.allclose(out_arc, g, atol=1e-12)


# ---- bad input ----

def test_corner_gap_is_named():
    bottom, right, top, left = channel_sides()
    right = right + [0.0, 0.05]
    with pytest.raises(meshloom.InputError, match=r"corner bottom-right does not meet.*gap 0\.05"):
        tfi(bottom, right, top, left)


def test_nan_and_inf_are_rejected():
    bottom, right, top, left = channel_sides()
    bottom[3, 1] = np.nan
    with pytest.raises(meshloom.InputError, match="NaN or inf"):
        tfi(bottom, right, top, left)
    bottom[3, 1] = np.inf
    with pytest.raises(meshloom.InputError):
        tfi(bottom, right, top, left)


def test_opposite_sides_with_different_counts():
    bottom, right, top, left = channel_sides()
    with pytest.raises(meshloom.InputError, match="bottom and top have different point counts"):
        tfi(bottom, right, np.concatenate([top[:1], top]), left)


def test_wrong_shapes_and_dtypes():
    bottom, right, top, left = channel_sides()
    with pytest.raises(meshloom.InputError, match="coordinates"):
        tfi(np.zeros((41, 4)), right, top, left)
    with pytest.raises(meshloom.InputError, match="dimensions"):
        tfi(bottom[:, 0], right, top, left)
    with pytest.raises(meshloom.InputError, match="real numbers"):
        tfi(bottom.astype(str), right, top, left)
    with pytest.raises(meshloom.InputError, match="real numbers"):
        tfi(bottom.astype(complex), right, top, left)
    with pytest.raises(meshloom.InputError, match="at least 2 points"):
        tfi(bottom[:1], right, top[:1], left)


def test_clockwise_boundary_is_rejected():
    bottom, right, top, left = channel_sides()
    with pytest.raises(meshloom.InputError, match="clockwise"):
        tfi(left[::-1], top[::-1], right[::-1], bottom[::-1])


def test_orthogonal_options_are_checked():
    sides = channel_sides()
    with pytest.raises(meshloom.InputError, match="one index direction"):
        tfi(*sides, orthogonal={"bottom": 0.01, "left": 0.01})
    with pytest.raises(meshloom.InputError, match="unknown side"):
        tfi(*sides, orthogonal={"wall": 0.01})
    with pytest.raises(meshloom.InputError, match="positive"):
        tfi(*sides, orthogonal={"bottom": -1})
    surface = [np.concatenate([s, np.zeros((len(s), 1))], axis=1) for s in sides]
    with pytest.raises(meshloom.InputError, match="planar"):
        tfi(*surface, orthogonal={"bottom": 0.01})
    with pytest.raises(meshloom.InputError, match="parametrization"):
        tfi(*sides, parametrization="spline")


def test_3d_faces_that_do_not_meet():
    faces = block_faces(examples.curved_box().points)
    faces["kmax"] = faces["kmax"].copy()
    faces["kmax"][0, 3] += [0, 0, 0.1]
    with pytest.raises(meshloom.InputError, match=r"faces .* do not meet at block point \(0, 3, 12\)"):
        tfi3d(**faces)
    faces = block_faces(examples.curved_box().points)
    with pytest.raises(meshloom.InputError, match="face kmax must be"):
        tfi3d(**{**faces, "kmax": faces["kmax"][1:]})


def test_progress_callback_and_interrupt():
    sides = channel_sides(ni=401, nj=11)
    seen = []
    tfi(*sides, progress=lambda f, stage: seen.append((f, stage)))
    assert seen and seen[-1][0] == 1.0 and seen[-1][1] == "transfinite interpolation"
    assert all(b >= a for (a, _), (b, _) in zip(seen, seen[1:]))

    def interrupt(fraction, stage):
        if fraction > 0.2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tfi(*sides, progress=interrupt)
    # The library is still usable afterwards.
    assert tfi(*sides).points.shape == (401, 11, 2)
