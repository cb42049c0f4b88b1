// Segment table, branch-point angles and reconstruction of a centerline tree (chapter 7.3.3):
// conversion only (meshloom/centerline/reconstruct.hpp).
#include <pybind11/stl.h>

#include <type_traits>

#include "centerline/tree.hpp"
#include "meshloom/centerline/reconstruct.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::bindings {
namespace {

using namespace pybind11::literals;

py::dict direction_dict(const centerline::BranchDirection& d) {
  return py::dict("branch"_a = d.branch, "direction"_a = py::array_t<double>(3, d.direction.data()),
                  "fit_begin"_a = d.fit_begin, "fit_end"_a = d.fit_end, "shortened"_a = d.shortened,
                  "radius"_a = d.radius);
}

}  // namespace

void bind_centerline_reconstruct(py::module_& m) {
  m.def("segment_table", [](const py::handle& points, const py::handle& radius, const py::handle& branches,
                            const py::handle& parent) {
    const auto tree = to_tree(points, radius, branches, parent);
    const auto rows = centerline::segment_table(tree);
    const auto n = py::ssize_t(rows.size());
    using S = centerline::Segment;
    py::dict out;
    auto column = [&](const char* name, auto member) {  // int64 indices and counts, float64 measures
      using T = std::conditional_t<std::is_floating_point_v<std::decay_t<decltype(S{}.*member)>>, double, std::int64_t>;
      py::array_t<T> a(n);
      for (py::ssize_t r = 0; r < n; ++r) a.mutable_at(r) = T(rows[std::size_t(r)].*member);
      out[name] = a;
    };
    for (auto [name, member] : {std::pair{"branch", &S::branch}, {"parent", &S::parent},
                                {"first_point", &S::first_point}, {"last_point", &S::last_point}})
      column(name, member);
    column("points", &S::points);
    for (auto [name, member] : {std::pair{"length", &S::length}, {"chord", &S::chord}, {"tortuosity", &S::tortuosity},
                                {"mean_radius", &S::mean_radius}, {"min_radius", &S::min_radius},
                                {"max_radius", &S::max_radius}, {"volume", &S::volume},
                                {"lateral_area", &S::lateral_area}})
      column(name, member);
    return out;
  }, py::arg("points"), py::arg("radius"), py::arg("branches"), py::arg("parent"),
     "The segment table of a centerline tree (float64 points (n, 3) mm, radius (n,) mm, branches: int64 index "
     "arrays, parent (nb,) int64) as a dict of columns, one entry per branch: int64 branch, parent, first_point, "
     "last_point, points; float64 length, chord (mm), tortuosity, mean_radius, min_radius, max_radius (mm), "
     "volume (mm^3), lateral_area (mm^2). InputError for a malformed tree.");

  m.def("branch_point_angles", [](const py::handle& points, const py::handle& radius, const py::handle& branches,
                                  const py::handle& parent, double fit_from, double fit_to) {
    const auto tree = to_tree(points, radius, branches, parent);
    const auto found = centerline::branch_point_angles(tree, {fit_from, fit_to});
    py::list out;
    for (const auto& b : found) {
      py::list daughters, pairs;
      for (const auto& x : b.daughters) daughters.append(direction_dict(x));
      for (const auto& p : b.daughter_angles) pairs.append(py::make_tuple(p.first, p.second, p.angle));
      out.append(py::dict("point"_a = b.point, "position"_a = py::array_t<double>(3, b.position.data()),
                          "radius"_a = b.radius, "fit_from"_a = b.fit_from, "fit_to"_a = b.fit_to,
                          "parent"_a = direction_dict(b.parent), "daughters"_a = daughters,
                          "parent_angles"_a = b.parent_angles, "daughter_angles"_a = pairs));
    }
    return out;
  }, py::arg("points"), py::arg("radius"), py::arg("branches"), py::arg("parent"), py::arg("fit_from") = 1.0,
     py::arg("fit_to") = 3.0,
     "Per branch point (dict): point, position (3,) mm, radius mm, fit_from / fit_to (mm), parent and daughters "
     "(dicts: branch, unit direction (3,), fit_begin, fit_end mm, shortened, radius mm), parent_angles (degrees, one "
     "per daughter), daughter_angles [(i, j, degrees)] for every pair. fit_from, fit_to: the fit window in radii "
     "at the branch point. InputError for a malformed tree or window.");

  m.def("reconstruct_tree", [](const py::handle& points, const py::handle& radius, const py::handle& branches,
                               const py::handle& parent, double resolution, bool round_ends,
                               double max_evaluations, py::object progress) {
    const auto tree = to_tree(points, radius, branches, parent);
    centerline::ReconstructOptions o;
    o.resolution = resolution;
    o.ends = round_ends ? centerline::EndShape::Round : centerline::EndShape::Flat;
    o.max_evaluations = max_evaluations;
    auto cb = python_progress(progress);
    centerline::Reconstruction r;
    {
      py::gil_scoped_release release;
      r = centerline::reconstruct_tree(tree, o, cb);
    }
    return py::dict("points"_a = rows_to_numpy(r.surface.points), "triangles"_a = rows_to_numpy(r.surface.triangles),
                    "volume"_a = r.volume, "area"_a = r.area, "resolution"_a = r.resolution, "blocks"_a = r.blocks,
                    "evaluations"_a = r.evaluations);
  }, py::arg("points"), py::arg("radius"), py::arg("branches"), py::arg("parent"), py::arg("resolution") = 0.0,
     py::arg("round_ends") = false, py::arg("max_evaluations") = centerline::ReconstructOptions{}.max_evaluations,
     py::arg("progress") = py::none(),
     "The tree's frusta and balls as one closed, 2-manifold, outward surface: dict with points float64 (n, 3) mm, "
     "triangles int64 (m, 3), volume mm^3, area mm^2, resolution mm (the lattice spacing used; 0 asks for the "
     "smallest radius / 4), blocks, evaluations. round_ends: half-balls on the ends, else flat end discs. Releases "
     "the GIL; progress a callable (fraction, stage) or None. InputError for a malformed tree or option.");
}

}  // namespace meshloom::bindings
