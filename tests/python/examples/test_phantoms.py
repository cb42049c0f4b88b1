"""Phantoms: exact geometry (signed distance, topology, the kissing gap), partial-volume
rendering against analytic volumes, determinism, files and bad input."""
import numpy as np
import pytest

import meshloom
from meshloom.examples.phantoms import (Phantom, PhantomTruth, make_phantom, phantom_geometry, read_truth,
                                        render_phantom, truth_path, write_truth)
from meshloom.io import read_volume

CLEAN = {"noise": 0.0, "blur": 0.0, "clutter": 0.0}


def segment_distance(p, a, b):
    """Brute force: distance from points p (n, 3) to segments a-b (m, 3), (n, m)."""
    ab = b - a
    t = np.clip(np.einsum("nmi,mi->nm", p[:, None] - a[None], ab) / np.einsum("mi,mi->m", ab, ab), 0, 1)
    return np.linalg.norm(p[:, None] - (a[None] + t[..., None] * ab[None]), axis=2)


def euler_characteristic(mask):
    """chi of the union of closed voxel cubes: sum over cells of the cubical complex of (-1)^dim."""
    m = np.pad(mask.astype(bool), 1)
    chi = 0
    for spanned in np.ndindex(2, 2, 2):
        cells = m
        for axis, span in enumerate(spanned):
            n = cells.shape[axis]
            take = lambda lo, hi: cells.take(np.arange(lo, hi), axis=axis)  # noqa: E731
            cells = take(1, n - 1) if span else (take(0, n - 1) | take(1, n))
        chi += (-1) ** sum(spanned) * int(cells.sum())
    return chi


def test_euler_helper_on_known_solids():
    ball = np.zeros((7, 7, 7), bool)
    ball[2:5, 2:5, 2:5] = True
    assert euler_characteristic(ball) == 1
    ring = ball.copy()
    ring[3, 3, :] = False
    assert euler_characteristic(ring) == 0


# ---------------------------------------------------------------------------------- the truth

def test_signed_distance_is_exact_for_a_tube():
    truth = phantom_geometry("tube", (60, 60, 50), (0.7, 0.7, 1.25))
    a, b, ra, _, _ = truth.segments()
    r = truth.info["radius_mm"]
    rng = np.random.default_rng(0)
    p = truth.points[rng.integers(0, len(truth.points), 2000)] + rng.normal(0, r, (2000, 3))
    expected = segment_distance(p, a, b).min(axis=1) - r
    got = truth.signed_distance(p)
    np.testing.assert_allclose(got, expected, atol=1e-9)
    assert np.any(got < 0) and np.any(got > 0)
    # |grad d| = 1 away from the centerline
    away = p[got > -r / 2][:300]
    h = 1e-4
    grad = np.stack([(truth.signed_distance(away + h * e) - truth.signed_distance(away - h * e)) / (2 * h)
                     for e in np.eye(3)], axis=1)
    np.testing.assert_allclose(np.linalg.norm(grad, axis=1), 1.0, atol=1e-4)


def test_signed_distance_at_the_axis_points_themselves():
    # a query on a segment's first point sits exactly on the pruning bound: its cone must still count
    truth = phantom_geometry("tree", (64, 64, 48), (0.5, 0.5, 0.6), seed=2)
    np.testing.assert_allclose(truth.signed_distance(truth.points[:1]), -truth.radius[:1], atol=1e-12)
    inside = truth.signed_distance(truth.points)
    assert np.all(inside <= -truth.radius + 1e-12) and np.all(np.isfinite(inside))


def test_truth_checks_its_parents():
    truth = phantom_geometry("kissing", (64, 64, 48), (0.5, 0.5, 0.6))
    with pytest.raises(meshloom.InputError, match="branch 1 has parent 5"):
        PhantomTruth(truth.points, truth.radius, truth.branches, [-1, 5, 0], truth.closed)
    moved = truth.points.copy()
    moved[truth.branches[2, 0]] += 0.1
    with pytest.raises(meshloom.InputError, match="branch 2 does not start at the last point of its parent branch 0"):
        PhantomTruth(moved, truth.radius, truth.branches, truth.parent, truth.closed)


def test_tapered_round_cones_match_the_union_of_spheres_outside():
    truth = phantom_geometry("tree", (64, 64, 48), (0.5, 0.5, 0.6), seed=2)
    a, b, ra, rb, _ = truth.segments()
    rng = np.random.default_rng(1)
    p = truth.points[rng.integers(0, len(truth.points), 200)] + rng.normal(0, 2.0, (200, 3))
    t = np.linspace(0, 1, 801)
    centres = a[:, None] + t[None, :, None] * (b - a)[:, None]  # (m, T, 3)
    radii = ra[:, None] + t[None] * (rb - ra)[:, None]
    spheres = (np.linalg.norm(p[:, None, None] - centres[None], axis=3) - radii[None]).min(axis=(1, 2))
    got = truth.signed_distance(p)
    outside = spheres > 0
    assert outside.sum() > 50
    np.testing.assert_allclose(got[outside], spheres[outside], atol=2e-3)
    assert np.all(np.sign(got[~outside]) <= 0)


def test_tree_structure():
    shape, spacing = (80, 80, 60), (0.4, 0.4, 0.5)
    truth = phantom_geometry("tree", shape, spacing, seed=5)
    assert len(truth.branches) >= 5 and truth.cycles() == 0
    assert (truth.parent < 0).sum() == 1
    for n, (start, stop) in enumerate(truth.branches):
        if truth.parent[n] >= 0:
            parent_end = truth.branches[truth.parent[n], 1] - 1
            np.testing.assert_array_equal(truth.points[start], truth.points[parent_end])
            assert truth.radius[start] < truth.radius[parent_end]
        assert np.all(np.diff(truth.radius[start:stop]) <= 0)  # tapered
    top = (np.array(shape) - 1) * spacing
    assert np.all(truth.points - truth.radius[:, None] >= 0) and np.all(truth.points + truth.radius[:, None] <= top)
    # the tubes meet only at junctions: the voxelised truth is one solid without handles
    grid = np.stack(np.meshgrid(*[np.arange(0, e, 0.3) for e in top], indexing="ij"), -1)
    inside = truth.signed_distance(grid.reshape(-1, 3)).reshape(grid.shape[:-1]) < 0
    assert euler_characteristic(inside) == 1


def test_torus_has_genus_one():
    truth = phantom_geometry("torus", (64, 64, 64), (0.5, 0.5, 0.5))
    assert truth.cycles() == 1
    top = 63 * 0.5
    grid = np.stack(np.meshgrid(*[np.arange(0, top, 0.5)] * 3, indexing="ij"), -1)
    inside = truth.signed_distance(grid.reshape(-1, 3)).reshape(grid.shape[:-1]) < 0
    assert euler_characteristic(inside) == 0  # a solid torus: chi = 1 - genus
    volume = inside.sum() * 0.5 ** 3
    assert volume == pytest.approx(truth.info["volume_mm3"], rel=0.03)


def test_kissing_branches_are_separate_by_a_third_of_a_voxel():
    truth = phantom_geometry("kissing", (128, 128, 96), (0.3, 0.3, 0.3))
    assert truth.cycles() == 0 and list(truth.parent) == [-1, 0, 0]
    start, stop = truth.branches[1]
    line = truth.points[start:stop]
    t = np.linspace(0, 1, 400)[:, None, None]
    dense = (line[:-1][None] + t * np.diff(line, axis=0)[None]).reshape(-1, 3)
    radius = truth.info["radius_mm"]
    from_junction = np.linalg.norm(dense - line[0], axis=1) > 4 * radius
    gap = truth.signed_distance(dense[from_junction], branches=[2]) - radius
    assert gap.min() == pytest.approx(0.1, abs=1e-6)
    # and the whole surfaces: the point farthest from both (min of max) is gap / 2 from each
    from scipy.optimize import minimize

    both = lambda x: max(truth.signed_distance(x[None], branches=[1])[0],  # noqa: E731
                         truth.signed_distance(x[None], branches=[2])[0])
    found = minimize(both, dense[from_junction][np.argmin(gap)], method="Nelder-Mead",
                     options={"xatol": 1e-9, "fatol": 1e-11, "maxiter": 4000})
    assert 2 * found.fun == pytest.approx(0.1, abs=1e-5)
    assert 0.1 / 0.3 == pytest.approx(1 / 3)  # a third of the 0.3 mm voxel


def test_straight_tube_is_a_capsule_of_the_curved_tubes_length():
    curved = phantom_geometry("tube", (60, 60, 50), (0.7, 0.7, 1.25))
    straight = phantom_geometry("tube", (60, 60, 50), (0.7, 0.7, 1.25), arc=0)
    a, b = straight.points[0], straight.points[-1]
    assert np.linalg.norm(b - a) == pytest.approx(curved.info["length_mm"], rel=1e-12)
    assert straight.info["volume_mm3"] == pytest.approx(curved.info["volume_mm3"], rel=1e-12)
    r = straight.info["radius_mm"]
    rng = np.random.default_rng(0)
    p = a + rng.uniform(-0.1, 1.1, (2000, 1)) * (b - a) + rng.normal(0, r, (2000, 3))
    np.testing.assert_allclose(straight.signed_distance(p), segment_distance(p, a[None], b[None])[:, 0] - r, atol=1e-12)
    assert phantom_geometry("tube", (60, 60, 50), (0.7, 0.7, 1.25), arc=120).info == curved.info


def test_tree_with_vessels_from_2_to_12_voxels_across():
    spacing = (0.3, 0.3, 0.4)
    truth = phantom_geometry("tree", (128, 128, 96), spacing, seed=1, diameters=(2, 12))
    across = 2 * truth.radius / max(spacing)  # voxels of the coarsest spacing
    assert across.max() == pytest.approx(12, rel=1e-12) and 2 - 1e-12 <= across.min() < 2.1
    assert len(truth.branches) >= 7 and truth.cycles() == 0
    assert truth.info["diameters_voxels"] == [2, 12]
    for n, (start, stop) in enumerate(truth.branches):
        assert np.all(np.diff(truth.radius[start:stop]) <= 0)
        if truth.parent[n] >= 0:
            assert truth.radius[start] < truth.radius[truth.branches[truth.parent[n], 1] - 1]
    truth.centerline_tree()


# ------------------------------------------------------------------------------------ the image

def test_thresholded_tube_matches_the_analytic_volume():
    spacing = (0.7, 0.7, 1.25)
    phantom = make_phantom("tube", (80, 80, 64), spacing, **CLEAN)
    voxel = np.prod(spacing)
    analytic = phantom.truth.info["volume_mm3"]
    assert (phantom.volume.data >= 0.5).sum() * voxel == pytest.approx(analytic, rel=0.03)
    assert phantom.volume.data.sum() * voxel == pytest.approx(analytic, rel=0.01)  # partial volume


def test_partial_volume_is_zero_or_one_away_from_the_surface():
    phantom = make_phantom("tree", (96, 96, 64), (0.5, 0.5, 0.6), seed=1, **CLEAN)
    vol = phantom.volume
    k, j, i = np.indices(vol.shape).reshape(3, -1)
    centres = vol.index_to_physical(np.stack([i, j, k], axis=1).astype(float))
    d = phantom.truth.signed_distance(centres).reshape(vol.shape)
    half = 0.5 * np.linalg.norm(vol.spacing)
    assert np.all(vol.data[d < -half] == 1) and np.all(vol.data[d > half] == 0)
    edge = vol.data[np.abs(d) < 0.05]
    assert 0.3 < edge.mean() < 0.7 and np.all((edge > 0) & (edge < 1))


def test_noise_blur_and_clutter_levels():
    kwargs = dict(kind="tube", shape=(64, 64, 48), spacing=(0.7, 0.7, 1.25), seed=3)
    noisy = make_phantom(noise=0.1, blur=0.0, clutter=0.0, **kwargs).volume.data
    clean = make_phantom(**kwargs, **CLEAN).volume.data
    background = clean == 0
    assert np.std(noisy[background]) == pytest.approx(0.1, rel=0.03)
    blurred = make_phantom(noise=0.0, blur=1.0, clutter=0.0, **kwargs).volume.data
    assert blurred.sum() == pytest.approx(clean.sum(), rel=1e-3)  # blur keeps the total
    assert np.abs(np.diff(blurred, axis=2)).max() < np.abs(np.diff(clean, axis=2)).max()
    cluttered = make_phantom(noise=0.0, blur=0.0, clutter=0.4, **kwargs).volume.data
    assert 0 < cluttered[background].max() <= 0.4


def test_same_seed_same_phantom():
    one = make_phantom("tree", (64, 64, 48), (0.5, 0.5, 0.6), seed=7)
    two = make_phantom("tree", (64, 64, 48), (0.5, 0.5, 0.6), seed=7)
    other = make_phantom("tree", (64, 64, 48), (0.5, 0.5, 0.6), seed=8)
    np.testing.assert_array_equal(one.volume.data, two.volume.data)
    np.testing.assert_array_equal(one.truth.points, two.truth.points)
    assert not np.array_equal(one.truth.points, other.truth.points)
    # noise draws from its own stream: the vessels do not move when the noise changes
    quiet = make_phantom("tree", (64, 64, 48), (0.5, 0.5, 0.6), seed=7, noise=0.2)
    np.testing.assert_array_equal(quiet.truth.points, one.truth.points)


def test_phantom_files_and_truth_round_trip(tmp_path):
    phantom = make_phantom("torus", (48, 48, 40), (0.6, 0.6, 0.8))
    image, truth_file = phantom.write(tmp_path / "ring.nii.gz")
    assert truth_file == tmp_path / "ring.truth.json" == truth_path(image)
    back = read_truth(truth_file)
    np.testing.assert_array_equal(back.points, phantom.truth.points)
    assert back.closed.tolist() == [True] and back.cycles() == 1 and back.info["spacing"] == [0.6, 0.6, 0.8]
    np.testing.assert_allclose(read_volume(image).data, phantom.volume.data)
    assert isinstance(phantom, Phantom) and isinstance(back, PhantomTruth)
    render = render_phantom(back, (48, 48, 40), (0.6, 0.6, 0.8), noise=0.0, blur=0.0, clutter=0.0)
    assert render.data.max() == 1.0


def test_bad_phantom_input(tmp_path):
    with pytest.raises(meshloom.InputError, match="unknown phantom kind 'liver'"):
        make_phantom("liver")
    with pytest.raises(meshloom.InputError, match="phantom kind 'torus' has no parameter 'angle'"):
        make_phantom("torus", (32, 32, 32), angle=30)
    with pytest.raises(meshloom.InputError, match="too small"):
        make_phantom("tree", (8, 64, 64))
    with pytest.raises(meshloom.InputError, match="spacing"):
        make_phantom("tube", (64, 64, 64), (0.5, 0, 0.5))
    with pytest.raises(meshloom.InputError, match="noise"):
        make_phantom("tube", (32, 32, 32), noise=-1)
    with pytest.raises(meshloom.InputError, match="clutter"):
        make_phantom("tube", (32, 32, 32), clutter=1.5)
    (tmp_path / "t.json").write_text("{\"format\": \"other\"}")
    with pytest.raises(meshloom.InputError, match="not a meshloom phantom truth"):
        read_truth(tmp_path / "t.json")
    with pytest.raises(meshloom.InputError, match="not found"):
        read_truth(tmp_path / "none.json")
    truth = phantom_geometry("tube", (32, 32, 32))
    with pytest.raises(meshloom.InputError, match="positive"):
        PhantomTruth(truth.points, -truth.radius, truth.branches, truth.parent, truth.closed)
    write_truth(tmp_path / "ok.json", truth)
    assert read_truth(tmp_path / "ok.json").kind == "tube"
