"""SU2 meshes through meshio: the merged blocks plus one marker per boundary kind (periodic: per side)."""
import re

import meshio
import numpy as np
import pytest

import meshloom
from meshloom.examples import tfi as examples
from meshloom.io import su2_markers, write_grid, write_su2
from meshloom.structured import BoundaryPatch, Connection, MultiBlockGrid, StructuredGrid, find_connections


def read_back(path):
    """meshio reads named markers as tags 1, 2, ... in file order (printing a warning)."""
    return meshio.read(path, file_format="su2")


def two_blocks():
    g = examples.two_ellipses(21, 11).points
    a, b = StructuredGrid(g[:9].copy(), name="a"), StructuredGrid(g[8:].copy(), name="b")
    patches = [BoundaryPatch(0, "jmin", "wall", "body"), BoundaryPatch(1, "jmin", "wall", "body"),
               BoundaryPatch(0, "imin", "inflow"), BoundaryPatch(1, "imax", "outflow"),
               BoundaryPatch(0, "jmax", "farfield"), BoundaryPatch(1, "jmax", "farfield", range=(0, 6)),
               BoundaryPatch(1, "jmax", "symmetry", range=(6, 12))]
    return MultiBlockGrid([a, b], find_connections([a, b]), patches)


def test_2d_round_trip_through_meshio(tmp_path):
    grid = two_blocks()
    path = tmp_path / "two.su2"
    write_su2(path, grid)
    text = path.read_text()
    assert re.findall(r"^MARKER_TAG= (\S+)$", text, flags=re.M) == su2_markers(grid) == \
        ["wall", "inflow", "outflow", "farfield", "symmetry"]  # the kinds: the wall patches "body" are "wall"
    mesh = read_back(path)
    merged = grid.merged()
    np.testing.assert_array_equal(mesh.points[:, :2], merged.points)
    quads = mesh.get_cells_type("quad")
    np.testing.assert_array_equal(quads, merged.cells[0].data)
    lines = mesh.get_cells_type("line")
    tags = np.concatenate([t for c, t in zip(mesh.cells, mesh.cell_data["su2:tag"]) if c.type == "line"])
    # Every marker has one line per face edge, and its lines lie on the faces it was given.
    edges = {"wall": 8 + 12, "inflow": 10, "outflow": 10, "farfield": 8 + 6, "symmetry": 6}
    for n, name in enumerate(su2_markers(grid), start=1):
        assert np.count_nonzero(tags == n) == edges[name]
    body = mesh.points[lines[tags == 1]][..., :2].reshape(-1, 2)
    wall = np.concatenate([grid.blocks[0].points[:, 0], grid.blocks[1].points[:, 0]])
    assert np.max(np.min(np.linalg.norm(body[:, None] - wall[None], axis=-1), axis=1)) < 1e-12
    # Every line is an edge of some quad.
    quad_edges = {frozenset(e) for q in quads for e in zip(q, np.roll(q, -1))}
    assert all(frozenset(e) in quad_edges for e in lines)


def test_3d_patches_become_quads(tmp_path):
    box = examples.curved_box(7, 5, 4)
    grid = MultiBlockGrid([box], [], [BoundaryPatch(0, "kmin", "wall", range=((1, 4), (0, 4))),
                                      BoundaryPatch(0, "imax", "outflow")])
    path = tmp_path / "box.su2"
    write_grid(path, grid)  # through the registry
    mesh = read_back(path)
    assert len(mesh.get_cells_type("hexahedron")) == 6 * 4 * 3
    tags = np.concatenate([t for c, t in zip(mesh.cells, mesh.cell_data["su2:tag"]) if c.type == "quad"])
    assert np.count_nonzero(tags == 1) == 3 * 4 and np.count_nonzero(tags == 2) == 4 * 3
    wall = mesh.points[mesh.get_cells_type("quad")[tags == 1]].reshape(-1, 3)
    np.testing.assert_allclose(wall[:, 2], box.points[1:5, :, 0, 2].min(), atol=0.2)  # on the bottom face
    assert wall[:, 0].min() >= box.points[1, :, 0, 0].min() - 1e-12


def test_bad_su2_inputs(tmp_path):
    surface = StructuredGrid(np.concatenate([examples.triangle(5, 4).points, np.zeros((5, 4, 1))], axis=-1))
    with pytest.raises(meshloom.InputError, match="surface"):
        write_su2(tmp_path / "s.su2", surface)
    with pytest.raises(meshloom.InputError, match="marker name 'periodic_my side'"):  # periodic markers keep labels
        write_su2(tmp_path / "s.su2", examples.triangle(5, 4),
                  boundaries=[BoundaryPatch(0, "jmin", "periodic", "my side")])
    with pytest.raises(meshloom.InputError, match="does not exist"):
        write_su2(tmp_path / "missing" / "s.su2", examples.triangle(5, 4))
    assert list(tmp_path.iterdir()) == []


def test_patches_of_one_kind_merge_and_periodic_sides_stay_apart(tmp_path):
    block = examples.annulus(17, 5)
    patches = [BoundaryPatch(0, "jmin", "wall", "suction", range=(0, 8)),
               BoundaryPatch(0, "jmin", "wall", "pressure", range=(8, 16)),
               BoundaryPatch(0, "jmax", "outflow", "exit", range=(0, 4)),
               BoundaryPatch(0, "jmax", "farfield", range=(4, 16)),
               BoundaryPatch(0, "imin", "periodic", "periodic_lower"), BoundaryPatch(0, "imax", "periodic", "upper")]
    grid = MultiBlockGrid([block], [], patches)
    assert su2_markers(grid) == ["wall", "outflow", "farfield", "periodic_lower", "periodic_upper"]
    write_su2(tmp_path / "a.su2", grid)
    text = (tmp_path / "a.su2").read_text().split()
    counts = {text[k + 1]: int(text[k + 3]) for k, word in enumerate(text) if word == "MARKER_TAG="}
    assert counts == {"wall": 16, "outflow": 4, "farfield": 12, "periodic_lower": 4, "periodic_upper": 4}


def passage(pitch=0.7):
    """A 6 x 4 block whose imin and imax faces are one pitch apart (along y), point for point."""
    i, j = np.meshgrid(np.linspace(0, 1, 6), np.linspace(0, 1, 4), indexing="ij")
    return StructuredGrid(np.stack([2 * j + 0.3 * np.sin(np.pi * i), pitch * i], axis=-1), name="passage")


def marker_points(path):
    """Marker name -> the points of its elements (sorted rows), from the file's own sections."""
    mesh = read_back(path)
    text = path.read_text()
    names = re.findall(r"^MARKER_TAG= (\S+)$", text, flags=re.M)
    tags = np.concatenate([t for c, t in zip(mesh.cells, mesh.cell_data["su2:tag"]) if c.type == "line"])
    lines = mesh.get_cells_type("line")
    return {name: np.unique(mesh.points[lines[tags == n].ravel(), :2], axis=0) for n, name in enumerate(names, 1)}


@pytest.mark.parametrize("reverse", [False, True])
def test_unnamed_periodic_sides_are_two_markers(tmp_path, reverse):
    # SU2 pairs one marker with its image one translation away: the two unnamed periodic sides of a
    # periodic connection are "periodic_lower" (imin, carried by +pitch onto imax) and "periodic_upper",
    # whichever way round the connection is given.
    block, pitch = passage(), 0.7
    link = (Connection(0, "imax", 0, "imin", (1,), translation=(0.0, -pitch)) if reverse else
            Connection(0, "imin", 0, "imax", (1,), translation=(0.0, pitch)))
    patches = [BoundaryPatch(0, "imin", "periodic"), BoundaryPatch(0, "imax", "periodic"),
               BoundaryPatch(0, "jmin", "inflow"), BoundaryPatch(0, "jmax", "outflow")]
    grid = MultiBlockGrid([block], [link], patches)
    assert su2_markers(grid) == ["periodic_lower", "periodic_upper", "inflow", "outflow"]
    path = tmp_path / "p.su2"
    write_su2(path, grid)
    points = marker_points(path)
    assert len(points["periodic_lower"]) == len(points["periodic_upper"]) == 4
    np.testing.assert_allclose(points["periodic_lower"] + [0.0, pitch], points["periodic_upper"], atol=1e-12)
    np.testing.assert_allclose(points["periodic_lower"], block.points[0], atol=1e-12)


def test_unnamed_periodic_patches_without_a_connection_are_told_apart_by_face(tmp_path):
    a = passage()
    b = StructuredGrid(a.points + [0.0, 5.0], name="other")
    patches = [BoundaryPatch(0, "imin", "periodic"), BoundaryPatch(0, "imax", "periodic"),
               BoundaryPatch(1, "imin", "periodic"), BoundaryPatch(1, "jmin", "periodic", "periodic_side")]
    grid = MultiBlockGrid([a, b], [], patches)
    assert su2_markers(grid) == ["periodic_imin_0", "periodic_imax", "periodic_imin_1", "periodic_side"]
    write_su2(tmp_path / "n.su2", grid)
    assert set(marker_points(tmp_path / "n.su2")) == set(su2_markers(grid))


def test_an_unconnected_unnamed_periodic_patch_gives_way_to_a_label(tmp_path):
    grid = MultiBlockGrid([passage()], [], [BoundaryPatch(0, "imin", "periodic"),
                                            BoundaryPatch(0, "imax", "periodic", "periodic_imin")])
    assert su2_markers(grid) == ["periodic_imin_2", "periodic_imin"]
    write_su2(tmp_path / "u.su2", grid)
    assert set(marker_points(tmp_path / "u.su2")) == set(su2_markers(grid))


def test_unnamed_periodic_markers_give_way_to_labels_and_a_patch_on_both_sides_is_refused(tmp_path):
    block, pitch = passage(), 0.7
    link = Connection(0, "imin", 0, "imax", (1,), translation=(0.0, pitch))
    # A label "periodic_lower" on the upper side: the unnamed lower side must not join it.
    grid = MultiBlockGrid([block], [link], [BoundaryPatch(0, "imin", "periodic"),
                                            BoundaryPatch(0, "imax", "periodic", "periodic_lower")])
    assert su2_markers(grid) == ["periodic_lower_2", "periodic_lower"]
    # A second translation is a second pair (the block's jmax is its jmin moved by (2, 0)).
    grid = MultiBlockGrid([block], [link, Connection(0, "jmin", 0, "jmax", (1,), translation=(2.0, 0.0))],
                          [BoundaryPatch(0, f, "periodic") for f in ("jmax", "jmin", "imin", "imax")])
    assert su2_markers(grid) == ["periodic2_upper", "periodic2_lower", "periodic_lower", "periodic_upper"]
    write_su2(tmp_path / "two.su2", grid)
    points = marker_points(tmp_path / "two.su2")
    np.testing.assert_allclose(points["periodic2_lower"] + [2.0, 0.0], points["periodic2_upper"], atol=1e-12)
    (tmp_path / "two.su2").unlink()
    # One unnamed patch over two periodic connections of two translations: no one pair fits it.
    i, j = np.meshgrid(np.arange(9) / 8, np.linspace(0, 1, 4), indexing="ij")
    shift = np.where(np.arange(9) >= 5, 0.1, 0.0)[:, None] * j  # jmax[5:] = jmin[5:] + (0.1, 1)
    strip = StructuredGrid(np.stack([i + shift, j], axis=-1), name="strip")
    links = [Connection(0, "jmin", 0, "jmax", (1,), range_a=(0, 3), range_b=(0, 3), translation=(0.0, 1.0)),
             Connection(0, "jmax", 0, "jmin", (1,), range_a=(5, 8), range_b=(5, 8), translation=(-0.1, -1.0))]
    grid = MultiBlockGrid([strip], links, [BoundaryPatch(0, "jmin", "periodic"), BoundaryPatch(0, "jmax", "periodic")])
    with pytest.raises(meshloom.InputError, match="overlaps both sides of periodic connections"):
        write_su2(tmp_path / "x.su2", grid)
    assert list(tmp_path.iterdir()) == []
