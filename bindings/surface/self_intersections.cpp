#include <pybind11/stl.h>

#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/surface/self_intersections.hpp"

namespace meshloom::bindings {

void bind_surface_self_intersections(py::module_& m) {
  m.def("self_intersections", [](const py::handle& points, const py::handle& triangles, py::object progress) {
    const auto p = as_double_array(points, "points");
    if (p.ndim() != 2 || p.shape(1) != 3) throw InputError("self_intersections needs points of shape (n, 3), got " + shape_text(p));
    const auto t = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(triangles);
    if (!t || t.ndim() != 2 || t.shape(1) != 3) throw InputError("self_intersections needs triangles of shape (m, 3)");
    std::vector<std::array<double, 3>> pts(std::size_t(p.shape(0)));
    for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = {p.at(i, 0), p.at(i, 1), p.at(i, 2)};
    std::vector<std::array<std::int64_t, 3>> tris(std::size_t(t.shape(0)));
    for (std::size_t f = 0; f < tris.size(); ++f) tris[f] = {t.at(f, 0), t.at(f, 1), t.at(f, 2)};
    auto cb = python_progress(progress);
    std::vector<std::array<std::int64_t, 2>> pairs;
    {
      py::gil_scoped_release release;
      pairs = surface::self_intersections(pts, tris, cb);
    }
    if (pairs.empty()) return py::array_t<std::int64_t>(std::vector<py::ssize_t>{0, 2});
    return rows_to_numpy(pairs);
  }, py::arg("points"), py::arg("triangles"), py::arg("progress") = py::none(),
     "surface::self_intersections: int64 (k, 2) pairs i < j of triangles that meet elsewhere than in what they "
     "share (exact predicates)");
}

}  // namespace meshloom::bindings
