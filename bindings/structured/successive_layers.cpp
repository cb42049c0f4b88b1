#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/structured/successive_layers.hpp"

namespace meshloom::bindings {

void bind_structured_successive_layers(py::module_& m) {
  m.def("successive_layers", [](const py::handle& curve, double L, std::size_t N, double s, double epsilon,
                                std::size_t damping, py::object closed, double corner_angle, double corner_factor,
                                std::size_t corner_width, py::object progress) {
    auto points = to_points(curve, "curve_points");
    structured::SuccessiveLayersOptions options;
    options.epsilon = epsilon;
    options.damping = damping;
    options.closure = closed.is_none() ? structured::Closure::Auto
                      : closed.cast<bool>() ? structured::Closure::Closed : structured::Closure::Open;
    options.corner_angle_deg = corner_angle;
    options.corner_factor = corner_factor;
    options.corner_width = corner_width;
    options.progress = python_progress(progress);
    structured::Grid2 grid;
    {
      py::gil_scoped_release release;
      grid = structured::successive_layers(points, L, N, s, options);
    }
    return to_numpy(std::move(grid));
  }, py::arg("curve"), py::arg("L"), py::arg("N"), py::arg("s"), py::arg("epsilon"), py::arg("damping"),
     py::arg("closed"), py::arg("corner_angle"), py::arg("corner_factor"), py::arg("corner_width"),
     py::arg("progress"),
     "float64 (n, N + 1, 2) grid of N successive layers over the curve (n, 2) (copied); closed: None "
     "(closed when the ends coincide), True or False.");
}

}  // namespace meshloom::bindings
