#include <pybind11/stl.h>

#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/image/contour_volume.hpp"

namespace meshloom::bindings {

void bind_image_contour_volume(py::module_& m) {
  m.def("contour_volume", [](const py::handle& values, std::array<double, 3> spacing,
                             std::array<double, 3> origin, double iso) {
    auto a = as_double_array(values, "values");
    if (a.ndim() != 3) throw InputError("values must be a 3-D array indexed [i, j, k]");
    // numpy [i, j, k] C order has k fastest; VTK wants x fastest, so pass the reversed view.
    const std::array<std::size_t, 3> dims = {std::size_t(a.shape(2)), std::size_t(a.shape(1)), std::size_t(a.shape(0))};
    const std::array<double, 3> sp = {spacing[2], spacing[1], spacing[0]};
    const std::array<double, 3> org = {origin[2], origin[1], origin[0]};
    TriangleSurface surface;
    {
      py::gil_scoped_release release;
      surface = image::contour_volume(a.data(), dims, sp, org, iso);
    }
    for (auto& p : surface.points) std::swap(p[0], p[2]);  // back to (i, j, k) axis order
    for (auto& t : surface.triangles) std::swap(t[1], t[2]);  // the axis swap mirrors orientation
    return py::make_tuple(rows_to_numpy(surface.points), rows_to_numpy(surface.triangles));
  }, py::arg("values"), py::arg("spacing"), py::arg("origin"), py::arg("iso"),
     "(points float64 (n, 3), triangles int64 (m, 3)) of the iso-surface of a 3-D array (VTK).");
}

}  // namespace meshloom::bindings
