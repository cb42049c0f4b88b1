import numpy as np
import pytest

import meshloom
from meshloom.structured.folds import check_unfolded, fold_count, folded_cells, folded_mask
from meshloom.structured.grid import StructuredGrid
from meshloom.structured.quality import grid_quality


def block(nx=4, ny=3):
    x, y = np.meshgrid(np.linspace(0, 1, nx), np.linspace(0, 1, ny), indexing="ij")
    return np.stack([x, y], axis=-1)


def test_a_regular_block_has_no_folds():
    p = block()
    assert fold_count(p) == (0, None) and folded_cells(p).shape == (0, 2)
    check_unfolded(p, "test block", "nothing to do")


def test_a_dart_cell_counts_although_its_centre_jacobian_is_positive():
    p = block()
    p[2, 1] = (0.2, 0.2)  # pulled past the diagonal of cell (1, 0): a reflex corner
    fields = grid_quality(StructuredGrid(p)).fields
    dart = folded_mask(fields) & (fields["jacobian"] > 0)
    assert dart.any()
    count, first = fold_count(p)
    assert count == int(folded_mask(fields).sum()) and first == tuple(folded_cells(p)[0])
    with pytest.raises(meshloom.MeshingError, match=r"the test block folds: \d+ cell\(s\).*cell \(i=\d, j=\d\).*advice"):
        check_unfolded(p, "test block", "advice")
    with pytest.raises(meshloom.InputError):
        check_unfolded(p, "test block", "advice", error=meshloom.InputError)


def test_only_planar_blocks_are_checked():
    cube = np.stack(np.meshgrid(*[np.arange(4.0)] * 3, indexing="ij"), axis=-1)
    with pytest.raises(meshloom.InputError, match="block points"):
        check_unfolded(cube, "b", "a")
    with pytest.raises(meshloom.InputError, match="at least 2 x 2 points"):
        folded_cells(block()[:1])
    with pytest.raises(meshloom.InputError, match="NaN"):
        folded_cells(np.full((3, 3, 2), np.nan))
