#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <string>

#include "meshloom/errors.hpp"
#include "meshloom/image/contour_volume.hpp"

namespace meshloom::image {

TriangleSurface contour_volume(const double* values, const std::array<std::size_t, 3>& dims,
                               const std::array<double, 3>& spacing,
                               const std::array<double, 3>& origin, double iso) {
  for (int d = 0; d < 3; ++d) {
    require(dims[d] >= 2, "contour_volume: the volume needs at least 2 samples along axis " +
                              std::to_string(d));
    require(spacing[d] > 0, "contour_volume: spacing must be positive along axis " + std::to_string(d));
  }
  const std::size_t count = dims[0] * dims[1] * dims[2];
  require_finite(values, count, "contour_volume values");

  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(int(dims[0]), int(dims[1]), int(dims[2]));
  image->SetSpacing(spacing.data());
  image->SetOrigin(origin.data());
  auto scalars = vtkSmartPointer<vtkDoubleArray>::New();
  // VTK reads our buffer in place (save = 1: VTK must not free it).
  scalars->SetArray(const_cast<double*>(values), vtkIdType(count), 1);
  scalars->SetName("values");
  image->GetPointData()->SetScalars(scalars);

  auto contour = vtkSmartPointer<vtkFlyingEdges3D>::New();
  contour->SetInputData(image);
  contour->SetValue(0, iso);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->Update();
  vtkPolyData* poly = contour->GetOutput();

  TriangleSurface surface;
  surface.points.resize(std::size_t(poly->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double p[3];
    poly->GetPoint(i, p);
    surface.points[std::size_t(i)] = {p[0], p[1], p[2]};
  }
  vtkCellArray* polys = poly->GetPolys();
  auto ids = vtkSmartPointer<vtkIdList>::New();
  surface.triangles.reserve(std::size_t(polys->GetNumberOfCells()));
  // GetCellAtId is the random-access API of VTK >= 9.0 (InitTraversal/GetNextCell are legacy).
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c) {
    polys->GetCellAtId(c, ids);
    if (ids->GetNumberOfIds() != 3) continue;
    surface.triangles.push_back({ids->GetId(0), ids->GetId(1), ids->GetId(2)});
  }
  return surface;
}

}  // namespace meshloom::image
