#include "convert.hpp"
#include "meshloom/structured/domain_vertex.hpp"

namespace meshloom::bindings {

void bind_structured_domain_vertex(py::module_& m) {
  m.def("domain_vertex_2d", [](const py::handle& vertices, const py::handle& xi, const py::handle& eta) {
    auto v = to_points(vertices, "vertices");
    auto x = to_vector(xi, "xi"), e = to_vector(eta, "eta");
    structured::Grid2 grid;
    {
      py::gil_scoped_release release;
      grid = structured::domain_vertex_2d(v, x, e);
    }
    return to_numpy(std::move(grid));
  }, py::arg("vertices"), py::arg("xi"), py::arg("eta"),
     "float64 (ni, nj, dim) grid from 4 or 8 vertices at parameter distributions xi, eta.");
  m.def("domain_vertex_3d", [](const py::handle& vertices, const py::handle& xi, const py::handle& eta,
                               const py::handle& zeta, py::object progress) {
    auto v = to_points(vertices, "vertices");
    auto x = to_vector(xi, "xi"), e = to_vector(eta, "eta"), z = to_vector(zeta, "zeta");
    auto callback = python_progress(progress);
    structured::Grid3 grid;
    {
      py::gil_scoped_release release;
      grid = structured::domain_vertex_3d(v, x, e, z, callback);
    }
    return to_numpy(std::move(grid));
  }, py::arg("vertices"), py::arg("xi"), py::arg("eta"), py::arg("zeta"), py::arg("progress"),
     "float64 (ni, nj, nk, 3) grid from 8 or 20 vertices.");
}

}  // namespace meshloom::bindings
