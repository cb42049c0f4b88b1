// Centerlines from boundary points with inward vectors (chapter 7.3.2): conversion, the options as
// keyword arguments (their defaults are ExtractOptions'), the GIL released around the C++ call.
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <complex>
#include <optional>
#include <string>

#include "centerline/tree.hpp"
#include "meshloom/centerline/extract.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::bindings {

namespace {

std::vector<centerline::Point> to_rows(const py::handle& array, const std::string& what) {
  auto a = as_double_array(array, what);
  if (a.ndim() != 2 || a.shape(1) != 3) throw InputError(what + " must have shape (n, 3), got " + shape_text(a));
  std::vector<centerline::Point> rows(std::size_t(a.shape(0)));
  std::copy(a.data(), a.data() + a.size(), rows.empty() ? nullptr : rows.front().data());
  return rows;
}

std::array<centerline::Point, 3> to_three(const py::handle& array, const std::string& what) {
  const auto rows = to_rows(array, what);
  if (rows.size() != 3) throw InputError(what + " must have shape (3, 3), got (" + std::to_string(rows.size()) + ", 3)");
  return {rows[0], rows[1], rows[2]};
}

py::dict stats_dict(const centerline::ExtractStats& s) {
  using S = centerline::ExtractStats;
  static const std::pair<const char*, std::size_t S::*> counts[] = {
      {"points", &S::points}, {"outliers_removed", &S::outliers_removed}, {"duplicate_points", &S::duplicate_points},
      {"tetrahedra", &S::tetrahedra}, {"inside_tetrahedra", &S::inside_tetrahedra}, {"faces", &S::faces},
      {"cross_section_faces", &S::cross_section_faces}, {"singular_faces", &S::singular_faces},
      {"center_points", &S::center_points}, {"noise_rejected", &S::noise_rejected}, {"links", &S::links},
      {"gaps_closed", &S::gaps_closed}, {"spurs_removed", &S::spurs_removed},
      {"branch_points_merged", &S::branch_points_merged}, {"pieces_dropped", &S::pieces_dropped}};
  static const std::pair<const char*, double S::*> seconds[] = {
      {"wall", &S::seconds_wall}, {"delaunay", &S::seconds_delaunay}, {"faces", &S::seconds_faces},
      {"noise", &S::seconds_noise}, {"graph", &S::seconds_graph}, {"lines", &S::seconds_lines},
      {"total", &S::seconds_total}};
  py::dict d, t;
  for (const auto& [name, member] : counts) d[name] = s.*member;
  d["point_spacing"] = s.point_spacing;
  d["length_dropped"] = s.length_dropped;
  for (const auto& [name, member] : seconds) t[name] = s.*member;
  d["seconds"] = t;
  return d;
}

const char* type_name(centerline::SingularityType t) {
  switch (t) {
    case centerline::SingularityType::degenerate: return "degenerate";
    case centerline::SingularityType::saddle: return "saddle";
    case centerline::SingularityType::node: return "node";
    case centerline::SingularityType::focus: return "focus";
    case centerline::SingularityType::centre: return "centre";
  }
  return "degenerate";
}

}  // namespace

void bind_centerline_extract(py::module_& m) {
  const centerline::ExtractOptions d;
  m.def("extract_centerlines", [](const py::handle& points, const py::handle& inward, const py::object& root,
                                  double cross_section_threshold, double min_isotropy, double max_vector_angle,
                                  int sectors, int min_directions, double slice_thickness, double gap_distance,
                                  double gap_angle, double spur_length, double smoothing, double max_shift,
                                  double spacing, py::object progress) {
    const auto p = to_rows(points, "points");
    const auto v = to_rows(inward, "inward");
    centerline::ExtractOptions o;
    if (!root.is_none()) {
      const auto r = to_vector(root, "root");
      if (r.size() != 3) throw InputError("root must be 3 coordinates (mm), got " + std::to_string(r.size()));
      o.root = centerline::Point{r[0], r[1], r[2]};
    }
    o.cross_section_threshold = cross_section_threshold;
    o.min_isotropy = min_isotropy;
    o.max_vector_angle = max_vector_angle;
    o.sectors = sectors;
    o.min_directions = min_directions;
    o.slice_thickness = slice_thickness;
    o.gap_distance = gap_distance;
    o.gap_angle = gap_angle;
    o.spur_length = spur_length;
    o.smoothing = smoothing;
    o.max_shift = max_shift;
    o.spacing = spacing;
    auto cb = python_progress(progress);
    centerline::ExtractResult result;
    {
      py::gil_scoped_release release;
      result = centerline::extract_centerlines(p, v, o, cb);
    }
    return py::make_tuple(tree_dict(result.tree), stats_dict(result.stats));
  }, py::arg("points"), py::arg("inward"), py::arg("root") = py::none(),
     py::arg("cross_section_threshold") = d.cross_section_threshold, py::arg("min_isotropy") = d.min_isotropy,
     py::arg("max_vector_angle") = d.max_vector_angle, py::arg("sectors") = d.sectors,
     py::arg("min_directions") = d.min_directions, py::arg("slice_thickness") = d.slice_thickness,
     py::arg("gap_distance") = d.gap_distance, py::arg("gap_angle") = d.gap_angle,
     py::arg("spur_length") = d.spur_length, py::arg("smoothing") = d.smoothing, py::arg("max_shift") = d.max_shift,
     py::arg("spacing") = d.spacing, py::arg("progress") = py::none(),
     "(tree dict, diagnostics dict): the centerline tree of the vessel whose wall carries points (float64 "
     "(n, 3) mm, copied) with unit inward vectors (float64 (n, 3)). root: 3 coordinates (mm) or None. The "
     "options are meshloom::centerline::ExtractOptions (see meshloom/centerline/extract.hpp). The tree dict "
     "as validate_tree takes it; diagnostics: counts per stage and 'seconds' per stage.");
  m.def("face_singularity", [](const py::handle& corners, const py::handle& vectors) {
    const auto f = centerline::face_singularity(to_three(corners, "corners"), to_three(vectors, "vectors"));
    py::dict out;
    out["type"] = type_name(f.type);
    out["attracting"] = f.attracting;
    out["inside"] = f.inside;
    out["position"] = py::make_tuple(f.position[0], f.position[1], f.position[2]);
    out["barycentric"] = py::make_tuple(f.barycentric[0], f.barycentric[1], f.barycentric[2]);
    out["eigenvalues"] = py::make_tuple(py::cast(std::complex<double>(f.eigenvalues_real[0], f.eigenvalues_imag[0])),
                                        py::cast(std::complex<double>(f.eigenvalues_real[1], f.eigenvalues_imag[1])));
    out["isotropy"] = f.isotropy;
    return out;
  }, py::arg("corners"), py::arg("vectors"),
     "The zero of the linear field taking vectors (float64 (3, 3)) at a face's corners (float64 (3, 3), mm), "
     "projected onto the face: dict with type ('degenerate', 'saddle', 'node', 'focus', 'centre'), "
     "attracting, inside, position, barycentric, eigenvalues (complex, of the 2x2 Jacobian, 1/mm), isotropy.");
}

}  // namespace meshloom::bindings
