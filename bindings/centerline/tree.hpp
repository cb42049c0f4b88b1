#pragma once
// numpy <-> CenterlineTree, shared by the centerline bindings: points (n, 3) and radius (n,) float64,
// branches a sequence of int64 index arrays, parent (nb,) int64.
#include "convert.hpp"
#include "meshloom/centerline/tree.hpp"

namespace meshloom::bindings {

// The tree from Python arrays (copied) and checked (centerline::validate): InputError naming the
// problem for a wrong shape, dtype or structure.
centerline::CenterlineTree to_tree(const py::handle& points, const py::handle& radius, const py::handle& branches,
                                   const py::handle& parent);

// {"points", "radius", "branches" (list of int64 arrays), "parent"} of a tree.
py::dict tree_dict(const centerline::CenterlineTree& tree);

}  // namespace meshloom::bindings
