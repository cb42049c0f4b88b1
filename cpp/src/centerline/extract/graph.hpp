#pragma once
// Step 3 of extract.hpp: from center points linked through their tetrahedra to a tree of raw
// polylines (spanning forest, spurs, gaps, branch points, the piece kept, the root).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "meshloom/centerline/extract.hpp"

namespace meshloom::centerline::extraction {

struct GraphNode {
  Point position{};
  double radius = 0;                   // estimate (mm)
  std::array<std::int32_t, 2> cells{};  // tetrahedra it lies on a face of (-1: none)
};

struct RawBranch {
  std::vector<Point> points;   // from the root side outward; a daughter starts at its branch point
  std::vector<double> radius;  // estimates per point (mm)
  std::int64_t parent = -1;
  bool has_daughters = false;  // its last point is a branch point
};

struct RawTree {
  std::vector<RawBranch> branches;  // parents before daughters, the root first
};

// The counts of this stage go into `stats`. MeshingError when no line longer than spur_length
// radii remains.
RawTree build_tree(const std::vector<GraphNode>& nodes, const ExtractOptions& options, ExtractStats& stats);

}  // namespace meshloom::centerline::extraction
