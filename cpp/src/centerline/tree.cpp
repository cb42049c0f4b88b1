#include "meshloom/centerline/tree.hpp"

#include <cmath>
#include <string>

#include "meshloom/errors.hpp"

namespace meshloom::centerline {

void validate(const CenterlineTree& tree) {
  const std::size_t n = tree.points.size();
  require(tree.radius.size() == n, "centerline tree: " + std::to_string(n) + " points but " +
                                       std::to_string(tree.radius.size()) + " radii");
  for (std::size_t i = 0; i < n; ++i) {
    require_finite(tree.points[i].data(), 3, "centerline point " + std::to_string(i));
    require(std::isfinite(tree.radius[i]) && tree.radius[i] > 0,
            "centerline radius " + std::to_string(i) + " must be positive and finite");
  }
  const std::size_t nb = tree.branches.size();
  require(nb > 0, "centerline tree: no branches");
  require(tree.parent.size() == nb, "centerline tree: " + std::to_string(nb) + " branches but " +
                                        std::to_string(tree.parent.size()) + " parents");
  std::vector<int> owners(n, 0);
  std::size_t roots = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const auto& run = tree.branches[b];
    const std::string name = "centerline branch " + std::to_string(b);
    require(run.size() >= 2, name + " has fewer than 2 points");
    for (std::size_t k = 0; k < run.size(); ++k) {
      require(run[k] >= 0 && std::size_t(run[k]) < n, name + " has point index " + std::to_string(run[k]) +
                                                          " outside 0.." + std::to_string(n - 1));
      require(k == 0 || run[k] != run[k - 1], name + " repeats point " + std::to_string(run[k]));
      // A daughter's first point is its parent's last: counted with the parent.
      if (k > 0 || tree.parent[b] < 0) ++owners[std::size_t(run[k])];
    }
    const std::int64_t p = tree.parent[b];
    if (p < 0) {
      require(p == -1, name + " has parent " + std::to_string(p) + " (-1 for the root)");
      ++roots;
      continue;
    }
    require(std::size_t(p) < nb && std::size_t(p) != b, name + " has parent " + std::to_string(p) +
                                                            ", not another branch");
    require(run.front() == tree.branches[std::size_t(p)].back(),
            name + " does not start at the last point of its parent branch " + std::to_string(p));
  }
  require(roots == 1, "centerline tree: " + std::to_string(roots) + " root branches (parent -1), one expected");
  for (std::size_t b = 0; b < nb; ++b) {  // walking up the parents reaches the root
    std::size_t steps = 0;
    for (std::int64_t p = std::int64_t(b); p >= 0; p = tree.parent[std::size_t(p)])
      require(++steps <= nb, "centerline tree: the parents of branch " + std::to_string(b) + " form a cycle");
  }
  for (std::size_t i = 0; i < n; ++i)
    require(owners[i] <= 1, "centerline point " + std::to_string(i) + " belongs to " + std::to_string(owners[i]) +
                                " branches but is not where they branch");
}

std::vector<BranchPoint> branch_points(const CenterlineTree& tree) {
  std::vector<BranchPoint> out;
  for (std::size_t b = 0; b < tree.branches.size(); ++b) {
    BranchPoint bp{tree.branches[b].back(), std::int64_t(b), {}};
    for (std::size_t d = 0; d < tree.branches.size(); ++d)
      if (tree.parent[d] == std::int64_t(b)) bp.daughters.push_back(std::int64_t(d));
    if (!bp.daughters.empty()) out.push_back(std::move(bp));
  }
  return out;
}

std::vector<std::int64_t> end_points(const CenterlineTree& tree) {
  std::vector<std::int64_t> out;
  std::vector<bool> has_daughter(tree.branches.size(), false);
  for (std::size_t b = 0; b < tree.branches.size(); ++b) {
    if (tree.parent[b] < 0) out.insert(out.begin(), tree.branches[b].front());
    else has_daughter[std::size_t(tree.parent[b])] = true;
  }
  for (std::size_t b = 0; b < tree.branches.size(); ++b)
    if (!has_daughter[b]) out.push_back(tree.branches[b].back());
  return out;
}

}  // namespace meshloom::centerline
