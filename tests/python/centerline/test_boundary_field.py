"""The vector field on the boundary (7.3.1) from images and surfaces, measured against phantoms
whose geometry is exact: points on the true wall, vectors into the vessel, the vessel's points only,
the ends where the image or the surface cuts the vessel; and every bad input an InputError."""
import importlib.util
from pathlib import Path

import numpy as np
import pytest

import meshloom
from meshloom.centerline.boundary_field import boundary_field, image_boundary_field, surface_boundary_field
from meshloom.examples.centerline_truth import cut_open
from meshloom.examples.phantoms import make_phantom
from meshloom.image import Volume, boundary_points, connected_threshold, cylinder_radius_from_peak
from meshloom.pipeline.vessel_surface import extract_vessel_surface
from meshloom.surface import TriangleSurface, clip_by_plane

_spec = importlib.util.spec_from_file_location("surface_shapes",
                                               Path(__file__).parents[1] / "surface" / "surface_shapes.py")
shapes = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(shapes)


def inward_normal(truth, points, h=1e-4):
    """The true inward unit normal: minus the gradient of the exact signed distance."""
    grad = np.stack([(truth.signed_distance(points + h * e) - truth.signed_distance(points - h * e)) / (2 * h)
                     for e in np.eye(3)], axis=1)
    return -grad / np.linalg.norm(grad, axis=1, keepdims=True)


def axis_distance(truth, point):
    """(distance from ``point`` to the true centerline, the true radius there)."""
    a, b, ra, rb, _ = truth.segments()
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", point - a, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
    d = np.linalg.norm(a + t[:, None] * ab - point, axis=1)
    n = int(np.argmin(d))
    return float(d[n]), float(ra[n] + t[n] * (rb[n] - ra[n]))


def crop(volume: Volume, lo, hi) -> Volume:
    """The sub-image of voxels lo <= (i, j, k) < hi, in place in patient space."""
    lo = np.asarray(lo)
    data = volume.data[lo[2]:hi[2], lo[1]:hi[1], lo[0]:hi[0]]
    return Volume(data, volume.spacing, volume.index_to_physical(lo.astype(float)), volume.direction)


def axis_crossings(truth, plane_point, normal):
    """Where the true centerline crosses a plane away from the branches' rounded tips: (point,
    radius, direction of the axis across the plane toward +normal)."""
    out = []
    for start, stop in truth.branches:
        p, r = truth.points[start:stop], truth.radius[start:stop]
        s = (p - plane_point) @ normal
        for n in np.flatnonzero(np.sign(s[:-1]) != np.sign(s[1:])):
            if min(n, len(p) - 2 - n) < 2:  # within two points of a tip or of a branch point
                continue
            f = s[n] / (s[n] - s[n + 1])
            direction = (p[n + 1] - p[n]) * np.sign(s[n + 1] - s[n])
            out.append((p[n] + f * (p[n + 1] - p[n]), r[n] + f * (r[n + 1] - r[n]),
                        direction / np.linalg.norm(direction)))
    return out


# ------------------------------------------------------------------------------------- from an image

SPACING = (0.3, 0.3, 0.4)


@pytest.fixture(scope="module")
def tube():
    """The curved tube (radius 1.5 mm, 5 voxels) with the image cut across both of its arms."""
    phantom = make_phantom("tube", shape=(96, 96, 64), spacing=SPACING)
    truth = phantom.truth
    x0, x1 = truth.points[25, 0], truth.points[95, 0]
    lo, hi = int(np.ceil(x0 / SPACING[0])), int(x1 / SPACING[0]) + 1
    volume = crop(phantom.volume, (lo, 0, 0), (hi, 96, 64))
    return volume, truth, image_boundary_field(volume, truth.points[60])


@pytest.fixture(scope="module")
def tree():
    """A two-generation tree, the image cut across its root three points below the root's start."""
    phantom = make_phantom("tree", shape=(128, 128, 96), spacing=SPACING, generations=2)
    truth = phantom.truth
    top = int((truth.points[3, 2] - phantom.volume.origin[2]) / SPACING[2])
    volume = crop(phantom.volume, (0, 0, 0), (128, 128, top))
    return volume, truth, image_boundary_field(volume, truth.points[6])


def image_planes(volume: Volume):
    """(point, outward normal) of the six border layers."""
    lo = volume.index_to_physical(np.zeros(3))
    hi = volume.index_to_physical(np.asarray(volume.size, float) - 1)
    return [(lo, -e) for e in np.eye(3)] + [(hi, e) for e in np.eye(3)]


@pytest.mark.parametrize("case", ["tube", "tree"])
def test_image_points_lie_on_the_true_wall_with_vectors_into_the_vessel(case, request):
    volume, truth, field = request.getfixturevalue(case)
    voxel = min(volume.spacing)
    assert len(field) > 500 and field.source == "image" and field.info["bright_vessel"]
    # The points are the magnitude peaks of the blurred walls: a cylinder of radius R blurred by
    # the measured blur peaks where cylinder_radius_from_peak gives R back.
    blur = field.info["blur_mm"]
    assert 0.8 * max(volume.spacing) < blur < 2 * max(volume.spacing)
    axis, radius = np.array([axis_distance(truth, p) for p in field.points]).T
    error = np.abs(cylinder_radius_from_peak(axis, blur) - radius) / voxel
    assert np.median(error) < 0.15 and np.percentile(error, 90) < 0.4
    assert np.allclose(np.linalg.norm(field.inward, axis=1), 1)
    agree = np.einsum("ij,ij->i", field.inward, inward_normal(truth, field.points))
    assert np.mean(agree > 0.9) > 0.95 and np.all(agree > 0)
    assert field.info["gradient_threshold"] > 0


def test_only_the_vessel_is_kept_not_the_clutter(tube):
    volume, truth, field = tube
    # a low gradient threshold finds the background blobs' edges too; none of them is the vessel's
    everything = boundary_points(volume, threshold=0.05)
    far = truth.signed_distance(everything.points) > 3 * max(volume.spacing)
    assert np.count_nonzero(far) > 100  # the clutter is there ...
    field = image_boundary_field(volume, truth.points[60], threshold=0.05)
    assert np.all(np.abs(truth.signed_distance(field.points)) < 1.5 * max(volume.spacing))  # ... and left out
    assert len(field) > 0.9 * len(tube[2])


@pytest.mark.parametrize("case", ["tube", "tree"])
def test_the_ends_are_where_the_vessel_leaves_the_image(case, request):
    volume, truth, field = request.getfixturevalue(case)
    voxel = max(volume.spacing)
    crossings = [c for point, normal in image_planes(volume) for c in axis_crossings(truth, point, normal)]
    assert len(crossings) == {"tube": 2, "tree": 1}[case]
    for point, radius, direction in crossings:
        end = min(field.ends, key=lambda e: np.linalg.norm(e.centre - point))
        assert np.linalg.norm(end.centre - point) < voxel  # within a voxel of the true axis
        assert axis_distance(truth, end.centre)[0] < 0.5 * voxel
        assert end.normal @ direction > 0.95  # along the axis, out of the image
        assert end.radius == pytest.approx(radius, rel=0.1)
        assert len(end.rim) > 5 and np.all(np.abs(truth.signed_distance(field.points[end.rim])) < voxel)
    assert np.allclose(field.root, truth.points[60 if case == "tube" else 6])


def test_a_dark_vessel_on_a_bright_background():
    phantom = make_phantom("tube", shape=(64, 64, 48), spacing=(0.3, 0.3, 0.3), background=1.0, vessel=0.0)
    field = image_boundary_field(phantom.volume, phantom.truth.points[60])
    assert not field.info["bright_vessel"] and field.info["thresholds"][0] is None
    agree = np.einsum("ij,ij->i", field.inward, inward_normal(phantom.truth, field.points))
    assert np.mean(agree > 0.9) > 0.95
    assert field.ends == []  # the tube lies inside the image


def test_seeds_in_voxels_and_a_mask_of_ones_own_give_the_same_field(tube):
    volume, truth, field = tube
    ijk = np.rint(volume.physical_to_index(truth.points[60])).astype(int)
    by_voxel = image_boundary_field(volume, ijk, seeds_in="voxel")
    assert np.array_equal(by_voxel.points, field.points)
    lower = field.info["thresholds"][0]
    mask = connected_threshold(volume, truth.points[60], lower, None)
    clutter = mask.data.copy()
    clutter[:3, :3, :3] = 1  # a separate speck: not the seed's component, so not the vessel
    by_mask = image_boundary_field(volume, truth.points[60], mask=clutter)
    assert np.array_equal(by_mask.points, field.points) and by_mask.info["thresholds"] is None


def test_bad_images_are_refused_with_the_problem_named(tube):
    volume, truth, _ = tube
    with pytest.raises(meshloom.InputError, match="lies outside the image"):
        image_boundary_field(volume, [-50.0, 0.0, 0.0])
    with pytest.raises(meshloom.InputError, match="lies outside the image"):
        image_boundary_field(volume, [0, 0, 64], seeds_in="voxel")
    background = truth.points[60] + [0, 6.0, 0]
    with pytest.raises(meshloom.InputError, match="no vessel at the seed: voxel .* outside the thresholds"):
        image_boundary_field(volume, background, lower=0.5)
    # estimated thresholds around a seed in the background: the region grows through the noise
    with pytest.raises(meshloom.InputError, match="no vessel at the seed: the wall of the region .* shows almost no "
                                                  "edge in the image"):
        image_boundary_field(volume, background)
    flat = np.full((40, 40, 40), 0.2, np.float32)
    flat[18:22, 18:22, :] = 1.0  # a vessel, and the seed in the uniform background around it
    with pytest.raises(meshloom.InputError, match="no vessel at the seed: the region grown from it fills 99 %"):
        image_boundary_field(Volume(flat), [5, 5, 5], seeds_in="voxel", lower=0.1, upper=0.5)
    with pytest.raises(meshloom.InputError, match="the segmentation .* is empty"):
        image_boundary_field(volume, truth.points[60], mask=np.zeros(volume.shape, np.uint8))
    with pytest.raises(meshloom.InputError, match="no vessel at the seed: the mask is 0"):
        image_boundary_field(volume, background, mask=volume.data > 0.5)
    speck = np.zeros((20, 20, 20), np.float32)
    speck[10, 10, 10] = 1.0
    with pytest.raises(meshloom.InputError, match="single voxel"):
        image_boundary_field(Volume(speck), [10, 10, 10], seeds_in="voxel")


@pytest.mark.parametrize("across", [2.0, 3.0])
def test_a_vessel_under_three_voxels_across_is_refused(across):
    tube = make_phantom("tube", shape=(64, 64, 48), spacing=(0.3, 0.3, 0.3), radius=across * 0.15, noise=0.0,
                        clutter=0.0, blur=0.0)
    if across < 3:
        with pytest.raises(meshloom.InputError, match="nowhere 3 voxels across"):
            image_boundary_field(tube.volume, tube.truth.points[60], lower=0.5)
    else:
        assert len(image_boundary_field(tube.volume, tube.truth.points[60], lower=0.5)) > 100


# ------------------------------------------------------------------------------------ from a surface

@pytest.fixture(scope="module")
def tube_surface():
    """Marching Tetrahedra surface of the tube phantom (radius 5 voxels), opened by two planes
    across its axis."""
    phantom = make_phantom("tube", shape=(96, 96, 64), spacing=SPACING)
    truth = phantom.truth
    surface = extract_vessel_surface(phantom.volume, truth.points[60], lower=0.5).surface
    cuts = []
    for n, m in ((20, 19), (100, 101)):
        normal = (truth.points[m] - truth.points[n]) / np.linalg.norm(truth.points[m] - truth.points[n])
        surface = clip_by_plane(surface, truth.points[n], normal)
        cuts.append((truth.points[n], normal))
    return surface, truth, cuts


def test_surface_ends_are_on_the_true_axis_with_the_true_radius(tube_surface):
    surface, truth, cuts = tube_surface
    field = surface_boundary_field(surface)
    assert field.source == "surface" and len(field.ends) == 2 and not field.info["closed"]
    for end in field.ends:
        point, normal = min(cuts, key=lambda c: np.linalg.norm(c[0] - end.centre))
        assert np.linalg.norm(end.centre - point) < 0.05 * truth.radius[0]  # on the true axis
        assert end.normal @ normal > 0.999  # across the vessel, out of it
        assert end.radius == pytest.approx(truth.radius[0], rel=0.04)
        # and exactly the surface's own cross-section: its rim's distance from the true axis
        rim = field.points[end.rim]
        own = np.mean([axis_distance(truth, p)[0] for p in rim])
        assert end.radius == pytest.approx(own, rel=0.01)
    assert np.array_equal(field.root, field.ends[0].centre) and field.ends[0].radius >= field.ends[1].radius


def test_surface_vectors_point_inward_whatever_the_winding(tube_surface):
    surface, truth, _ = tube_surface
    field = surface_boundary_field(surface)
    assert np.array_equal(field.points, surface.points)
    agree = np.einsum("ij,ij->i", field.inward, inward_normal(truth, field.points))
    assert np.mean(agree > 0.9) > 0.95
    inverted = surface_boundary_field(TriangleSurface(surface.points, surface.triangles[:, ::-1]))
    assert np.allclose(inverted.inward, field.inward)
    assert inverted.info["triangles_flipped"] == len(surface.triangles)


def test_a_capped_surface_has_its_caps_as_ends(tube_surface):
    surface, truth, cuts = tube_surface
    plain = surface_boundary_field(surface)
    # close each open end by a fan of cap triangles (patch 1 and 2)
    points, triangles, patch = [surface.points], [surface.triangles], [np.zeros(len(surface.triangles), np.int32)]
    for n, end in enumerate(plain.ends, start=1):
        centre = len(np.vstack(points))
        points.append(end.centre[None])
        rim = end.rim
        triangles.append(np.stack([np.full(len(rim), centre), np.roll(rim, -1), rim], axis=1))
        patch.append(np.full(len(rim), n, np.int32))
    capped = TriangleSurface(np.vstack(points), np.vstack(triangles), np.concatenate(patch))
    assert capped.is_closed_manifold()
    field = surface_boundary_field(capped)
    assert field.info["cap_triangles_removed"] == sum(len(e.rim) for e in plain.ends)
    assert np.allclose([e.centre for e in field.ends], [e.centre for e in plain.ends])
    assert np.allclose(field.inward, plain.inward)


def test_resampled_surface_points_are_on_the_wall_and_keep_the_rims(tube_surface):
    surface, truth, _ = tube_surface
    field = surface_boundary_field(surface, spacing_mm=0.4)
    assert 0.7 < len(field) * 0.4 ** 2 / surface.area() < 1.3  # about one point per 0.4 mm square
    assert np.percentile(np.abs(truth.signed_distance(field.points)), 90) < 0.1
    agree = np.einsum("ij,ij->i", field.inward, inward_normal(truth, field.points))
    assert np.mean(agree > 0.9) > 0.95
    plain = surface_boundary_field(surface)
    for end, same in zip(field.ends, plain.ends):
        assert np.allclose(field.points[end.rim], plain.points[same.rim])


def test_a_tree_surface_opened_at_its_root_and_leaves():
    phantom = make_phantom("tree", shape=(128, 128, 96), spacing=SPACING, generations=2)
    truth = phantom.truth
    surface, cuts = cut_open(extract_vessel_surface(phantom.volume, truth.points[6], lower=0.5).surface, truth, depth=2)
    field = surface_boundary_field(surface)
    assert len(field.ends) == len(cuts) == 3
    for point, normal, r, _ in cuts:
        end = min(field.ends, key=lambda e: np.linalg.norm(e.centre - point))
        assert np.linalg.norm(end.centre - point) < 0.1 * r
        assert end.normal @ normal > 0.99
        own = np.mean([axis_distance(truth, p)[0] for p in field.points[end.rim]])
        assert end.radius == pytest.approx(own, rel=0.01)  # the surface's own cross-section
        # and the truth's as far as the surface has it: Marching Tetrahedra at the 50 % level lies
        # 0.06-0.08 mm inside a blurred vessel 5 voxels across (the leaves here, radius 0.77 mm)
        assert end.radius == pytest.approx(r, rel=0.12)
    root_cut = next(c for c in cuts if c[3] == 0)
    assert np.linalg.norm(field.root - root_cut[0]) < 0.1 * root_cut[2]  # the largest end: the root's


def bad_surfaces():
    tetra_a, ta = shapes.tetrahedron([[0, 0, 0], [10, 0, 0], [0, 10, 0], [0, 0, 10]])
    tetra_b, tb = shapes.tetrahedron([[0, 0, 0], [10, 0, 0], [0, -10, 0], [0, 0, -10]])
    tetra_c, tc = shapes.tetrahedron([[0, 0, 0], [-10, 0, 0], [0, -10, 0], [0, 0, -10]])
    square = np.array([[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]], float)
    cube = shapes.cube()
    points, triangles, _ = shapes.cube_faces(8)
    holed = shapes.merged(points, np.delete(triangles, [5 * 128 + 2 * 27, 5 * 128 + 2 * 27 + 1], axis=0))
    s = shapes.cube(n=2)
    a, b, c = (int(v) for v in s.triangles[0])
    degenerate = TriangleSurface(np.vstack([s.points, (s.points[a] + s.points[b]) / 2]),
                                 np.vstack([s.triangles[1:], [[a, 26, c], [26, b, c], [a, b, 26]]]))
    return {
        "slit": (slit_cube(), "is a crack, not an open end"),
        "small hole": (holed, "too small to be an open end"),
        "non-manifold edge": (shapes.merged(np.vstack([tetra_a, tetra_b]), np.vstack([ta, tb + 4])),
                              "non-manifold edge"),
        "non-manifold vertex": (shapes.merged(np.vstack([tetra_a, tetra_c]), np.vstack([ta, tc + 4])),
                                "non-manifold vertex"),
        "crossing squares": (TriangleSurface(np.vstack([square, square[:, [2, 0, 1]] + [0.3, 0.2, 0.1]]),
                                             [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]), "intersects itself"),
        "metres": (TriangleSurface(cube.points * 1e-3, cube.triangles), "probably in metres"),
        "zero-area triangle": (degenerate, "degenerate \\(zero-area\\) triangle"),
        "saddle end": (shapes.cylinder(along=5, lift=lambda t: 1.5 * np.cos(2 * t)), "is not planar"),
    }


def slit_cube() -> TriangleSurface:
    """The cube with a slit of four edges in its top face (the triangles on one side get their
    own copies of the three vertices inside the slit)."""
    s = shapes.cube()
    p, tri = s.points, s.triangles.copy()
    inner = np.flatnonzero((np.abs(p[:, 2] - 5) < 1e-9) & (np.abs(p[:, 1]) < 1e-9) & (np.abs(p[:, 0]) < 2.0))
    copies = {int(v): len(p) + n for n, v in enumerate(inner)}
    top = np.all(np.abs(p[tri][:, :, 2] - 5) < 1e-9, axis=1) & (p[tri].mean(axis=1)[:, 1] > 0)
    for f in np.flatnonzero(top):
        tri[f] = [copies.get(int(v), int(v)) for v in tri[f]]
    return TriangleSurface(np.vstack([p, p[inner]]), tri)


@pytest.mark.parametrize("name", list(bad_surfaces()))
def test_bad_surfaces_are_refused_with_the_problem_named(name):
    surface, message = bad_surfaces()[name]
    with pytest.raises(meshloom.InputError, match=message):
        surface_boundary_field(surface)


def test_only_the_largest_piece_of_a_surface_is_the_vessel(tube_surface):
    surface, truth, _ = tube_surface
    speck = shapes.cube(n=2, size=1.0)
    both = shapes.union(surface, TriangleSurface(speck.points + [0, 0, -10.0], speck.triangles))
    field = surface_boundary_field(both)
    assert field.info["components_dropped"] == 1
    assert np.array_equal(field.points, surface_boundary_field(surface).points)


def test_a_surface_in_metres_is_read_with_units_m():
    cube = shapes.cube()
    in_metres = surface_boundary_field(TriangleSurface(cube.points * 1e-3, cube.triangles), units="m")
    in_mm = surface_boundary_field(cube)
    assert np.allclose(in_metres.points, in_mm.points) and np.allclose(in_metres.inward, in_mm.inward)
    assert in_mm.root is None and in_mm.ends == [] and in_mm.info["closed"]
    top = int(np.argmin(np.linalg.norm(in_mm.points - [0, 0, 5], axis=1)))  # the middle of the top face
    assert np.allclose(in_mm.inward[top], [0, 0, -1])


def test_boundary_field_takes_either_source(tube):
    volume, truth, field = tube
    assert np.array_equal(boundary_field(volume, truth.points[60]).points, field.points)
    assert boundary_field(shapes.cube()).source == "surface"
    with pytest.raises(meshloom.InputError, match="needs a seed"):
        boundary_field(volume)
    with pytest.raises(meshloom.InputError, match="takes no seed"):
        boundary_field(shapes.cube(), [0, 0, 0])
    with pytest.raises(meshloom.InputError, match="expected a meshloom.image.Volume"):
        boundary_field(np.zeros((4, 4, 4)), [0, 0, 0])
