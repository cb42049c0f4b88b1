"""The junction, tapered and aneurysm phantoms (issue 15's cases): each renders with a valid truth on
anisotropic voxels and 10 % noise, its surface distance is the exact one of the convex hull of two
balls, its radii and angles are the requested ones to rounding, the aneurysm sac sits on the apex
clear of the axes with the volume the truth gives, and bad parameters are InputErrors naming them."""
import math

import numpy as np
import pytest

import meshloom
from meshloom.examples.phantoms import KINDS, PARAMETERS, PhantomTruth, Sac, make_phantom, phantom_geometry, \
    read_truth

NEW = ("y", "trifurcation", "tapered", "aneurysm")
SHAPE, SPACING = (64, 56, 48), (0.3, 0.35, 0.45)  # anisotropic
CLEAN = {"noise": 0.0, "blur": 0.0, "clutter": 0.0}


def hull_distance(p, c0, c1, r0, r1):
    """Signed distance to the convex hull of the balls (c0, r0) and (c1, r1), from its support
    function h(n) = max(n.c0 + r0, n.c1 + r1): sd(p) = max over unit n of n.p - h(n), attained at the
    direction to either centre when that ball supports it there, or on the tangent cone."""
    length = np.linalg.norm(c1 - c0)
    e, k = (c1 - c0) / length, (r0 - r1) / length
    v0, v1 = p - c0, p - c1
    d0, d1 = np.linalg.norm(v0, axis=1), np.linalg.norm(v1, axis=1)
    perp = v0 - (v0 @ e)[:, None] * e
    n = k * e + math.sqrt(1 - k * k) * perp / np.linalg.norm(perp, axis=1)[:, None]
    side = np.einsum("ni,ni->n", n, v0) - r0
    cap0 = np.where(v0 @ e <= k * d0, d0 - r0, -np.inf)
    cap1 = np.where(v1 @ e >= k * d1, d1 - r1, -np.inf)
    return np.maximum(side, np.maximum(cap0, cap1))


def angle(u, v):
    return math.degrees(math.atan2(np.linalg.norm(np.cross(u, v)), np.dot(u, v)))


def test_kinds_and_parameters_are_listed():
    assert set(NEW) <= set(KINDS) and set(KINDS) == set(PARAMETERS)


@pytest.mark.parametrize("kind", NEW)
def test_each_kind_renders_with_a_valid_truth(kind, tmp_path):
    phantom = make_phantom(kind, SHAPE, SPACING, noise=0.1, blur=0.3, seed=4)
    truth, volume = phantom.truth, phantom.volume
    assert volume.shape == SHAPE[::-1] and np.all(np.isfinite(volume.data))
    # the truth validates again from its arrays, is a tree, and fits the box with a margin
    again = PhantomTruth(truth.points, truth.radius, truth.branches, truth.parent, truth.closed, truth.kind,
                         truth.info, truth.sacs)
    assert again.cycles() == 0 and (truth.parent < 0).sum() == 1
    top = (np.array(SHAPE) - 1) * SPACING
    assert np.all(truth.points - truth.radius[:, None] >= 0) and np.all(truth.points + truth.radius[:, None] <= top)
    for sac in truth.sacs:
        lo, hi = sac.bounds()
        assert np.all(lo >= 0) and np.all(hi <= top)
    assert truth.signed_distance(truth.seed_point[None])[0] < 0
    # the vessel is bright in the noisy image (10 % of the contrast), the background dark
    k, j, i = np.indices(volume.shape).reshape(3, -1)
    d = truth.signed_distance(volume.index_to_physical(np.stack([i, j, k], axis=1).astype(float)))
    assert volume.data.reshape(-1)[d < -0.5].mean() > 0.9 and volume.data.reshape(-1)[d > 1.5].mean() < 0.3
    # files: the sacs and the info survive the round trip
    _, path = phantom.write(tmp_path / f"{kind}.nii.gz")
    back = read_truth(path)
    np.testing.assert_array_equal(back.points, truth.points)
    assert len(back.sacs) == len(truth.sacs) and back.kind == kind
    for a, b in zip(back.sacs, truth.sacs):
        np.testing.assert_array_equal(a.centre, b.centre)
        assert (a.radius, a.half_length) == (b.radius, b.half_length)
    p = np.random.default_rng(0).uniform(0, top, (500, 3))
    np.testing.assert_array_equal(back.signed_distance(p), truth.signed_distance(p))


@pytest.mark.parametrize("kind", NEW)
def test_same_seed_same_phantom(kind):
    one = make_phantom(kind, SHAPE, SPACING, seed=7)
    two = make_phantom(kind, SHAPE, SPACING, seed=7)
    other = make_phantom(kind, SHAPE, SPACING, seed=8)
    np.testing.assert_array_equal(one.volume.data, two.volume.data)
    np.testing.assert_array_equal(one.truth.points, other.truth.points)  # the seed moves clutter and noise only
    assert not np.array_equal(one.volume.data, other.volume.data)


@pytest.mark.parametrize("kwargs", [{}, {"radius_end": 0.3}, {"radius": 1.8, "radius_end": 1.8}])
def test_straight_tapered_tube_is_one_exact_round_cone(kwargs):
    truth = phantom_geometry("tapered", SHAPE, SPACING, **kwargs)
    c0, c1, r0, r1 = truth.points[0], truth.points[-1], truth.radius[0], truth.radius[-1]
    rng = np.random.default_rng(1)
    s = rng.uniform(-0.2, 1.2, 4000)
    p = c0 + s[:, None] * (c1 - c0) + rng.normal(0, r0, (4000, 3))
    expected = hull_distance(p, c0, c1, r0, r1)
    assert np.any(expected < 0) and np.any(expected > 0)
    np.testing.assert_allclose(truth.signed_distance(p), expected, atol=1e-11)  # inside and outside


def test_tapered_radius_is_linear_in_arc_length():
    for bend in (0.0, 75.0):
        truth = phantom_geometry("tapered", SHAPE, SPACING, radius=1.2, radius_end=0.5, bend=bend)
        arc = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(truth.points, axis=0), axis=1))])
        np.testing.assert_allclose(truth.radius, 1.2 + (0.5 - 1.2) * arc / arc[-1], rtol=0, atol=1e-12)
        assert truth.info["slope"] == pytest.approx((0.5 - 1.2) / arc[-1], rel=1e-12)
        tangents = np.diff(truth.points, axis=0)
        assert angle(tangents[0], tangents[-1]) * len(tangents) / (len(tangents) - 1) == pytest.approx(bend, abs=1e-9)


def test_tapered_tube_image_holds_the_analytic_volume():
    phantom = make_phantom("tapered", (72, 64, 56), (0.4, 0.4, 0.5), **CLEAN)
    voxel = 0.4 * 0.4 * 0.5
    assert phantom.volume.data.sum() * voxel == pytest.approx(phantom.truth.info["volume_mm3"], rel=0.01)


@pytest.mark.parametrize("angle_deg, asymmetry", [(30, 1.0), (60, 1.0), (60, 0.6), (90, 0.8), (150, 0.55), (179, 1.0)])
def test_y_angle_and_murray_radii(angle_deg, asymmetry):
    truth = phantom_geometry("y", SHAPE, SPACING, angle=angle_deg, asymmetry=asymmetry)
    (bp,) = truth.branch_points()
    assert bp.daughters == (1, 2)
    assert bp.daughter_angles[0, 1] == pytest.approx(angle_deg, abs=1e-9)
    r0 = truth.radius[truth.branches[0, 1] - 1]
    r1, r2 = (truth.radius[truth.branches[d, 0]] for d in (1, 2))
    assert r1 ** 3 + r2 ** 3 == pytest.approx(r0 ** 3, rel=1e-12) and r2 / r1 == pytest.approx(asymmetry, rel=1e-12)
    b1, b2 = np.radians(bp.parent_angles)
    assert np.degrees(b1 + b2) == pytest.approx(angle_deg, abs=1e-9)  # planar: the parent lies between them
    assert r1 ** 2 * math.sin(b1) == pytest.approx(r2 ** 2 * math.sin(b2), rel=1e-9)
    np.testing.assert_allclose(truth.info["parent_angles_degrees"], bp.parent_angles, atol=1e-9)
    for n in range(3):  # straight branches of constant radius
        line = truth.points[slice(*truth.branches[n])]
        assert np.ptp(truth.radius[slice(*truth.branches[n])]) == 0
        assert np.abs(np.cross(np.diff(line, axis=0), line[-1] - line[0])).max() < 1e-12
    assert not np.allclose(np.abs(bp.parent_direction), [0, 0, 1])  # tilted off the grid


def test_y_with_given_radii():
    truth = phantom_geometry("y", SHAPE, SPACING, radius=1.0, radii=(0.9, 0.5), angle=70)
    (bp,) = truth.branch_points()
    assert [truth.radius[truth.branches[d, 0]] for d in (1, 2)] == [0.9, 0.5]
    assert bp.daughter_angles[0, 1] == pytest.approx(70, abs=1e-9) and not truth.info["murray"]


@pytest.mark.parametrize("angle_deg", [40, 60, 120])
def test_trifurcation_has_one_branch_point_with_three_daughters(angle_deg):
    truth = phantom_geometry("trifurcation", SHAPE, SPACING, angle=angle_deg)
    (bp,) = truth.branch_points()
    assert bp.daughters == (1, 2, 3) and list(truth.parent) == [-1, 0, 0, 0]
    off = ~np.eye(3, dtype=bool)
    np.testing.assert_allclose(bp.daughter_angles[off], angle_deg, atol=1e-9)
    np.testing.assert_allclose(bp.parent_angles, bp.parent_angles[0], atol=1e-9)  # evenly spread
    r0 = truth.radius[truth.branches[0, 1] - 1]
    radii = truth.radius[truth.branches[1:, 0]]
    assert (radii ** 3).sum() == pytest.approx(r0 ** 3, rel=1e-12)
    tree = truth.centerline_tree()
    assert len(tree.branch_points) == 1 and tree.branch_points[0].daughters == (1, 2, 3)
    assert tree.branch_points[0].point == bp.point


def test_aneurysm_sac_is_on_the_apex_and_clear_of_the_axes():
    truth = phantom_geometry("aneurysm", SHAPE, SPACING)
    (sac,) = truth.sacs
    info = truth.info["aneurysm"]
    (bp,) = truth.branch_points()
    np.testing.assert_allclose(info["centre_mm"], sac.centre)
    np.testing.assert_allclose(info["axis"], sac.axis)
    # the apex is where the daughters' bisector from the branch point leaves the vessels
    apex = np.array(info["apex_mm"])
    bisector = bp.daughter_directions.sum(axis=0)
    bisector /= np.linalg.norm(bisector)
    np.testing.assert_allclose(np.cross(apex - bp.position, bisector), 0, atol=1e-12)
    assert truth.signed_distance(apex[None], branches=[0, 1, 2])[0] == pytest.approx(0, abs=1e-12)
    assert truth.signed_distance((apex - 1e-3 * bisector)[None], branches=[0, 1, 2])[0] < 0
    # the sac holds the apex, its axis along the bisector, its centre sac_offset half-lengths beyond it
    np.testing.assert_allclose(sac.axis, bisector, atol=1e-12)
    np.testing.assert_allclose(sac.centre, apex + info["offset"] * sac.half_length * bisector, atol=1e-12)
    assert sac.signed_distance(apex)[()] < 0 and sac.radius == pytest.approx(1.5 * bp.radius)
    # the branch point and every axis stay outside the sac: the centerlines pass it
    t = np.linspace(0, 1, 400)[None, :, None]
    axes = np.vstack([(line[:-1, None] + t * np.diff(line, axis=0)[:, None]).reshape(-1, 3)
                      for line in (truth.points[slice(*b)] for b in truth.branches)])
    clearance = sac.signed_distance(axes).min()
    assert clearance > 0 and clearance == pytest.approx(info["axis_clearance_mm"], abs=1e-4)
    assert sac.signed_distance(bp.position) > 0
    # the sac's volume, counted on a fine grid, is the truth's
    lo, hi = sac.bounds()
    h = sac.radius / 40
    grid = np.stack(np.meshgrid(*[np.arange(a, b, h) + h / 2 for a, b in zip(lo, hi)], indexing="ij"), -1)
    counted = (sac.signed_distance(grid) < 0).sum() * h ** 3
    assert counted == pytest.approx(info["volume_mm3"], rel=3e-3)
    assert info["volume_mm3"] == pytest.approx(4 / 3 * math.pi * sac.radius ** 3, rel=1e-12)


def test_aneurysm_image_shows_the_sac():
    phantom = make_phantom("aneurysm", SHAPE, SPACING, **CLEAN)
    (sac,) = phantom.truth.sacs
    i, j, k = np.round((sac.centre - phantom.volume.origin) / SPACING).astype(int)
    assert phantom.volume.data[k, j, i] == 1.0
    assert phantom.truth.signed_distance(sac.centre[None])[0] == pytest.approx(-sac.radius, abs=1e-12)


def test_spheroid_sac_distance_is_exact():
    rng = np.random.default_rng(2)
    for radius, half in ((1.0, 1.7), (1.5, 0.6)):
        sac = Sac([1.0, 2.0, 3.0], [1.0, 1.0, 0.3], radius, half)
        p = sac.centre + np.vstack([rng.normal(0, 1.2, (600, 3)), [0, 0, 0], 0.3 * sac.axis, 2.5 * sac.axis,
                                    np.cross(sac.axis, [0, 0, 1]) * 0.2])
        v = p - sac.centre
        z = v @ sac.axis
        rho = np.linalg.norm(v - z[:, None] * sac.axis, axis=1)
        # independent: the nearest point of the meridian ellipse, by sampling and then golden-section search
        def squared(th):  # squared distance from each point to the ellipse point at angle th (per point)
            return (z - half * np.cos(th)) ** 2 + (rho - radius * np.sin(th)) ** 2

        theta = np.linspace(0, np.pi, 2001)
        best = theta[np.argmin([squared(th) for th in theta], axis=0)]
        a, b = best - np.pi / 2000, best + np.pi / 2000
        g = (math.sqrt(5) - 1) / 2
        for _ in range(80):
            c, d = b - g * (b - a), a + g * (b - a)
            closer = squared(c) < squared(d)
            a, b = np.where(closer, a, c), np.where(closer, d, b)
        nearest = np.sqrt(squared((a + b) / 2))
        inside = (z / half) ** 2 + (rho / radius) ** 2 < 1
        np.testing.assert_allclose(sac.signed_distance(p), np.where(inside, -nearest, nearest), atol=1e-9)
        assert sac.volume == pytest.approx(4 / 3 * math.pi * radius ** 2 * half)


def test_bad_parameters_name_the_problem():
    cases = [
        (("y",), {"angle": 0}, "angle must be in \\(0, 180\\) degrees"),
        (("y",), {"angle": 180}, "angle must be in \\(0, 180\\)"),
        (("aneurysm",), {"angle": 200}, "angle"),
        (("trifurcation",), {"angle": 130}, "angle must be in \\(0, 120\\]"),
        (("y",), {"radius": 4.0}, "radii do not fit the box"),
        (("trifurcation",), {"radii": (3.0, 3.0, 3.0)}, "radii do not fit the box"),
        (("tapered",), {"radius": 6.0}, "radii do not fit the box"),
        (("tapered",), {"radius": 1.0, "radius_end": 1.5}, "negative taper"),
        (("tapered",), {"radius_end": -1}, "radius_end must be positive"),
        (("tapered",), {"radius_end": 0}, "radius_end must be positive"),
        (("aneurysm",), {"sac_radius": 0}, "sac_radius must be positive"),
        (("tapered",), {"bend": 200}, "bend must be in \\[0, 180\\]"),
        (("y",), {"asymmetry": 0}, "asymmetry"),
        (("y",), {"asymmetry": 1.5}, "asymmetry"),
        (("y",), {"radii": (1.0,)}, "radii must be 2 positive daughter radii"),
        (("trifurcation",), {"radii": (1.0, -1.0, 1.0)}, "radii must be 3 positive"),
        (("y",), {"sac_radius": 1.0}, "phantom kind 'y' has no parameter 'sac_radius'"),
        (("aneurysm",), {"sac_offset": 1.0}, "sac_offset must be in \\[0, 1\\)"),
        (("aneurysm",), {"angle": 40, "sac_radius": 2.0}, "sac .* reaches the vessels' axes"),
        (("aneurysm",), {"sac_elongation": 0}, "sac_elongation must be positive"),
        (("tube",), {"arc": 270}, "arc must be in \\[0, 180\\]"),
        (("tube",), {"radius": 8.0}, "radii do not fit the box|folds"),
        (("tree",), {"diameters": (12, 2)}, "diameters must be 0 < smallest <= largest"),
        (("tree",), {"diameters": (2, 12), "radius": 1.0}, "radius or its diameters, not both"),
        (("tree",), {"radius": 5.0}, "radii do not fit the box"),
        (("y",), {"tilt": float("nan")}, "tilt"),
    ]
    for args, kwargs, message in cases:
        with pytest.raises(meshloom.InputError, match=message):
            phantom_geometry(*args, SHAPE, SPACING, **kwargs)


def test_the_phantom_command_makes_every_kind(tmp_path, capsys):
    from meshloom.cli import main

    for kind in KINDS:
        assert main(["phantom", "--kind", kind, "--shape", "48", "44", "40", "--spacing", "0.4", "0.45", "0.5",
                     "-o", str(tmp_path / f"{kind}.nii.gz")]) == 0
        assert read_truth(tmp_path / f"{kind}.truth.json").kind == kind
    assert "seed point in the root vessel" in capsys.readouterr().out
