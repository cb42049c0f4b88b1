#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/airfoil/section.hpp"

namespace meshloom::bindings {
namespace {

py::dict airfoil_dict(airfoil::Airfoil&& a) {
  py::dict out;
  out["points"] = to_numpy(std::move(a.points));
  out["base"] = a.base.count ? py::object(to_numpy(std::move(a.base))) : py::object(py::none());
  out["chord"] = a.chord;
  out["sharp_te"] = a.sharp_te;
  out["le_index"] = a.le_index;
  out["reversed"] = a.reversed;
  py::list notes;
  for (const auto& note : a.notes) notes.append(py::str(note));
  out["notes"] = notes;
  out["name"] = a.name;
  return out;
}

airfoil::AirfoilOptions options(double max_te_gap, double sharp_tolerance) {
  airfoil::AirfoilOptions o;
  o.max_te_gap = max_te_gap;
  o.sharp_tolerance = sharp_tolerance;
  return o;
}

constexpr const char* kAirfoilDict =
    "a dict with points (float64 (n, 2), Selig order), base (float64 (m, 2) lower TE -> upper TE, or None), "
    "chord, sharp_te, le_index, reversed, notes (list of str) and name";

}  // namespace

void bind_airfoil_section(py::module_& m) {
  using airfoil::NacaSection;
  m.def("make_airfoil", [](const py::handle& points, double max_te_gap, double sharp_tolerance, std::string name) {
    auto p = to_points(points, "airfoil contour");
    airfoil::Airfoil a;
    {
      py::gil_scoped_release release;
      a = airfoil::make_airfoil(std::move(p), options(max_te_gap, sharp_tolerance), std::move(name));
    }
    return airfoil_dict(std::move(a));
  }, py::arg("points"), py::arg("max_te_gap"), py::arg("sharp_tolerance"), py::arg("name"),
     (std::string("Checks a float64 (n, 2) contour (copied) and returns ") + kAirfoilDict + ".").c_str());
  m.def("redistribute_airfoil", [](const py::handle& points, std::size_t n, double le_spacing, double te_spacing,
                                   std::size_t n_base, double max_te_gap, double sharp_tolerance, double te_growth,
                                   double te_blend_spacing) {
    auto p = to_points(points, "airfoil contour");
    airfoil::Airfoil a;
    {
      py::gil_scoped_release release;
      a = airfoil::redistribute(airfoil::make_airfoil(std::move(p), options(max_te_gap, sharp_tolerance)),
                                   n, le_spacing, te_spacing, n_base, te_growth, te_blend_spacing);
    }
    return airfoil_dict(std::move(a));
  }, py::arg("points"), py::arg("n"), py::arg("le_spacing"), py::arg("te_spacing"), py::arg("n_base"),
     py::arg("max_te_gap"), py::arg("sharp_tolerance"), py::arg("te_growth") = 0.0,
     py::arg("te_blend_spacing") = 0.0,
     (std::string("Checks the contour (float64 (n, 2), copied), moves n points onto its spline with LE/TE "
                  "clustering (spacings in chords; te_growth > 1: a geometric ramp from te_spacing to "
                  "te_blend_spacing at each TE, 0: none) and returns ") + kAirfoilDict + ".").c_str());
  py::class_<NacaSection>(m, "NacaSection",
                          "A NACA 4- or 5-digit section (e.g. '0012', '2412', '23012', reflexed '23112'): chord 1, "
                          "LE at (0, 0).")
      .def(py::init<const std::string&>(), py::arg("code"))
      .def_property_readonly("name", &NacaSection::name, "'NACA 2412'.")
      .def_property_readonly("thickness", &NacaSection::thickness, "Maximum thickness in chords (TT / 100).")
      .def("half_thickness", [](const NacaSection& s, const py::handle& x, bool sharp_te) {
        auto xs = to_vector(x, "x");
        for (double& v : xs) v = s.half_thickness(v, sharp_te);
        return to_numpy(std::move(xs));
      }, py::arg("x"), py::arg("sharp_te") = true,
         "float64 (n,): half thickness at chord positions x (1-D, in [0, 1]); sharp_te uses -0.1036 for the x^4 "
         "coefficient, else the standard -0.1015.")
      .def("camber", [](const NacaSection& s, const py::handle& x) {
        auto xs = to_vector(x, "x");
        std::vector<double> yc(xs.size()), slope(xs.size());
        for (std::size_t i = 0; i < xs.size(); ++i) {
          const auto c = s.camber(xs[i]);
          yc[i] = c[0];
          slope[i] = c[1];
        }
        return py::make_tuple(to_numpy(std::move(yc)), to_numpy(std::move(slope)));
      }, py::arg("x"), "(yc, dyc/dx), two float64 (n,) arrays at chord positions x (1-D, in [0, 1]).")
      .def("contour", [](const NacaSection& s, std::size_t points_per_side, bool sharp_te) {
        return to_numpy(s.contour(points_per_side, sharp_te));
      }, py::arg("points_per_side"), py::arg("sharp_te") = true,
         "float64 (2 points_per_side - 1, 2): the analytic contour in Selig order at cosine-spaced stations.");
}

}  // namespace meshloom::bindings
