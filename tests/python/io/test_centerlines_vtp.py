"""Centerline files (.vtp polylines): a tree comes back exactly, with Radius, BranchId and
ParentBranchId as named arrays the PyPI VTK reader sees too; files without a parent array or with
VMTK's radius name are read; bad files and trees are InputErrors naming the problem."""
import numpy as np
import pytest

import meshloom
from meshloom.centerline import CenterlineTree
from meshloom.io import read_centerlines, write_centerlines


def trifurcation():
    """A root along x with three daughters from its end point (index 3)."""
    points = [[0, 0, 0], [1, 0, 0], [2, 0.1, 0], [3, 0, 0], [4, 1, 0], [5, 2, 0], [4, -1, 0], [5, -2, 0.5],
              [4, 0, 1], [5, 0, 2]]
    radius = [2.0, 1.95, 1.9, 1.85, 1.2, 1.1, 1.25, 1.15, 1.0, 0.9]
    return CenterlineTree(points, radius, [[0, 1, 2, 3], [3, 4, 5], [3, 6, 7], [3, 8, 9]], [-1, 0, 0, 0])


@pytest.mark.parametrize("ascii", [False, True])
def test_a_tree_comes_back_exactly(tmp_path, ascii):
    tree = trifurcation()
    path = tmp_path / "cl.vtp"
    write_centerlines(path, tree, point_data={"Speed": np.arange(10.0)}, cell_data={"Length": np.ones(4)},
                      ascii=ascii)
    back = read_centerlines(path)
    assert np.array_equal(back.points, tree.points) and np.array_equal(back.radius, tree.radius)
    assert [b.tolist() for b in back.branches] == [b.tolist() for b in tree.branches]
    assert back.parent.tolist() == [-1, 0, 0, 0]
    assert back.branch_points[0].daughters == (1, 2, 3)
    assert np.array_equal(back.info["point_data"]["Speed"], np.arange(10.0))
    assert np.array_equal(back.info["cell_data"]["Length"], np.ones(4))


def test_the_arrays_are_named_for_vtk_and_the_branches_share_their_point(tmp_path):
    vtk = pytest.importorskip("vtkmodules.vtkIOXML")
    from vtkmodules.util.numpy_support import vtk_to_numpy

    path = tmp_path / "cl.vtp"
    write_centerlines(path, trifurcation())
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    poly = reader.GetOutput()
    assert poly.GetNumberOfLines() == 4 and poly.GetNumberOfPoints() == 10
    assert np.allclose(vtk_to_numpy(poly.GetPointData().GetArray("Radius")), trifurcation().radius)
    assert vtk_to_numpy(poly.GetCellData().GetArray("BranchId")).tolist() == [0, 1, 2, 3]
    assert vtk_to_numpy(poly.GetCellData().GetArray("ParentBranchId")).tolist() == [-1, 0, 0, 0]
    firsts = [poly.GetCell(c).GetPointId(0) for c in range(1, 4)]
    assert firsts == [3, 3, 3] and poly.GetCell(0).GetPointId(3) == 3


def test_a_file_without_parents_and_with_vmtk_radii_is_read(tmp_path):
    """A Y written with VMTK's radius name and no ParentBranchId: the parents come from the ends."""
    vtk = pytest.importorskip("vtkmodules.vtkIOXML")
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData, vtkPolyLine

    pts = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 1, 0], [3, -1, 0]], float)
    poly, points, lines = vtkPolyData(), vtkPoints(), vtkCellArray()
    for p in pts:
        points.InsertNextPoint(*p)
    for run in ([0, 1, 2], [2, 3], [2, 4]):
        line = vtkPolyLine()
        line.GetPointIds().SetNumberOfIds(len(run))
        for k, i in enumerate(run):
            line.GetPointIds().SetId(k, i)
        lines.InsertNextCell(line)
    poly.SetPoints(points)
    poly.SetLines(lines)
    radius = numpy_to_vtk(np.array([1.0, 1.0, 0.9, 0.5, 0.5]))
    radius.SetName("MaximumInscribedSphereRadius")
    poly.GetPointData().AddArray(radius)
    writer = vtk.vtkXMLPolyDataWriter()
    writer.SetFileName(str(tmp_path / "vmtk.vtp"))
    writer.SetInputData(poly)
    writer.Write()
    tree = read_centerlines(tmp_path / "vmtk.vtp")
    assert tree.parent.tolist() == [-1, 0, 0] and np.allclose(tree.radius, [1, 1, 0.9, 0.5, 0.5])


def test_bad_files_and_trees_are_input_errors(tmp_path):
    with pytest.raises(meshloom.InputError, match="CenterlineTree"):
        write_centerlines(tmp_path / "x.vtp", {"points": []})
    with pytest.raises(meshloom.InputError, match="Radius"):
        write_centerlines(tmp_path / "x.vtp", trifurcation(), point_data={"Radius": np.ones(10)})
    with pytest.raises(meshloom.InputError, match="point data 'Speed'"):
        write_centerlines(tmp_path / "x.vtp", trifurcation(), point_data={"Speed": np.ones(3)})
    with pytest.raises(meshloom.InputError, match="not found"):
        read_centerlines(tmp_path / "missing.vtp")
    surface = meshloom.surface.TriangleSurface(np.eye(3), np.array([[0, 1, 2]]))
    meshloom.io.write_surface(tmp_path / "tri.vtp", surface)
    with pytest.raises(meshloom.InputError, match="no polylines"):
        read_centerlines(tmp_path / "tri.vtp")
    path = tmp_path / "cl.vtp"
    write_centerlines(path, trifurcation())
    text = path.read_text().replace('Name="Radius"', 'Name="Width"')
    (tmp_path / "noradius.vtp").write_text(text)
    with pytest.raises(meshloom.InputError, match="no point array 'Radius'"):
        read_centerlines(tmp_path / "noradius.vtp")
    text = path.read_text().replace('Name="ParentBranchId"', 'Name="Other"')
    (tmp_path / "noparent.vtp").write_text(text)  # the parents then come from where the branches end
    assert read_centerlines(tmp_path / "noparent.vtp").parent.tolist() == [-1, 0, 0, 0]
    (tmp_path / "truncated.vtp").write_text(path.read_text()[:400])
    with pytest.raises(meshloom.InputError, match="truncated.vtp"):
        read_centerlines(tmp_path / "truncated.vtp")
