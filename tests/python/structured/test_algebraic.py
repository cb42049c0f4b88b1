import numpy as np
import pytest

import meshloom
from meshloom.examples.algebraic import pseudo_rectangular
from meshloom.structured import algebraic_map


def test_pseudo_rectangular_mesh_of_lecture_3_1(cell_areas):
    g = pseudo_rectangular(11, 9).points
    x, y = g[..., 0], g[..., 1]
    xi, eta = np.meshgrid(np.linspace(0, 1, 11), np.linspace(0, 1, 9), indexing="ij")
    assert np.allclose(x, 0.5 * xi, atol=1e-10)
    assert np.allclose(y, eta * np.sqrt(1 - x**2), atol=1e-10)
    assert np.allclose(x[:, -1] ** 2 + y[:, -1] ** 2, 1.0)  # the top side lies on the circle
    assert cell_areas(g).min() > 0


def test_algebraic_map_of_a_blade_passage_like_region(cell_areas):
    # Between y = 0.2 sin(pi x) and y = 1 + 0.2 sin(pi x), 0 <= x <= 1.
    f1 = lambda x, y: y - 0.2 * np.sin(np.pi * x)  # noqa: E731
    f3 = lambda x, y: y - 1 - 0.2 * np.sin(np.pi * x)  # noqa: E731
    g = algebraic_map(f1, lambda x, y: x - 1, f3, lambda x, y: x, [[0, 0], [1, 0], [1, 1], [0, 1]], 21, 11).points
    assert np.allclose(g[..., 1] - 0.2 * np.sin(np.pi * g[..., 0]), np.linspace(0, 1, 11)[None, :], atol=1e-10)
    assert cell_areas(g).min() > 0


def test_algebraic_map_reports_non_convergence():
    with pytest.raises(meshloom.MeshingError, match="Newton did not converge"):
        algebraic_map(lambda x, y: y, lambda x, y: x - 1, lambda x, y: y * 0 + 1.0, lambda x, y: x,
                      [[0, 0], [1, 0], [1, 1], [0, 1]], 5, 5, max_iter=5)
    with pytest.raises(meshloom.InputError, match="4 points"):
        algebraic_map(None, None, None, None, [[0, 0], [1, 0], [1, 1]], 5, 5)
