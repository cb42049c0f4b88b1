#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/structured/hyperbolic.hpp"

namespace meshloom::bindings {
namespace {

structured::MarchEnd march_end(const std::string& name) {
  if (name == "free") return structured::MarchEnd::Free;
  if (name == "constant-x") return structured::MarchEnd::ConstantX;
  if (name == "constant-y") return structured::MarchEnd::ConstantY;
  throw InputError("end condition must be 'free', 'constant-x' or 'constant-y', got '" + name + "'");
}

}  // namespace

void bind_structured_hyperbolic(py::module_& m) {
  m.def("hyperbolic_2d", [](const py::handle& curve, const py::handle& distances, bool periodic,
                            const std::string& start, const std::string& end, double dissipation,
                            int area_smoothing, py::object progress) {
    auto c = to_points(curve, "curve");
    structured::HyperbolicOptions options;
    options.distances = to_vector(distances, "distances");
    options.periodic = periodic;
    options.start = march_end(start);
    options.end = march_end(end);
    options.dissipation = dissipation;
    options.area_smoothing = area_smoothing;
    options.progress = python_progress(progress);
    structured::Grid2 grid;
    {
      py::gil_scoped_release release;
      grid = structured::hyperbolic_2d(c, options);
    }
    return to_numpy(std::move(grid));
  }, py::arg("curve"), py::arg("distances"), py::arg("periodic"), py::arg("start"), py::arg("end"),
     py::arg("dissipation"), py::arg("area_smoothing"), py::arg("progress"),
     "float64 (n[+1], nj, 2) grid marched to the left of a float64 (n, 2) curve.");
}

}  // namespace meshloom::bindings
