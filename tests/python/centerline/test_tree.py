"""The CenterlineTree type: a valid tree gives its branch points and ends; every malformed tree is an
InputError naming the problem (checked in C++, meshloom/centerline/tree.hpp)."""
import numpy as np
import pytest

import meshloom
from meshloom.centerline import BranchPoint, CenterlineTree


def y_tree(**change):
    """A Y: root 0-1-2 along x, daughters 2-3-4 up and 2-5-6 down."""
    parts = dict(points=[[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 1, 0], [4, 2, 0], [3, -1, 0], [4, -2, 0]],
                 radius=[2.0, 1.9, 1.8, 1.4, 1.3, 1.2, 1.1],
                 branches=[[0, 1, 2], [2, 3, 4], [2, 5, 6]], parent=[-1, 0, 0])
    parts.update(change)
    return CenterlineTree(**parts)


def test_a_y_has_one_branch_point_three_ends_and_its_lines():
    t = y_tree()
    assert t.branch_points == (BranchPoint(point=2, parent=0, daughters=(1, 2)),)
    assert t.end_points.tolist() == [0, 4, 6] and t.root == 0
    lines = t.branch_lines()
    assert [len(line) for line in lines] == [3, 3, 3]
    assert all(np.array_equal(line[0], lines[0][-1]) for line in lines[1:])  # they meet at the branch point
    assert t.points.dtype == np.float64 and t.branches[1].dtype == np.int64
    assert "3 branches" in repr(t)


@pytest.mark.parametrize("change, words", [
    (dict(radius=[2.0, 1.9, 1.8]), "radii"),
    (dict(radius=[2.0, 1.9, 1.8, 0.0, 1.3, 1.2, 1.1]), "positive"),
    (dict(points=[[0, 0, 0]] * 6 + [[np.nan, 0, 0]]), "point 6"),
    (dict(points=np.zeros((7, 2))), "shape"),
    (dict(branches=[[0, 1, 2], [2], [2, 5, 6]]), "fewer than 2"),
    (dict(branches=[[0, 1, 2], [2, 3, 9], [2, 5, 6]]), "outside"),
    (dict(branches=[[0, 1, 2], [2, 3, 4], [3, 5, 6]]), "does not start at the last point"),
    (dict(parent=[-1, -1, 0]), "2 root branches"),
    (dict(branches=[[0, 1, 2], [2, 3, 4], [2, 3, 6]]), "belongs to 2 branches"),
    (dict(branches=[[0, 1, 2], [2.5, 3, 4], [2, 5, 6]]), "whole numbers"),
    (dict(branches="012"), "sequence"),
    (dict(parent=[-1, 0]), "parents"),
])
def test_malformed_trees_are_input_errors(change, words):
    with pytest.raises(meshloom.InputError, match=words):
        y_tree(**change)


def test_to_vtk_is_the_tree_with_its_contract_arrays(tmp_path):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    from meshloom.io.centerlines import read_centerlines

    points = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 1, 0], [3, -1, 0]], float)
    tree = CenterlineTree(points, [1.0, 0.9, 0.8, 0.5, 0.6], [[0, 1, 2], [2, 3], [2, 4]], [-1, 0, 0])
    poly = tree.to_vtk()
    assert poly.GetNumberOfPoints() == 5 and poly.GetNumberOfLines() == 3
    radius = poly.GetPointData().GetArray("Radius")
    assert [radius.GetValue(k) for k in range(5)] == [1.0, 0.9, 0.8, 0.5, 0.6]
    parent = poly.GetCellData().GetArray("ParentBranchId")
    assert [parent.GetValue(k) for k in range(3)] == [-1, 0, 0]
    assert [poly.GetCellData().GetArray("BranchId").GetValue(k) for k in range(3)] == [0, 1, 2]
    # written by VTK itself, read back as the same tree
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(str(tmp_path / "tree.vtp"))
    writer.SetInputData(poly)
    assert writer.Write() == 1
    back = read_centerlines(tmp_path / "tree.vtp")
    np.testing.assert_array_equal(back.points, tree.points)
    np.testing.assert_array_equal(back.radius, tree.radius)
    assert [b.tolist() for b in back.branches] == [b.tolist() for b in tree.branches]
    assert back.parent.tolist() == [-1, 0, 0]
