#include "convert.hpp"
#include "meshloom/structured/curve.hpp"

namespace meshloom::bindings {

void bind_structured_curve(py::module_& m) {
  using structured::Curve;
  py::class_<Curve>(m, "Curve", "A curve in 2-D or 3-D parametrized by arc-length fraction s in [0, 1].")
      .def_property_readonly("dim", &Curve::dim, "Number of coordinates per point (2 or 3).")
      .def_property_readonly("periodic", &Curve::periodic, "True for a closed (periodic) curve.")
      .def_property_readonly("length", &Curve::length, "Arc length, in the units of the points.")
      .def("points_at", [](const Curve& c, const py::handle& fractions) {
        auto s = to_vector(fractions, "fractions");
        structured::Points out;
        {
          py::gil_scoped_release release;
          out = c.points_at(s);
        }
        return to_numpy(std::move(out));
      }, py::arg("fractions"),
         "float64 array (n, dim) of the points at arc-length fractions (1-D array in [0, 1]).");
  py::class_<structured::Polyline, Curve>(m, "Polyline", "Straight segments through float64 points (n, 2|3).")
      .def(py::init([](const py::handle& points) {
        return new structured::Polyline(to_points(points, "polyline points"));
      }), py::arg("points"));
  py::class_<structured::CubicSpline, Curve>(
      m, "CubicSpline",
      "Interpolating cubic spline (chord-length knots) through float64 points (n, 2|3); natural ends, "
      "or closed and C2 when periodic=True.")
      .def(py::init([](const py::handle& points, bool periodic) {
        return new structured::CubicSpline(to_points(points, "spline points"), periodic);
      }), py::arg("points"), py::arg("periodic") = false);
}

}  // namespace meshloom::bindings
