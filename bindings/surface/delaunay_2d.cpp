#include <pybind11/stl.h>

#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/surface/delaunay_2d.hpp"

namespace meshloom::bindings {

void bind_surface_delaunay_2d(py::module_& m) {
  m.def("delaunay_2d", [](const py::handle& points) {
    auto p = to_points(points, "points");
    if (p.dim != 2) throw InputError("delaunay_2d needs points of shape (n, 2)");
    std::vector<std::array<double, 2>> pts(p.count);
    for (std::size_t i = 0; i < p.count; ++i) pts[i] = {p.at(i)[0], p.at(i)[1]};
    std::vector<std::array<std::int64_t, 3>> tris;
    {
      py::gil_scoped_release release;
      tris = surface::delaunay_2d(pts);
    }
    return rows_to_numpy(tris);
  }, py::arg("points"), "Delaunay triangles (int64 (m, 3), counter-clockwise) of float64 points (n, 2) (CGAL).");
}

}  // namespace meshloom::bindings
