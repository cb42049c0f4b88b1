import numpy as np
import pytest

import meshloom
from meshloom.examples import tfi as examples
from meshloom.structured import BoundaryPatch, Connection, MultiBlockGrid, StructuredGrid, find_connections


def split(points, at):
    return StructuredGrid(points[: at + 1].copy(), name="a"), StructuredGrid(points[at:].copy(), name="b")


def test_connections_are_found_checked_and_merged():
    g = examples.two_ellipses(21, 11).points
    a, b = split(g, 8)
    found = find_connections([a, b])
    assert [(c.block_a, c.face_a, c.block_b, c.face_b, c.transform) for c in found] == [(0, "imax", 1, "imin", (1,))]
    grid = MultiBlockGrid([a, b], found)
    grid.check()
    mesh = grid.merged()
    assert len(mesh.points) == 21 * 11  # the 11 shared points are merged
    assert len(mesh.cells[0].data) == 20 * 10


def test_reversed_and_3d_connections():
    box = examples.curved_box(9, 7, 5).points
    a, b = StructuredGrid(box[:5], name="a"), StructuredGrid(box[4:, ::-1].copy(), name="b")
    found = find_connections([a, b])
    assert any(c.face_a == "imax" and c.face_b == "imin" and c.transform == (-1, 2) for c in found)
    grid = MultiBlockGrid([a, b], [c for c in found if c.face_a == "imax"])
    grid.check()
    assert len(grid.merged().points) == 9 * 7 * 5


def test_o_grid_branch_cut_connects_a_block_to_itself():
    ring = StructuredGrid(examples.annulus(33, 9).points, name="ring")
    cuts = find_connections([ring])
    assert any(c.face_a == "imin" and c.face_b == "imax" for c in cuts)


def test_mismatched_faces_are_named():
    g = examples.two_ellipses(21, 11).points
    a, b = split(g, 8)
    b.points[0, 4] += [0.0, 0.01]
    grid = MultiBlockGrid([a, b], [Connection(0, "imax", 1, "imin", (1,), name="cut")])
    with pytest.raises(meshloom.InputError, match=r"connection 'cut'.*face point \(4,\), gap 0\.01"):
        grid.check()
    with pytest.raises(meshloom.InputError, match="face sizes differ"):
        MultiBlockGrid([a, b], [Connection(0, "jmax", 1, "imin", (1,))]).check()
    with pytest.raises(meshloom.InputError, match="no face 'kmin'"):
        MultiBlockGrid([a, b], [Connection(0, "kmin", 1, "imin", (1,))]).check()
    with pytest.raises(meshloom.InputError, match="refers to block 5"):
        MultiBlockGrid([a, b], [Connection(0, "imax", 5, "imin", (1,))])


def test_boundary_patches_are_validated():
    g = examples.two_ellipses(21, 11)
    with pytest.raises(meshloom.InputError, match="unknown boundary kind 'inlet'"):
        BoundaryPatch(0, "imin", "inlet")
    with pytest.raises(meshloom.InputError, match="refers to block 2"):
        MultiBlockGrid([g], [], [BoundaryPatch(2, "imin", "wall")])
    with pytest.raises(meshloom.InputError, match="no face 'kmax'"):
        MultiBlockGrid([g], [], [BoundaryPatch(0, "kmax", "wall")])
    with pytest.raises(meshloom.InputError, match=r"range \(5, 11\) along index j is outside face imin"):
        MultiBlockGrid([g], [], [BoundaryPatch(0, "imin", "wall", range=(5, 11))])
    MultiBlockGrid([g], [], [BoundaryPatch(0, "imin", "wall", range=(5, -1))])  # -1: the last point
    assert BoundaryPatch(0, "imin", "farfield").label == "farfield"


def test_wake_cut_over_part_of_a_face_merges_only_those_points():
    ni, nj, m = 13, 5, 6
    i, j = np.meshgrid(np.arange(ni, dtype=float), np.linspace(0, 1, nj), indexing="ij")
    x = np.abs(i - m) * (1 - j) + (i - m) * j
    block = StructuredGrid(np.stack([x, 2 * j], axis=-1), name="c")
    wake = Connection(0, "jmin", 0, "jmin", (-1,), "wake", range_a=(0, 2), range_b=(ni - 3, ni - 1))
    grid = MultiBlockGrid([block], [wake])
    grid.check()
    assert len(grid.merged().points) == ni * nj - 3
    with pytest.raises(meshloom.InputError, match="give both range_a and range_b"):
        MultiBlockGrid([block], [Connection(0, "jmin", 0, "jmin", (-1,), range_a=(0, 2))]).check()
    shifted = Connection(0, "jmin", 0, "jmin", (-1,), range_a=(0, 2), range_b=(ni - 4, ni - 2))
    with pytest.raises(meshloom.InputError, match="faces do not coincide"):
        MultiBlockGrid([block], [shifted]).check()


def test_periodic_connection_uses_its_translation():
    i, j = np.meshgrid(np.linspace(0, 1, 6), np.linspace(0, 1, 4), indexing="ij")
    block = StructuredGrid(np.stack([j + 0.2 * np.sin(np.pi * i), 0.5 * i], axis=-1))
    grid = MultiBlockGrid([block], [Connection(0, "imin", 0, "imax", (1,), translation=(0.0, 0.5))])
    grid.check()
    assert len(grid.merged().points) == 24  # the two sides are not merged
    with pytest.raises(meshloom.InputError, match="faces do not coincide"):
        MultiBlockGrid([block], [Connection(0, "imin", 0, "imax", (1,), translation=(0.0, 0.4))]).check()
    with pytest.raises(meshloom.InputError, match="translation needs 2 components"):
        MultiBlockGrid([block], [Connection(0, "imin", 0, "imax", (1,), translation=(0.0, 0.5, 0.0))])
