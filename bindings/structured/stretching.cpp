#include "convert.hpp"
#include "meshloom/structured/stretching.hpp"

namespace meshloom::bindings {

void bind_structured_stretching(py::module_& m) {
  m.def("uniform", [](std::size_t n) { return to_numpy(structured::uniform(n)); }, py::arg("n"));
  m.def("exponential", [](double L, std::size_t N, double s) { return to_numpy(structured::exponential(L, N, s)); },
        py::arg("L"), py::arg("N"), py::arg("s"));
  m.def("geometric", [](std::size_t n, double first, double length) {
    return to_numpy(structured::geometric(n, first, length));
  }, py::arg("n"), py::arg("first_spacing"), py::arg("length"));
  m.def("geometric_ratio", &structured::geometric_ratio, py::arg("n"), py::arg("first_spacing"), py::arg("length"));
  m.def("tanh_one_sided", [](std::size_t n, double first, double length) {
    return to_numpy(structured::tanh_one_sided(n, first, length));
  }, py::arg("n"), py::arg("first_spacing"), py::arg("length"));
  m.def("tanh_two_sided", [](std::size_t n, double first, double last, double length) {
    return to_numpy(structured::tanh_two_sided(n, first, last, length));
  }, py::arg("n"), py::arg("first_spacing"), py::arg("last_spacing"), py::arg("length"));
  m.def("ramped_tanh", [](std::size_t n, double first, double growth, double blend, double last, double length) {
    return to_numpy(structured::ramped_tanh(n, first, growth, blend, last, length));
  }, py::arg("n"), py::arg("first_spacing"), py::arg("growth"), py::arg("blend_spacing"), py::arg("last_spacing"),
     py::arg("length"),
     "float64 (n,) positions 0..1: spacings from first_spacing growing by at most growth (> 1) to blend_spacing, "
     "then tanh_two_sided to last_spacing (spacings in the units of length).");
  m.def("validate_distribution", [](const py::handle& positions) {
    structured::validate_distribution(to_vector(positions, "distribution"), "distribution");
  }, py::arg("positions"));
}

}  // namespace meshloom::bindings
