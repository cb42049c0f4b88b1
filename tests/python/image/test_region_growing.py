import numpy as np
import pytest
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

import meshloom
from meshloom.examples.phantoms import make_phantom
from meshloom.image import (Volume, connected_threshold, estimate_thresholds, marching_tetrahedra,
                            remove_diagonal_contacts)

SHAPE, SPACING = (48, 44, 40), (0.5, 0.5, 0.6)


def surface_components(mask: np.ndarray) -> int:
    """Components of the Marching Tetrahedra surface of a 0/1 mask (triangles sharing vertices)."""
    s = marching_tetrahedra(mask.astype(np.uint8), 0.5)
    t = s.triangles
    n = len(s.points)
    rows, cols = np.concatenate([t[:, 0], t[:, 1]]), np.concatenate([t[:, 1], t[:, 2]])
    return connected_components(coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n)), directed=False)[0]


def face_components(mask: np.ndarray) -> int:
    return ndimage.label(mask)[1]  # the default structure is face connectivity


@pytest.mark.parametrize("kind", ["tube", "torus", "tree"])
def test_grown_mask_is_the_seeds_component_of_the_thresholded_phantom(kind):
    ph = make_phantom(kind, SHAPE, SPACING, noise=0, blur=0, clutter=0, generations=3)
    vol, seed = ph.volume, ph.truth.seed_point
    mask = connected_threshold(vol, seed, lower=0.5)
    assert isinstance(mask, Volume) and mask.data.dtype == np.uint8
    assert np.allclose(mask.spacing, vol.spacing) and np.allclose(mask.origin, vol.origin)
    labels, _ = ndimage.label(vol.data >= 0.5)
    i, j, k = np.rint(vol.physical_to_index(seed)).astype(int)
    component = labels == labels[k, j, i]
    grown = mask.data.astype(bool)
    assert grown[k, j, i]
    assert not np.any(grown & ~component)          # never outside the seed's 6-component
    assert grown.sum() >= 0.99 * component.sum()   # the post-check gives up only a few contact voxels
    assert face_components(grown) == 1
    assert surface_components(grown) == 1


def test_two_disjoint_tubes_one_seed_grows_one():
    ph = make_phantom("tube", SHAPE, SPACING, noise=0, blur=0, clutter=0)
    data = ph.volume.data
    other = np.zeros_like(data)
    other[:, :, :] = np.roll(data, 12, axis=1)  # the same tube shifted 6 mm along y
    assert not np.any((data >= 0.5) & (other >= 0.5))
    vol = ph.volume.with_data(np.maximum(data, other))
    assert face_components(vol.data >= 0.5) == 2
    mask = connected_threshold(vol, ph.truth.seed_point, lower=0.5).data.astype(bool)
    assert np.any(mask & (data >= 0.5)) and not np.any(mask & (other >= 0.5))


def two_blobs(contact: str) -> np.ndarray:
    data = np.zeros((20, 20, 20), np.float32)
    data[2:6, 2:6, 2:6] = 1
    if contact == "edge":        # shares the edge i = 6, j = 6 (a face diagonal of the split)
        data[2:6, 6:10, 6:10] = 1
    else:                        # shares one corner (the split's main diagonal)
        data[6:10, 6:10, 6:10] = 1
    return data


@pytest.mark.parametrize("contact", ["edge", "corner"])
def test_post_check_makes_the_surface_split_as_the_face_connected_mask(contact):
    data = two_blobs(contact)
    assert face_components(data) == 2 and surface_components(data) == 1  # the ambiguity
    vol = Volume(data, (0.4, 0.4, 0.5))
    second = [8, 8, 3] if contact == "edge" else [8, 8, 8]
    mask = connected_threshold(vol, [[3, 3, 3], second], 0.5, 1.5, seeds_in="voxel").data
    assert face_components(mask) == 2
    assert surface_components(mask) == face_components(mask)
    assert mask.sum() >= data.sum() - 4  # only contact voxels are given up
    cut, changed = remove_diagonal_contacts(data)
    assert changed > 0 and np.all(cut <= data)
    assert surface_components(cut) == face_components(cut) == 2
    # Both contact voxels kept: the post-check fills between them instead, and the blobs join.
    a, b = ((5, 5, 5), (6, 6, 6)) if contact == "corner" else ((5, 5, 3), (6, 6, 3))
    joined, _ = remove_diagonal_contacts(data, keep=[a, b])
    assert surface_components(joined) == face_components(joined) == 1


def test_estimated_thresholds_give_the_tube_volume():
    ph = make_phantom("tube", SHAPE, SPACING, noise=0.05, blur=0.3, clutter=0.3)
    lower, upper = estimate_thresholds(ph.volume, ph.truth.seed_point, radius_mm=5.0)
    assert 0.3 < lower < 0.7 and upper == np.inf
    mask = connected_threshold(ph.volume, ph.truth.seed_point)  # estimated the same way
    voxel = float(np.prod(SPACING))
    assert mask.data.sum() * voxel == pytest.approx(ph.truth.info["volume_mm3"], rel=0.15)
    # Dark objects on a bright background: the seed's side of the split is the object.
    inverted = ph.volume.with_data(1.0 - ph.volume.data)
    lo, up = estimate_thresholds(inverted, ph.truth.seed_point)
    assert lo == -np.inf and 0.3 < up < 0.7


def test_progress_reaches_one():
    ph = make_phantom("tube", SHAPE, SPACING, noise=0, blur=0, clutter=0)
    seen = []
    connected_threshold(ph.volume, ph.truth.seed_point, lower=0.5, progress=lambda f, stage: seen.append(f))
    assert seen and seen[-1] == 1.0 and all(0 <= f <= 1 for f in seen)


def test_bad_input_is_an_input_error():
    data = two_blobs("edge")
    vol = Volume(data, (0.4, 0.4, 0.5))
    nan = vol.with_data(data.copy())
    nan.data[0, 0, 0] = np.nan  # Volume itself refuses NaN, so put it in afterwards
    cases = [
        ("outside", lambda: connected_threshold(vol, [30, 3, 3], 0.5, 1.5, seeds_in="voxel")),
        ("outside", lambda: connected_threshold(vol, [-1, 3, 3], 0.5, 1.5, seeds_in="voxel")),
        ("outside the volume", lambda: connected_threshold(vol, [100.0, 0.0, 0.0], 0.5, 1.5)),
        ("would be empty", lambda: connected_threshold(vol, [0, 0, 0], 0.5, 1.5, seeds_in="voxel")),
        ("whole volume", lambda: connected_threshold(vol, [3, 3, 3], -1, 2, seeds_in="voxel")),
        ("not finite", lambda: connected_threshold(nan, [3, 3, 3], 0.5, 1.5, seeds_in="voxel")),
        ("above the upper", lambda: connected_threshold(vol, [3, 3, 3], 1.5, 0.5, seeds_in="voxel")),
        ("seeds_in", lambda: connected_threshold(vol, [3, 3, 3], 0.5, 1.5, seeds_in="pixels")),
        ("uniform", lambda: estimate_thresholds(vol, [3, 3, 3], radius_mm=0.5, seeds_in="voxel")),
        ("shape", lambda: connected_threshold(vol, [[3, 3]], 0.5, 1.5, seeds_in="voxel")),
        ("3-D", lambda: remove_diagonal_contacts(np.zeros((4, 4)))),
    ]
    for message, call in cases:
        with pytest.raises(meshloom.InputError, match=message):
            call()
    with pytest.raises(meshloom.InputError, match="20 x 20 x 20"):
        connected_threshold(vol, [30, 3, 3], 0.5, 1.5, seeds_in="voxel")
    with pytest.raises(meshloom.InputError, match="value 0"):
        connected_threshold(vol, [0, 0, 0], 0.5, 1.5, seeds_in="voxel")
    with pytest.raises(meshloom.InputError):
        connected_threshold(Volume(np.zeros((0, 4, 4), np.float32), (1, 1, 1)), [0, 0, 0], 0, 1, seeds_in="voxel")
