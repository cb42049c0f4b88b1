#pragma once
// The centerline tree of a vessel (chapter 7.3): center points with the vessel radius at each, and
// branches as runs of point indices from a branch point (or the root's end) to the next branch point
// or an end. The branches of one branch point share its point: each daughter's first index is its
// parent's last, so the polylines of a bifurcation meet at one point (trifurcations and more allowed).
// The root branch starts at the tree's root end (the seed, or the largest open end of a surface).
#include <array>
#include <cstdint>
#include <vector>

namespace meshloom::centerline {

using Point = std::array<double, 3>;

struct CenterlineTree {
  std::vector<Point> points;                         // patient space (mm)
  std::vector<double> radius;                        // mm, one per point
  std::vector<std::vector<std::int64_t>> branches;   // point indices, from the root side outward
  std::vector<std::int64_t> parent;                  // parent branch of each, -1 for the root
};

// A branch point: the point the branches meet at, the branch that arrives there and the ones that leave.
struct BranchPoint {
  std::int64_t point = -1;
  std::int64_t parent = -1;
  std::vector<std::int64_t> daughters;
};

// Throws InputError naming the problem unless: points and radii agree in count and are finite, the
// radii positive; every branch has at least 2 points, indices in range, no point twice in a row;
// exactly one root (parent -1) and every other parent an earlier-listed or later branch with no
// cycle; each daughter's first point is its parent's last point; and no point other than a branch
// point belongs to two branches.
void validate(const CenterlineTree& tree);

// The branch points of a valid tree, ordered by the parent's index, daughters in branch order.
std::vector<BranchPoint> branch_points(const CenterlineTree& tree);

// The end points (tree leaves and the root's start), in branch order: the root's first point first.
std::vector<std::int64_t> end_points(const CenterlineTree& tree);

}  // namespace meshloom::centerline
