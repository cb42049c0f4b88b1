"""Image to vessel surface: segmentation + loop removal + Marching Tetrahedra of the image inside
the mask. Topology (closed, manifold, oriented, Euler characteristic, components), volume and
distance to the phantom's exact surface; bad input (the command: tests/python/cli/test_image_cli.py)."""
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

import meshloom
from meshloom.examples.phantoms import make_phantom
from meshloom.image import Volume, marching_tetrahedra, remove_diagonal_contacts
from meshloom.pipeline.vessel_surface import extract_vessel_surface, mask_field

SHAPE, SPACING = (128, 128, 96), (0.3, 0.3, 0.4)  # tube radius 2.3 mm, 7.6 voxels


@pytest.fixture(scope="module")
def tube():
    return make_phantom("tube", SHAPE, SPACING)


def assert_watertight(surface):
    assert surface.is_closed_manifold()
    assert surface.is_consistently_oriented()
    assert surface.volume() > 0  # outward normals


def test_tube_surface_is_a_closed_genus_0_tube_near_the_exact_wall(tube):
    result = extract_vessel_surface(tube.volume, tube.truth.seed_point, remove_loops=False, truth=tube.truth,
                                    smoothing_mm=0)
    s = result.surface
    assert_watertight(s)
    assert s.euler_characteristic() == 2 and s.genus() == 0 and s.components().max() == 0
    # The bound: RMS distance of the vertices to the exact surface <= 0.15 voxel.
    distance = np.abs(tube.truth.signed_distance(s.points))
    assert np.sqrt(np.mean(distance ** 2)) <= 0.15 * min(SPACING)
    assert result.truth_distance["rms_mm"] == pytest.approx(np.sqrt(np.mean(distance ** 2)))
    # The enclosed volume agrees with the mask's voxel count to a few per cent.
    mask_volume = np.count_nonzero(result.mask.data) * np.prod(SPACING)
    assert s.volume() == pytest.approx(mask_volume, rel=0.03)
    report = result.report()
    assert report["genus"] == 0 and report["closed_manifold"] and report["loops"] is None
    json.dumps(report)  # JSON-able


def test_smoothing_lowers_the_vertex_noise_on_a_noisy_tube(tube):
    plain = extract_vessel_surface(tube.volume, tube.truth.seed_point, remove_loops=False, truth=tube.truth,
                                   smoothing_mm=0)
    smooth = extract_vessel_surface(tube.volume, tube.truth.seed_point, remove_loops=False, truth=tube.truth)
    assert smooth.surface.genus() == 0
    assert smooth.truth_distance["rms_mm"] < plain.truth_distance["rms_mm"]


def test_kissing_branches_come_out_as_a_tree():
    ph = make_phantom("kissing", (80, 88, 64), (0.3, 0.3, 0.4))
    kept = extract_vessel_surface(ph.volume, ph.truth.seed_point, remove_loops=False)
    assert kept.surface.genus() >= 1  # the third-of-a-voxel gap is bridged by the segmentation
    cut = extract_vessel_surface(ph.volume, ph.truth.seed_point, truth=ph.truth)
    s = cut.surface
    assert_watertight(s)
    assert s.genus() == 0 and s.components().max() == 0
    report = cut.report()
    assert report["genus"] == 0 and len(report["loops"]["loops"]) >= 1


def test_torus_ring_is_kept_when_asked():
    ph = make_phantom("torus", (72, 72, 48), (0.4, 0.4, 0.5))
    ring = extract_vessel_surface(ph.volume, ph.truth.seed_point, keep_rings=True)
    assert ring.surface.genus() == 1 and ring.surface.euler_characteristic() == 0
    tree = extract_vessel_surface(ph.volume, ph.truth.seed_point)
    assert tree.surface.genus() == 0


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.floats(0.2, 0.6))
def test_mask_field_gives_the_masks_topology_with_image_positions(seed, fill):
    """{field >= iso} is exactly the mask, so the surface has its face components; its vertices
    lie where the image crosses iso on mask/background edges."""
    rng = np.random.default_rng(seed)
    mask = ndimage.binary_opening(rng.random((10, 11, 12)) < fill)
    mask, _ = remove_diagonal_contacts(mask)
    if not mask.any():
        return
    image = rng.random(mask.shape).astype(np.float32)
    iso = 0.5
    field = mask_field(Volume(image), Volume(mask), iso)
    assert np.array_equal(field >= iso, mask.astype(bool))
    surface = marching_tetrahedra(field, iso)
    assert surface.is_closed_manifold() and surface.is_consistently_oriented()
    assert surface.components().max() + 1 == ndimage.label(mask)[1]


def test_dark_vessels_use_the_upper_threshold():
    ph = make_phantom("tube", (64, 64, 48), (0.4, 0.4, 0.5), noise=0.02)
    dark = ph.volume.with_data(1.0 - np.asarray(ph.volume.data))
    result = extract_vessel_surface(dark, ph.truth.seed_point, lower=None, upper=0.5, remove_loops=False)
    assert result.iso == 0.5 and result.surface.genus() == 0
    assert_watertight(result.surface)


def test_a_band_of_thresholds_finds_the_vessels_side():
    ph = make_phantom("tube", (64, 64, 48), (0.4, 0.4, 0.5), noise=0.02)
    dark = ph.volume.with_data(1.0 - np.asarray(ph.volume.data))
    # Both thresholds given: the wall is at the threshold between the vessel and its surroundings.
    result = extract_vessel_surface(dark, ph.truth.seed_point, lower=-0.5, upper=0.5, remove_loops=False,
                                    truth=ph.truth)
    assert result.iso == 0.5
    bright = extract_vessel_surface(ph.volume, ph.truth.seed_point, lower=0.5, upper=1.5, remove_loops=False,
                                    truth=ph.truth)
    assert bright.iso == 0.5
    assert result.truth_distance["rms_mm"] == pytest.approx(bright.truth_distance["rms_mm"], rel=0.2)


def test_report_is_strict_json_with_unbounded_thresholds(tube):
    result = extract_vessel_surface(tube.volume, tube.truth.seed_point, remove_loops=False)
    report = result.report()
    assert report["thresholds"][1] is None and report["thresholds"][0] == pytest.approx(result.iso)
    json.loads(json.dumps(report, allow_nan=False))


def test_bad_input(tube):
    with pytest.raises(meshloom.InputError, match="Volume"):
        extract_vessel_surface(np.zeros((4, 4, 4)), (0, 0, 0))
    with pytest.raises(meshloom.InputError, match="smoothing_mm"):
        extract_vessel_surface(tube.volume, tube.truth.seed_point, smoothing_mm=-1, remove_loops=False)
    with pytest.raises(meshloom.InputError, match="outside"):
        extract_vessel_surface(tube.volume, (1e4, 0, 0))
    with pytest.raises(meshloom.InputError, match="empty"):
        mask_field(tube.volume, tube.volume.with_data(np.zeros(tube.volume.shape, np.uint8)), 0.5)
    with pytest.raises(meshloom.InputError, match="shape"):
        mask_field(tube.volume, Volume(np.ones((3, 3, 3), np.uint8)), 0.5)
