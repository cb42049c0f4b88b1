"""The march to the farfield (airfoil/marching.py) by successive layers (lecture 3.3): eq. 3.3.1's
layer exponent, and C- and O-grids whose layers hand over to hyperbolic marching."""

import numpy as np
import pytest

import meshloom
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.airfoil.marching import layer_exponent

from conftest import corner_cross_products


def test_layer_exponent_gives_the_first_layer_of_eq_3_3_1():
    for first, far, n in [(1e-5, 15.0, 99), (1e-3, 1.0, 20), (0.04, 1.0, 20)]:
        s = layer_exponent(first, far, n)
        assert s > 0
        assert far * np.expm1(s / n) / np.expm1(s) == pytest.approx(first, rel=1e-9)
    with pytest.raises(meshloom.InputError, match="thinner than the uniform"):
        layer_exponent(0.1, 1.0, 20)


@pytest.fixture(scope="module")
def layers_c_0012():
    return airfoil_grid(naca("0012"), "C", ni=350, nj=100, first_cell=1e-5, farfield=15.0, method="layers")


def test_layers_c_grid_naca0012_350x100_does_not_fold(layers_c_0012):
    g = layers_c_0012.grid.points
    assert g.shape == (350, 100, 2)
    assert corner_cross_products(g).min() > 0
    r = layers_c_0012.report()
    assert r["folded_cells"] == 0 and r["method"] == "layers"
    assert abs(r["first_cell_min"] / 1e-5 - 1) < 0.01 and abs(r["first_cell_max"] / 1e-5 - 1) < 0.01
    assert r["wall_orthogonality_max_deviation_deg"] < 1.0
    assert r["farfield_min"] > 0.95 * 15
    # The layers hand over to the hyperbolic solver without a jump in the wall-normal spacing.
    assert r["max_normal_growth"] < 0.2
    assert any("successive layers for the first" in n for n in r["notes"])


def test_layers_c_grid_keeps_the_wake_cut_and_the_lecture_distances(layers_c_0012):
    g = layers_c_0012.grid.points
    (a0, a1), (b0, b1) = layers_c_0012.cuts[0]
    assert np.array_equal(g[a0:a1 + 1, 0], g[b1:b0 + 1, 0][::-1])
    # Near the wall the layers are eq. 3.3.1's: distances from the wall at mid-chord follow
    # delta_j = L (1 - exp(s j / N)) / (1 - exp(s)).
    s = layer_exponent(1e-5, 15.0, 99)
    delta = 15.0 * np.expm1(s * np.arange(10) / 99) / np.expm1(s)
    i0, i1 = layers_c_0012.wall
    mid = (i0 + i1) // 2
    dist = np.linalg.norm(g[mid, :10] - g[mid, 0], axis=-1)
    assert np.allclose(dist, delta, rtol=0.02, atol=1e-12)


@pytest.mark.parametrize("sharp", [True, False])
def test_layers_o_grid(sharp):
    r = airfoil_grid(naca("0012", sharp_te=sharp), "O", ni=201, nj=50, first_cell=1e-4, farfield=10,
                     method="layers")
    g = r.grid.points
    assert np.array_equal(g[0], g[-1])  # the branch cut
    assert corner_cross_products(g).min() > 0
    assert r.report()["folded_cells"] == 0
