#pragma once
// Steps 4 and 5 of extract.hpp: each raw branch smoothed and resampled, and the radius measured at
// every output point.
#include <vector>

#include "centerline/extract/graph.hpp"
#include "centerline/extract/slices.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::centerline::extraction {

struct Polyline {
  std::vector<Point> points;
  std::vector<double> radius;
};

// The smoothed branch through raw points with radius estimates, resampled at `spacing` (mm). The
// first (last) point stays where it is when fixed_first (fixed_last).
Polyline smooth_branch(const std::vector<Point>& raw, const std::vector<double>& radius, bool fixed_first,
                       bool fixed_last, double spacing, const ExtractOptions& options);

// Every branch of `tree` smoothed and resampled, with measured radii (branch order kept). A
// daughter's first point is its parent's last, and so is its first radius.
std::vector<Polyline> finish_lines(const RawTree& tree, const Wall& wall, double spacing, const ExtractOptions& options,
                                   const ProgressCallback& progress);

}  // namespace meshloom::centerline::extraction
