"""The radii of an image's centerlines (meshloom.centerline.image_radii): the smoothed intensity at a
point exactly; the two blur models on the tree phantom, whose vessels run from 2.7 to 15 voxels
across, against its exact radii (the issue's targets as properties); and when the centre model
cannot be used."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meshloom.centerline import CenterlineTree, boundary_field, extract_from_field, extract_from_points
from meshloom.centerline.image_radii import RADIUS_FLOOR, centre_intensity, image_radii
from meshloom.examples.centerline_truth import compare_centerlines
from meshloom.examples.phantoms import make_phantom
from meshloom.image import Volume, cylinder_radius_from_peak


@settings(max_examples=25, deadline=None)
@given(slope=st.tuples(*[st.floats(-2, 2)] * 3), at=st.tuples(*[st.floats(8.0, 12.0)] * 3),
       sigma=st.floats(0.3, 1.2))
def test_the_smoothed_intensity_of_a_linear_ramp_is_the_ramp(slope, at, sigma):
    k, j, i = np.meshgrid(np.arange(30), np.arange(32), np.arange(34), indexing="ij")
    spacing = (0.7, 0.7, 0.9)
    x = np.stack([i * spacing[0], j * spacing[1], k * spacing[2]], axis=-1)
    volume = Volume((x @ np.asarray(slope) + 3.0).astype(np.float64), spacing=spacing)
    value = centre_intensity(volume, np.array([at]), sigma)
    # a Gaussian's weights are symmetric about the point on the lattice up to the lattice's phase:
    # the weighted mean of a linear function is the value at the weights' centroid, within a
    # fraction of a voxel of the point; exact for a constant
    assert value[0] == pytest.approx(np.dot(at, slope) + 3.0, abs=0.05 * np.abs(slope).sum() + 1e-9)
    flat = Volume(np.full((30, 32, 34), 2.5), spacing=spacing)
    assert centre_intensity(flat, np.array([at]), sigma)[0] == pytest.approx(2.5, rel=1e-12)


def test_the_tree_phantom_radii_meet_the_targets_in_every_size():
    phantom = make_phantom("tree")
    field = boundary_field(phantom.volume, [phantom.truth.seed_point], progress=False)
    raw = extract_from_points(field.points, field.inward, root=field.root, progress=False)  # peak radii
    blur, voxel = field.info["blur_mm"], min(phantom.volume.spacing)

    def errors(radius):
        tree = CenterlineTree(raw.points, radius, raw.branches, raw.parent)
        found = compare_centerlines(phantom.truth, tree, voxel)["radius_error"]
        return found["at_least_6_voxels_across"], found["under_6_voxels_across"]

    both, model = image_radii(raw.points, raw.radius, blur, field.image, field.info["filter_sigma_mm"],
                              field.info["background"])
    assert model["centre_model"] and model["plateau"] == pytest.approx(1.0, abs=0.01)  # the phantom's vessel
    wide, thin = errors(both)
    assert wide["count"] > 100 and thin["count"] > 100
    assert abs(wide["mean_percent"]) <= 0.5 and wide["rms_percent"] <= 1.0
    assert abs(thin["mean_percent"]) <= 3.0 and thin["rms_percent"] <= 4.0
    # the peaks alone overstate the vessels under 6 voxels across: the centre model meets the target
    peaks_only, _ = image_radii(raw.points, raw.radius, blur)
    assert errors(peaks_only)[1]["mean_percent"] > 6.0
    # and extract does just this
    tree = extract_from_field(field, progress=False)
    np.testing.assert_allclose(tree.radius[:len(both)], both)


def test_without_a_wide_vessel_or_an_image_only_the_peak_model_is_used():
    blur = 0.5
    peaks = np.array([0.6, 0.8, 1.5, 3.0])
    points = np.zeros((4, 3))
    alone, info = image_radii(points, peaks, blur)
    assert not info["centre_model"]
    np.testing.assert_allclose(alone, np.maximum(cylinder_radius_from_peak(peaks, blur), RADIUS_FLOOR * blur))
    volume = Volume(np.zeros((10, 10, 10)), spacing=(0.3, 0.3, 0.3))
    same, info = image_radii(points, peaks, blur, volume, 0.3, 0.0)
    assert "plateau intensity is not known" in info["why_not_centre_model"]
    np.testing.assert_array_equal(same, alone)
    # a peak within one blur of the line: thinner than the image resolves, floored
    floored, info = image_radii(points[:1], np.array([0.4]), blur)
    assert floored[0] == RADIUS_FLOOR * blur and info["floored"] == 1
