"""Saccular aneurysms (meshloom.centerline.sacs): on the aneurysm phantom the centerlines pass the
sac, whether or not the extraction first drew a branch into it, and the sac found is the phantom's
sphere; no sac on vessels without one; a wide short blind leaf is removed from a tree of exact
lines and its branch point joined up."""
import numpy as np
import pytest

import meshloom
from meshloom.centerline import CenterlineTree, extract, find_sacs
from meshloom.centerline.sacs import SAC_LENGTH
from meshloom.examples.centerline_truth import compare_centerlines
from meshloom.examples.phantoms import make_phantom


@pytest.mark.parametrize("seed", [0, 1])  # seed 1: the extraction draws a branch into the sac first
def test_the_centerlines_pass_the_aneurysm_and_the_report_marks_it(seed):
    phantom = make_phantom("aneurysm", seed=seed)
    truth = phantom.truth
    tree = extract(phantom.volume, [truth.seed_point], progress=False)
    assert len(tree.branches) == 3 and len(tree.branch_points) == 1  # the parent and its two daughters only
    score = compare_centerlines(truth, tree, float(np.mean(phantom.volume.spacing)))
    assert score["branch_points"]["matched"] == 1 and score["branch_points"]["spurious"] == 0
    (sac,) = tree.info["sacs"]["sacs"]
    true = truth.info["aneurysm"]
    assert np.linalg.norm(np.asarray(sac["centre_mm"]) - true["centre_mm"]) < 0.1
    assert sac["radius_mm"] == pytest.approx(true["radius_mm"], rel=0.01)
    assert sac["fit_rms_mm"] < 0.05 * sac["radius_mm"] and sac["depth_mm"] > sac["vessel_radius_mm"]
    assert sac["distance_to_branch_point_mm"] < true["radius_mm"] + 3 * sac["vessel_radius_mm"]
    assert sac["from_branch"] == bool(tree.info["sacs"]["sac_branches_removed"])


def test_no_sac_on_vessels_without_one():
    for phantom in (make_phantom("y", (96, 96, 120), (0.3, 0.3, 0.3)), make_phantom("tube")):
        tree = extract(phantom.volume, [phantom.truth.seed_point], progress=False)
        assert tree.info["sacs"]["sacs"] == [] and tree.info["sacs"]["sac_branches_removed"] == []


def _star(lengths, radii, directions):
    """A root along +x to the origin and straight daughters from it, 0.25 mm apart."""
    points, radius, branches = [], [], []
    root = np.linspace([-10.0, 0, 0], [0.0, 0, 0], 41)
    points += list(root)
    radius += [1.0] * len(root)
    branches.append(list(range(len(root))))
    for length, r, d in zip(lengths, radii, directions):
        n = int(length / 0.25)
        run = [branches[0][-1]]
        for k in range(1, n + 1):
            points.append(k * 0.25 * np.asarray(d, float) / np.linalg.norm(d))
            radius.append(r)
            run.append(len(points) - 1)
        branches.append(run)
    return CenterlineTree(np.array(points), np.array(radius), branches, [-1] + [0] * len(lengths))


def test_a_wide_short_blind_leaf_is_a_sac_branch_and_goes():
    wide = 2.0
    tree = _star([8.0, 8.0, 0.8 * SAC_LENGTH * wide], [0.8, 0.8, wide], [(1, 1, 0), (1, -1, 0), (1, 0, 1)])
    kept, report = find_sacs(tree, np.zeros((0, 3)))
    assert len(kept.branches) == 3 and len(kept.branch_points) == 1  # the root and the two vessels
    assert len(report["sac_branches_removed"]) == 1 and report["sacs"] == []
    # the same leaf ending at an open end is a vessel
    tip = tree.points[tree.branches[3][-1]]
    assert len(find_sacs(tree, np.zeros((0, 3)), open_ends=[tip])[0].branches) == 4
    # a leaf as long as a vessel stays
    long = _star([8.0, 8.0, 2 * SAC_LENGTH * wide], [0.8, 0.8, wide], [(1, 1, 0), (1, -1, 0), (1, 0, 1)])
    assert len(find_sacs(long, np.zeros((0, 3)))[0].branches) == 4
    # with one daughter left, the parent and the daughter become one branch
    pair = _star([8.0, 0.8 * SAC_LENGTH * wide], [0.8, wide], [(1, 1, 0), (1, 0, 1)])
    single, _ = find_sacs(pair, np.zeros((0, 3)))
    assert len(single.branches) == 1 and len(single.branch_points) == 0
    assert np.allclose(single.points[single.branches[0][[0, -1]]], pair.points[[pair.branches[0][0], pair.branches[1][-1]]])


def test_bad_input_is_an_input_error():
    tree = _star([8.0], [0.8], [(1, 0, 0)])
    with pytest.raises(meshloom.InputError, match="CenterlineTree"):
        find_sacs(tree.points, np.zeros((0, 3)))
    with pytest.raises(meshloom.InputError, match=r"\(n, 3\)"):
        find_sacs(tree, np.zeros((5, 2)))
