#include "centerline/extract/wall.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "centerline/extract/vec.hpp"
#include "internal/parallel.hpp"

namespace meshloom::centerline::extraction {

double median_spacing(const std::vector<Point>& points, std::size_t sample) {
  if (points.size() < 2) return 0;
  // Cells of the box's volume per point: wall points lie on surfaces, so a cell holds more than one
  // and a point's nearest neighbour lies in its own cell or the next ones.
  Point lo = points.front(), hi = points.front();
  for (const Point& p : points)
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  double volume = 1;
  const double diagonal = distance(lo, hi);
  for (std::size_t a = 0; a < 3; ++a) volume *= std::max(hi[a] - lo[a], 1e-3 * diagonal);
  double cell = std::cbrt(volume / double(points.size()));
  const PointGrid grid(points, cell);
  cell = grid.cell();
  const std::size_t stride = std::max<std::size_t>(1, points.size() / sample);
  std::vector<double> nearest;
  for (std::size_t i = 0; i < points.size(); i += stride) {
    double best = std::numeric_limits<double>::infinity();
    grid.visit_box(points[i], cell, [&](std::uint32_t j) {
      const double d = distance(points[i], points[j]);
      if (j != i && d > 0) best = std::min(best, d);
    });
    if (best <= cell) nearest.push_back(best);
  }
  return median_of(std::move(nearest));
}

WallTest wall_test(const std::vector<Point>& points, const std::vector<Point>& inward, const PointGrid& grid,
                   double spacing, const ProgressCallback& callback) {
  const double reach = kWallReach * spacing, cos_wall = std::cos(kWallAngle * M_PI / 180);
  const double sin_tangent = std::sin(kWallTangent * M_PI / 180);
  std::vector<char> keep(points.size(), 0);
  std::vector<signed char> bend(points.size(), 0);
  const std::size_t chunk = 1024, chunks = (points.size() + chunk - 1) / chunk;
  Progress progress(callback, "centerlines: wall test", chunks);
  internal::parallel_for(chunks, [&](std::size_t c) {
    for (std::size_t i = c * chunk; i < std::min(points.size(), (c + 1) * chunk); ++i) {
      std::size_t near = 0, agree = 0;
      double towards = 0;
      grid.visit_box(points[i], reach, [&](std::uint32_t j) {
        const Point d = points[j] - points[i];
        const double l = length(d);
        const double ahead = d | inward[i];
        if (j == i || l > reach || l == 0 || ahead > sin_tangent * l) return;  // across the lumen
        ++near;
        if (ahead >= -sin_tangent * l) towards += ahead;
        if (ahead >= -sin_tangent * l && (inward[i] | inward[j]) >= cos_wall) ++agree;
      });
      keep[i] = agree >= 2 && 2 * agree >= near;
      bend[i] = towards > 0 ? 1 : towards < 0 ? -1 : 0;
    }
  }, progress);
  WallTest out;
  for (signed char b : bend) {
    out.curving_towards += b > 0;
    out.curving_away += b < 0;
  }
  out.keep = std::move(keep);
  return out;
}

}  // namespace meshloom::centerline::extraction
