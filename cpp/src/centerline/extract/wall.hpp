#pragma once
// The wall points (steps 1, 2 and 5 of extract.hpp): their spacing, the wall test that leaves out
// stray points, and what the slices read from them.
#include <vector>

#include "centerline/extract/point_grid.hpp"
#include "meshloom/centerline/tree.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::centerline::extraction {

// The wall test: of the points within kWallReach median spacings of a point and within
// kWallTangent degrees of its tangent plane (the plane normal to its vector), at least two, and at
// least half, have vectors within kWallAngle degrees of its own. A wall point's neighbours along
// the wall agree with it (the opposite wall of a thin vessel lies along its normal, out of the
// band); a stray point in the lumen or near the wall has neighbours with other vectors in its
// tangent band, or none; the few points of a noise voxel turn their vectors faster than a wall.
constexpr double kWallReach = 2.5;
constexpr double kWallAngle = 60;
constexpr double kWallTangent = 30;

// The median distance of a point to its nearest neighbour (mm), from a sample of at most `sample`
// points taken at a fixed stride (the same points for the same input); 0 when no two points are
// within reach of each other.
double median_spacing(const std::vector<Point>& points, std::size_t sample = 4096);

struct Wall {
  const std::vector<Point>& points;
  const std::vector<Point>& inward;
  const PointGrid& grid;
  double half_thickness;  // of a slice (mm)
  double cos_angle;       // a wall point supports a centre when its vector points at it this closely
};

struct WallTest {
  std::vector<char> keep;  // which points pass
  // Points whose neighbours in the tangent band lie on the side their vector points to (the wall
  // curves towards it, as a vessel's does towards its inside), and the others: a vote on whether
  // the vectors point in or out, for the error messages.
  std::size_t curving_towards = 0, curving_away = 0;
};

// The wall test on a grid of cells of at least kWallReach spacings, in parallel.
WallTest wall_test(const std::vector<Point>& points, const std::vector<Point>& inward, const PointGrid& grid,
                   double spacing, const ProgressCallback& progress);

}  // namespace meshloom::centerline::extraction
