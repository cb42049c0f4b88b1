"""meshloom.centerline.extract on its two sources, the whole of 7.3 up to the tree: an image with a
seed and a surface with open ends, against phantoms with exact axes; the open ends' centres as the
branch ends (no picking); and the bad inputs of the front door."""
import dataclasses

import numpy as np
import pytest

import meshloom
from meshloom.centerline import BoundaryField, CenterlineTree, extract, extract_from_field
from meshloom.centerline.extract import END_REACH, _join_ends
from meshloom.examples.centerline_truth import compare_centerlines, cut_open
from meshloom.examples.phantoms import make_phantom
from meshloom.pipeline.vessel_surface import extract_vessel_surface
from meshloom.surface import TriangleSurface

SPACING = (0.3, 0.3, 0.4)


@pytest.fixture(scope="module")
def tree_phantom():
    return make_phantom("tree", shape=(128, 128, 96), spacing=SPACING, generations=2)


@pytest.fixture(scope="module")
def opened_surface(tree_phantom):
    """The tree phantom's Marching Tetrahedra surface cut open across its root and its two leaves,
    with the cut planes (point, outward normal, true radius)."""
    truth = tree_phantom.truth
    surface = extract_vessel_surface(tree_phantom.volume, truth.points[6], lower=0.5).surface
    return cut_open(surface, truth, depth=2)


def test_a_surface_with_open_ends_has_them_as_its_branch_ends(tree_phantom, opened_surface):
    surface, cuts = opened_surface
    tree = extract(surface, progress=False)
    assert isinstance(tree, CenterlineTree)
    assert len(tree.branches) == 3 and len(tree.branch_points) == 1 and len(tree.end_points) == 3
    ends = tree.info["ends"]
    assert len(ends) == 3 and all(e["joined"] for e in ends)
    for point, _, r, _ in cuts:  # each cut's centre is a tree end, on the true axis
        nearest = np.min(np.linalg.norm(tree.points[tree.end_points] - point, axis=1))
        assert nearest < 0.15 * r
    root_cut = cuts[0]  # the truth's root is the thickest cut: the tree's root
    assert np.linalg.norm(tree.points[tree.branches[tree.root][0]] - root_cut[0]) < 0.15 * root_cut[2]
    score = compare_centerlines(tree_phantom.truth, tree, float(np.mean(SPACING)))
    assert score["axis_distance_voxel"]["mean"] < 0.2 and score["axis_distance_voxel"]["p95"] < 0.4
    assert score["branch_points"]["matched"] == 1 and score["branch_points"]["spurious"] == 0
    # Marching Tetrahedra at the half level lies inside the blurred wall: the radii follow the
    # surface (a few per cent under the truth), not the truth
    assert -10 < score["radius_error"]["all"]["mean_percent"] < 0


def test_an_image_with_a_seed_gives_the_tree_on_its_axes(tree_phantom):
    truth = tree_phantom.truth
    tree = extract(tree_phantom.volume, [truth.points[6]], lower=0.5, progress=False)
    assert len(tree.branch_points) == 1 and len(tree.branches) == 3
    score = compare_centerlines(truth, tree, float(np.mean(SPACING)))
    assert score["axis_distance_voxel"]["mean"] < 0.15
    assert score["branch_points"]["matched"] == 1 and score["branch_points"]["spurious"] == 0
    assert abs(score["radius_error"]["all"]["mean_percent"]) < 5
    assert tree.info["boundary_field"]["source"] == "image"
    # voxel seeds reach the same field
    seed_voxel = np.round(tree_phantom.volume.physical_to_index(truth.points[6])).astype(int)
    again = extract(tree_phantom.volume, [seed_voxel], seeds_in="voxel", lower=0.5, progress=False)
    assert len(again.branches) == 3


def test_extraction_options_pass_through_extract(opened_surface):
    surface, _ = opened_surface
    coarse = extract(surface, spacing=1.0, progress=False)
    fine = extract(surface, spacing=0.25, progress=False)
    assert len(fine.points) > 2.5 * len(coarse.points)
    assert coarse.info["options"]["spacing"] == 1.0


def test_an_open_end_far_from_every_tree_end_is_left_and_said_why(opened_surface):
    surface, _ = opened_surface
    field = meshloom.centerline.boundary_field(surface)
    plain = extract_from_field(field, progress=False)
    end = field.ends[0]
    far = [dataclasses.replace(end, centre=end.centre + 10 * END_REACH * end.radius * end.normal)]
    tree, records = _join_ends(CenterlineTree(plain.points, plain.radius, plain.branches, plain.parent), far)
    assert records[0]["joined"] is False and "no tree end within" in records[0]["why"]
    assert len(tree.points) == len(plain.points)


@pytest.mark.parametrize("call, words", [
    (lambda s: extract(s, spacing_mm=0.3, bogus=1), "unknown option(s) bogus"),
    (lambda s: extract(s, [[0.0, 0.0, 0.0]]), "seed"),
    (lambda s: extract_from_field(s), "BoundaryField"),
])
def test_bad_calls_are_input_errors(opened_surface, call, words):
    surface, _ = opened_surface
    with pytest.raises(meshloom.InputError, match=words.replace("(", r"\(").replace(")", r"\)")):
        call(surface)


def test_a_seed_outside_the_image_or_off_the_vessel_is_an_input_error(tree_phantom):
    volume = tree_phantom.volume
    with pytest.raises(meshloom.InputError, match="outside"):
        extract(volume, [[-50.0, -50.0, -50.0]], lower=0.5, progress=False)
    with pytest.raises(meshloom.InputError):
        extract(volume, [volume.index_to_physical(np.array([1.0, 1.0, 1.0]))], lower=0.5, progress=False)


def test_a_surface_in_metres_needs_its_units(opened_surface):
    surface, _ = opened_surface
    metres = TriangleSurface(surface.points / 1000.0, surface.triangles)
    with pytest.raises(meshloom.InputError, match="metres"):
        extract(metres, progress=False)
    tree = extract(metres, units="m", progress=False)
    assert len(tree.branches) == 3
    assert isinstance(meshloom.centerline.boundary_field(metres, units="m"), BoundaryField)
