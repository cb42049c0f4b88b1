import numpy as np
import pytest
from scipy import ndimage

import meshloom
from meshloom.examples.phantoms import make_phantom
from meshloom.image import Volume, connected_threshold, estimate_fuzzy_affinity, fuzzy_connectedness, fuzzy_connectivity

SHAPE, SPACING = (48, 44, 40), (0.5, 0.5, 0.6)


def truth_inside(kind, shape, spacing, seed=0) -> np.ndarray:
    """The voxels more than half inside the exact geometry: the phantom's partial-volume fractions
    rendered without blur, noise or clutter."""
    return make_phantom(kind, shape, spacing, noise=0, blur=0, clutter=0, seed=seed).volume.data >= 0.5


def dice(a, b) -> float:
    return 2 * np.sum(a & b) / (np.sum(a) + np.sum(b))


@pytest.mark.parametrize("kind,shape,spacing", [("tube", SHAPE, SPACING), ("tree", (128, 128, 80), (0.3, 0.3, 0.4))])
def test_recovers_the_vessel_of_a_noisy_phantom(kind, shape, spacing):
    ph = make_phantom(kind, shape, spacing, noise=0.05, seed=0)  # blur, noise 5 % and clutter
    mask = fuzzy_connectedness(ph.volume, ph.truth.seed_point)
    assert isinstance(mask, Volume) and mask.data.dtype == np.uint8
    assert np.allclose(mask.spacing, ph.volume.spacing)
    grown = mask.data.astype(bool)
    assert dice(grown, truth_inside(kind, shape, spacing)) >= 0.9
    assert ndimage.label(grown)[1] == 1  # one face-connected object


def test_ignores_clutter_that_is_not_connected():
    ph = make_phantom("tube", SHAPE, SPACING, noise=0.05, seed=1, clutter=0)
    data = ph.volume.data.copy()
    data[5:12, 5:12, 5:12] = data.max()  # a bright blob as bright as the vessel, apart from it
    inside = truth_inside("tube", SHAPE, SPACING, seed=1)
    assert not np.any(inside[5:12, 5:12, 5:12])
    mask = fuzzy_connectedness(ph.volume.with_data(data), ph.truth.seed_point).data.astype(bool)
    assert not np.any(mask[5:12, 5:12, 5:12])
    assert dice(mask, inside) >= 0.9


def test_connectivity_is_one_at_seeds_and_bounded_by_the_floor():
    ph = make_phantom("tube", SHAPE, SPACING, noise=0.05, seed=0)
    i, j, k = np.rint(ph.volume.physical_to_index(ph.truth.seed_point)).astype(int)
    full = fuzzy_connectivity(ph.volume, ph.truth.seed_point).data
    assert full.dtype == np.float32 and full[k, j, i] == 1.0
    assert np.all((full >= 0) & (full <= 1))
    floored = fuzzy_connectivity(ph.volume, ph.truth.seed_point, floor=0.5).data
    # Max-min strengths above the floor do not depend on it; below it nothing is propagated.
    assert np.array_equal(floored[full >= 0.5], full[full >= 0.5])
    assert np.all(floored[full < 0.5] == 0)
    # The mask is the post-checked {strength >= threshold}: never more than it.
    mask = fuzzy_connectedness(ph.volume, ph.truth.seed_point, threshold=0.5).data.astype(bool)
    assert not np.any(mask & (full < 0.5))
    assert mask.sum() >= 0.98 * np.sum(full >= 0.5)


def test_estimated_affinity_and_dark_objects():
    ph = make_phantom("tube", SHAPE, SPACING, noise=0.05, seed=0)
    mean, sigma, homogeneity, side = estimate_fuzzy_affinity(ph.volume, ph.truth.seed_point)
    assert 0.5 < mean <= 1.0 and side == 1 and 0 < sigma < homogeneity
    bright = fuzzy_connectedness(ph.volume, ph.truth.seed_point).data
    inverted = ph.volume.with_data(1.0 - ph.volume.data)
    assert estimate_fuzzy_affinity(inverted, ph.truth.seed_point)[3] == -1
    dark = fuzzy_connectedness(inverted, ph.truth.seed_point).data
    assert dice(dark.astype(bool), bright.astype(bool)) > 0.97  # the same vessel either way
    # A tighter object feature gives a smaller object.
    tight = fuzzy_connectedness(ph.volume, ph.truth.seed_point, mean=mean, sigma=0.5 * sigma,
                                homogeneity_sigma=homogeneity, side=side).data
    assert tight.sum() < bright.sum()
    # The crisp growing on the same image is close: same object, same post-check.
    crisp = connected_threshold(ph.volume, ph.truth.seed_point).data
    assert dice(crisp.astype(bool), bright.astype(bool)) > 0.85


def test_bad_input():
    ph = make_phantom("tube", (24, 22, 20), (0.5, 0.5, 0.6), noise=0.05, seed=0)
    seed = ph.truth.seed_point
    with pytest.raises(meshloom.InputError, match="Volume"):
        fuzzy_connectedness(ph.volume.data, seed)
    with pytest.raises(meshloom.InputError, match="outside"):
        fuzzy_connectedness(ph.volume, [100, 0, 0], seeds_in="voxel")
    with pytest.raises(meshloom.InputError, match="threshold"):
        fuzzy_connectedness(ph.volume, seed, threshold=0.0)
    with pytest.raises(meshloom.InputError, match="threshold"):
        fuzzy_connectedness(ph.volume, seed, threshold=1.5)
    with pytest.raises(meshloom.InputError, match="sigma"):
        fuzzy_connectedness(ph.volume, seed, mean=1.0, sigma=-1.0, homogeneity_sigma=0.5)
    with pytest.raises(meshloom.InputError, match="side"):
        fuzzy_connectedness(ph.volume, seed, side=2)
    bad = ph.volume.data.copy()
    bad[0, 0, 0] = np.nan
    with pytest.raises(meshloom.InputError, match="NaN"):
        fuzzy_connectedness(ph.volume.with_data(bad), seed, mean=1.0, sigma=0.3, homogeneity_sigma=0.5)
    with pytest.raises(meshloom.InputError, match="uniform"):
        fuzzy_connectedness(ph.volume.with_data(np.ones_like(bad)), seed)
    with pytest.raises(meshloom.InputError, match="floor"):
        fuzzy_connectivity(ph.volume, seed, floor=-0.1)
