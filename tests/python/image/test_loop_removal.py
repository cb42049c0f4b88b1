"""Loop removal (7.2.2): the kissing phantom comes out as a tree cut at the kiss, rings are kept on
request, trees are left alone, artificial bridges are found and cut, bad input is refused."""
import json

import numpy as np
import pytest
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

import meshloom
from meshloom.examples.phantoms import make_phantom
from meshloom.image import (LoopRemoval, Volume, connected_threshold, marching_tetrahedra, mask_topology, remove_loops,
                            skeletonize)

CLEAN = dict(noise=0.0, blur=0.0, clutter=0.0)


def surface_components(surface) -> int:
    t = surface.triangles
    n = len(surface.points)
    rows, cols = np.concatenate([t[:, 0], t[:, 1]]), np.concatenate([t[:, 1], t[:, 2]])
    return connected_components(coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n)), directed=False)[0]


def dense_centerline(truth, branch, step=0.05):
    start, stop = truth.branches[branch]
    p = truth.points[start:stop]
    pieces = [a + np.linspace(0, 1, max(2, int(np.linalg.norm(b - a) / step)), endpoint=False)[:, None] * (b - a)
              for a, b in zip(p[:-1], p[1:])]
    return np.vstack(pieces + [p[-1:]])


def in_mask(mask: Volume, points) -> np.ndarray:
    ijk = np.rint(mask.physical_to_index(points)).astype(int)
    return mask.data[ijk[:, 2], ijk[:, 1], ijk[:, 0]] == 1


@pytest.fixture(scope="module")
def kissing():
    phantom = make_phantom("kissing", (96, 96, 80), (0.3, 0.3, 0.3), seed=1)
    mask = connected_threshold(phantom.volume, phantom.truth.seed_point)
    return phantom, mask, remove_loops(mask, phantom.truth.seed_point, skeleton=True)


def test_kissing_phantom_becomes_a_tree_cut_at_the_kiss(kissing):
    phantom, mask, result = kissing
    truth = phantom.truth
    assert mask_topology(mask).loops == 1  # the 0.1 mm gap is bridged in the segmentation
    assert isinstance(result, LoopRemoval)
    assert result.before.loops == 1 and result.after.is_tree
    assert len(result.loops) == 1 and len(result.cuts) == 1
    surface = marching_tetrahedra(result.mask, 0.5)
    assert surface.is_closed_manifold() and surface_components(surface) == 1
    assert surface.euler_characteristic() == 2  # genus 0
    # The kiss: the closest approach of the two crossing branches' centerlines, from the truth.
    a, b = dense_centerline(truth, 1), dense_centerline(truth, 2)
    far = lambda c: np.linalg.norm(c - c[0], axis=1) > 4 * truth.info["radius_mm"]  # noqa: E731
    a, b = a[far(a)], b[far(b)]
    d = np.linalg.norm(a[:, None] - b[None], axis=2)
    ia, ib = np.unravel_index(np.argmin(d), d.shape)
    kiss = (a[ia] + b[ib]) / 2
    voxel = max(phantom.volume.spacing)
    cut = result.loops[0]
    assert np.linalg.norm(np.asarray(cut.cut_point_mm) - kiss) <= 2 * voxel
    assert cut.neck_ratio < 0.6 and cut.cut_voxels > 0
    # Both branches survive whole: every centerline point is still in the mask ...
    assert in_mask(result.mask, dense_centerline(truth, 1)).all()
    assert in_mask(result.mask, dense_centerline(truth, 2)).all()
    # ... and they are separate: away from the junction they no longer touch.
    away = result.mask.data.copy()
    junction = truth.points[truth.branches[1, 0]]
    ijk = np.stack(np.meshgrid(*[np.arange(n) for n in phantom.volume.size], indexing="ij"), -1).reshape(-1, 3)
    near = np.linalg.norm(phantom.volume.index_to_physical(ijk) - junction, axis=1) < 3 * truth.info["radius_mm"]
    away[ijk[near, 2], ijk[near, 1], ijk[near, 0]] = 0
    labels, _ = ndimage.label(away)
    la = labels[tuple(np.rint(result.mask.physical_to_index(a[ia:ia + 1])).astype(int)[0][::-1])]
    lb = labels[tuple(np.rint(result.mask.physical_to_index(b[ib:ib + 1])).astype(int)[0][::-1])]
    assert la > 0 and lb > 0 and la != lb
    # The cut removed only the contact: a small fraction of the mask.
    assert 0 < result.voxels_removed < 0.02 * mask.data.sum()
    assert result.skeleton is not None and np.all(result.skeleton.data <= mask.data)


def test_report_is_json_and_the_table_lists_each_loop(kissing):
    _, _, result = kissing
    report = json.loads(json.dumps(result.report()))
    assert report["loops_found"] == 1 and report["loops_cut"] == 1 and report["after"]["loops"] == 0
    loop = report["loops"][0]
    assert set(loop) >= {"index", "skeleton_voxels", "length_mm", "cut_voxel", "cut_point_mm", "cut_area_mm2",
                         "cut_voxels", "ostium_distance_mm"}
    assert loop["cut_area_mm2"] > 0 and loop["length_mm"] > loop["ostium_distance_mm"] / 2 > 0
    text = str(result)
    assert "1 loop(s) found, 1 cut" in text
    assert "(" + ", ".join(str(v) for v in loop["cut_voxel"]) + ")" in text


def test_torus_ring_is_kept_on_request_and_cut_otherwise():
    phantom = make_phantom("torus", (60, 60, 40), (0.5, 0.5, 0.5), **CLEAN)
    mask = connected_threshold(phantom.volume, phantom.truth.seed_point, lower=0.5)
    seed = phantom.truth.seed_point
    kept = remove_loops(mask, seed, keep_rings=True)
    assert np.array_equal(kept.mask.data, mask.data)
    assert len(kept.loops) == 1 and kept.loops[0].kept and kept.cuts == []
    assert marching_tetrahedra(kept.mask, 0.5).euler_characteristic() == 0  # genus 1
    ring_point = phantom.truth.points[len(phantom.truth.points) // 2]  # across the ring from the seed
    one = remove_loops(mask, seed, keep_rings=[ring_point])
    assert np.array_equal(one.mask.data, mask.data) and one.after.loops == 1
    cut = remove_loops(mask, seed)
    assert cut.after.is_tree and len(cut.cuts) == 1
    assert marching_tetrahedra(cut.mask, 0.5).euler_characteristic() == 2
    # A ring of uniform section is cut where the path from the ostium is longest: across from it.
    centre = phantom.truth.points.mean(axis=0)
    to_seed, to_cut = seed - centre, np.asarray(cut.loops[0].cut_point_mm) - centre
    assert np.dot(to_seed, to_cut) / (np.linalg.norm(to_seed) * np.linalg.norm(to_cut)) < -0.7


def test_tree_without_loops_is_unchanged():
    phantom = make_phantom("tree", (64, 64, 56), (0.5, 0.5, 0.5), generations=3, **CLEAN)
    mask = connected_threshold(phantom.volume, phantom.truth.seed_point, lower=0.5)
    assert mask_topology(mask).loops == 0
    result = remove_loops(mask, phantom.truth.seed_point)
    assert np.array_equal(result.mask.data, mask.data)
    assert result.loops == [] and result.report()["loops"] == [] and result.voxels_removed == 0
    assert result.skeleton is None


def line_voxels(volume: Volume, p, q) -> np.ndarray:
    """A face-connected one-voxel line from p to q (mm), as (i, j, k)."""
    a, b = np.rint(volume.physical_to_index(np.array([p, q]))).astype(int)
    cells = [a.copy()]
    while np.any(cells[-1] != b):
        c = cells[-1].copy()
        axis = int(np.argmax(np.abs(b - c)))
        c[axis] += np.sign(b[axis] - c[axis])
        cells.append(c)
    return np.array(cells)


def test_two_artificial_bridges_are_found_and_cut():
    phantom = make_phantom("tube", (64, 40, 64), (0.5, 0.5, 0.5), **CLEAN)
    mask = connected_threshold(phantom.volume, phantom.truth.seed_point, lower=0.5)
    pts = phantom.truth.points
    data = mask.data.copy()
    lift = np.array([0.0, 4.0, 0.0])  # mm, out of the arc's plane
    for s, e in ((10, 50), (70, 110)):  # two thin U-shaped bridges between points of the tube
        for p, q in ((pts[s], pts[s] + lift), (pts[s] + lift, pts[e] + lift), (pts[e] + lift, pts[e])):
            cells = line_voxels(mask, p, q)
            data[cells[:, 2], cells[:, 1], cells[:, 0]] = 1
    bridged = mask.with_data(data)
    assert mask_topology(bridged).loops == 2
    result = remove_loops(bridged, phantom.truth.seed_point)
    assert len(result.loops) == 2 and len(result.cuts) == 2
    assert result.after.is_tree and marching_tetrahedra(result.mask, 0.5).euler_characteristic() == 2
    # Each cut is on a bridge (outside the true tube), and the tube itself is untouched.
    for loop in result.loops:
        assert phantom.truth.signed_distance(np.asarray(loop.cut_point_mm)[None])[0] > 0
        assert loop.cut_voxels <= 3
    assert np.all(result.mask.data >= mask.data)


def test_skeleton_and_topology_of_a_ring():
    phantom = make_phantom("torus", (60, 60, 40), (0.5, 0.5, 0.5), **CLEAN)
    mask = connected_threshold(phantom.volume, phantom.truth.seed_point, lower=0.5)
    t = mask_topology(mask)
    assert (t.components, t.loops, t.cavities) == (1, 1, 0) and t.euler == 0 and not t.is_tree
    skeleton = skeletonize(mask)
    assert isinstance(skeleton, Volume) and np.allclose(skeleton.spacing, mask.spacing)
    assert np.all(skeleton.data <= mask.data) and skeleton.data.sum() < mask.data.sum() / 8
    assert mask_topology(skeleton).loops == 1
    # The skeleton runs along the ring's centre circle.
    ijk = np.argwhere(skeleton.data)[:, ::-1]
    distance = phantom.truth.signed_distance(skeleton.index_to_physical(ijk))
    assert distance.max() < -phantom.truth.radius[0] + 2 * 0.5
    hollow = np.zeros((12, 12, 12), np.uint8)
    hollow[2:10, 2:10, 2:10] = 1
    hollow[4:8, 4:8, 4:8] = 0
    assert mask_topology(hollow).cavities == 1 and isinstance(skeletonize(hollow), np.ndarray)


def test_progress_and_interrupt(kissing):
    phantom, mask, _ = kissing
    seen = []
    remove_loops(mask, phantom.truth.seed_point, progress=lambda f, stage: seen.append((f, stage)))
    assert seen and all(0 <= f <= 1 for f, _ in seen)
    assert {"skeleton", "loop cuts"} <= {stage for _, stage in seen}

    def interrupt(fraction, stage):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        remove_loops(mask, phantom.truth.seed_point, progress=interrupt)


def test_bad_input_is_an_input_error():
    data = np.zeros((10, 12, 14), np.uint8)
    data[3:7, 3:8, 2:12] = 1
    vol = Volume(data, (0.5, 0.5, 0.5))
    two = data.copy()
    two[4, 4, 4] = 2
    cases = [
        ("empty", lambda: remove_loops(vol.with_data(np.zeros_like(data)), [5, 5, 5], seeds_in="voxel")),
        ("outside the volume", lambda: remove_loops(vol, [40, 5, 5], seeds_in="voxel")),
        ("outside the volume", lambda: remove_loops(vol, [-1, 5, 5], seeds_in="voxel")),
        ("outside the volume", lambda: remove_loops(vol, [100.0, 0.0, 0.0])),
        ("outside the mask", lambda: remove_loops(vol, [0, 0, 0], seeds_in="voxel")),
        ("binary", lambda: remove_loops(vol.with_data(two), [5, 5, 5], seeds_in="voxel")),
        ("binary", lambda: remove_loops(vol.with_data(data * 0.5), [5, 5, 5], seeds_in="voxel")),
        ("3-D", lambda: remove_loops(np.ones((4, 4)), [1, 1, 1], seeds_in="voxel")),
        ("3-D", lambda: skeletonize(np.ones((4, 4)))),
        ("3-D", lambda: mask_topology(np.ones((4, 4, 4, 1)))),
        ("ring to keep", lambda: remove_loops(vol, [5, 5, 5], seeds_in="voxel", keep_rings=[[90, 0, 0]])),
        ("seeds_in", lambda: remove_loops(vol, [5, 5, 5], seeds_in="pixels")),
    ]
    for message, call in cases:
        with pytest.raises(meshloom.InputError, match=message):
            call()
    assert remove_loops(data, [5, 5, 5], seeds_in="voxel").after.is_tree  # a plain array: 1 mm voxels
