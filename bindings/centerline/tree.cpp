// The centerline tree type (chapter 7.3): conversion and the structural checks.
#include "centerline/tree.hpp"

#include <pybind11/stl.h>

#include "meshloom/errors.hpp"

namespace meshloom::bindings {

namespace {

std::vector<std::int64_t> to_indices(const py::handle& values, const std::string& what) {
  py::array a = py::array::ensure(values);
  if (!a || a.ndim() != 1 || (a.size() > 0 && a.dtype().kind() != 'i' && a.dtype().kind() != 'u'))
    throw InputError(what + " must be a 1-D array of whole numbers");
  auto ints = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  return std::vector<std::int64_t>(ints.data(), ints.data() + ints.size());
}

}  // namespace

centerline::CenterlineTree to_tree(const py::handle& points, const py::handle& radius, const py::handle& branches,
                                   const py::handle& parent) {
  centerline::CenterlineTree tree;
  auto p = as_double_array(points, "centerline points");
  if (p.ndim() != 2 || p.shape(1) != 3)
    throw InputError("centerline points must have shape (n, 3), got " + shape_text(p));
  tree.points.resize(std::size_t(p.shape(0)));
  for (std::size_t i = 0; i < tree.points.size(); ++i)
    for (int c = 0; c < 3; ++c) tree.points[i][std::size_t(c)] = p.at(py::ssize_t(i), c);
  tree.radius = to_vector(radius, "centerline radius");
  if (!py::isinstance<py::sequence>(branches) || py::isinstance<py::str>(branches))
    throw InputError("centerline branches must be a sequence of index arrays");
  for (const auto& run : branches.cast<py::sequence>())
    tree.branches.push_back(to_indices(run, "a centerline branch"));
  tree.parent = to_indices(parent, "centerline parent");
  centerline::validate(tree);
  return tree;
}

py::dict tree_dict(const centerline::CenterlineTree& tree) {
  py::dict d;
  d["points"] = rows_to_numpy(tree.points);
  d["radius"] = py::array_t<double>(py::ssize_t(tree.radius.size()), tree.radius.data());
  py::list branches;
  for (const auto& run : tree.branches) branches.append(py::array_t<std::int64_t>(py::ssize_t(run.size()), run.data()));
  d["branches"] = branches;
  d["parent"] = py::array_t<std::int64_t>(py::ssize_t(tree.parent.size()), tree.parent.data());
  return d;
}

void bind_centerline_tree(py::module_& m) {
  m.def("validate_tree", [](const py::handle& points, const py::handle& radius, const py::handle& branches,
                            const py::handle& parent) {
    const auto tree = to_tree(points, radius, branches, parent);
    py::list bps;
    for (const auto& bp : centerline::branch_points(tree))
      bps.append(py::make_tuple(bp.point, bp.parent, bp.daughters));
    return py::make_tuple(bps, centerline::end_points(tree));
  }, py::arg("points"), py::arg("radius"), py::arg("branches"), py::arg("parent"),
     "Check a centerline tree (float64 points (n, 3), radius (n,), branches: int64 index arrays, parent "
     "(nb,) int64) and return (branch points as (point, parent, [daughters]), end points). InputError "
     "naming the problem for a malformed tree.");
}

}  // namespace meshloom::bindings
