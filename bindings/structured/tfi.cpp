#include <pybind11/stl.h>

#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/structured/tfi.hpp"

namespace meshloom::bindings {
namespace {

structured::Parametrization parametrization(const std::string& name) {
  if (name == "arclength") return structured::Parametrization::ArcLength;
  if (name == "uniform") return structured::Parametrization::Uniform;
  throw InputError("parametrization must be 'arclength' or 'uniform', got '" + name + "'");
}

structured::TfiOrder order(const std::string& name) {
  if (name == "boolean") return structured::TfiOrder::BooleanSum;
  if (name == "xi-first") return structured::TfiOrder::XiFirst;
  if (name == "eta-first") return structured::TfiOrder::EtaFirst;
  throw InputError("order must be 'boolean', 'xi-first' or 'eta-first', got '" + name + "'");
}

}  // namespace

void bind_structured_tfi(py::module_& m) {
  m.def("tfi_2d", [](const py::handle& bottom, const py::handle& right, const py::handle& top,
                     const py::handle& left, const std::string& param, const std::string& ord,
                     std::array<double, 4> spacing, py::object progress) {
    auto b = to_points(bottom, "bottom"), r = to_points(right, "right"), t = to_points(top, "top"),
         l = to_points(left, "left");
    structured::Tfi2dOptions options;
    options.parametrization = parametrization(param);
    options.order = order(ord);
    options.orthogonal_spacing = spacing;
    options.progress = python_progress(progress);
    structured::Grid2 grid;
    {
      py::gil_scoped_release release;
      grid = structured::tfi_2d(b, r, t, l, options);
    }
    return to_numpy(std::move(grid));
  }, py::arg("bottom"), py::arg("right"), py::arg("top"), py::arg("left"), py::arg("parametrization"),
     py::arg("order"), py::arg("orthogonal_spacing"), py::arg("progress"),
     "float64 (ni, nj, dim) transfinite interpolation of four counter-clockwise sides.");

  m.def("tfi_3d", [](const py::handle& imin, const py::handle& imax, const py::handle& jmin,
                     const py::handle& jmax, const py::handle& kmin, const py::handle& kmax,
                     const std::string& param, std::array<double, 6> spacing, py::object progress) {
    structured::BlockFaces faces{to_grid2(imin, "imin"), to_grid2(imax, "imax"), to_grid2(jmin, "jmin"),
                                 to_grid2(jmax, "jmax"), to_grid2(kmin, "kmin"), to_grid2(kmax, "kmax")};
    structured::Tfi3dOptions options;
    options.parametrization = parametrization(param);
    options.orthogonal_spacing = spacing;
    options.progress = python_progress(progress);
    structured::Grid3 grid;
    {
      py::gil_scoped_release release;
      grid = structured::tfi_3d(faces, options);
    }
    return to_numpy(std::move(grid));
  }, py::arg("imin"), py::arg("imax"), py::arg("jmin"), py::arg("jmax"), py::arg("kmin"), py::arg("kmax"),
     py::arg("parametrization"), py::arg("orthogonal_spacing"), py::arg("progress"),
     "float64 (ni, nj, nk, 3) transfinite interpolation of six block faces.");
}

}  // namespace meshloom::bindings
