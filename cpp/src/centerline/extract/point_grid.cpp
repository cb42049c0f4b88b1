#include "centerline/extract/point_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meshloom::centerline::extraction {

PointGrid::PointGrid(const std::vector<Point>& points, double cell, std::size_t max_cells) {
  Point lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Point hi{-lo[0], -lo[1], -lo[2]};
  for (const Point& p : points)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  if (points.empty()) lo = hi = Point{0, 0, 0};
  cell_ = cell > 0 && std::isfinite(cell) ? cell : 1.0;
  for (;;) {
    double cells = 1;
    for (int a = 0; a < 3; ++a) cells *= std::floor((hi[a] - lo[a]) / cell_) + 1;
    if (cells <= double(max_cells)) break;
    cell_ *= 1.25;
  }
  origin_ = lo;
  std::size_t total = 1;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = int(std::floor((hi[a] - lo[a]) / cell_)) + 1;
    total *= std::size_t(dims_[a]);
  }
  std::vector<std::uint32_t> cell_of(points.size());
  start_.assign(total + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::size_t c = 0;
    for (int a = 2; a >= 0; --a) c = c * std::size_t(dims_[a]) + std::size_t(clamp_cell(a, (points[i][a] - lo[a]) / cell_));
    cell_of[i] = std::uint32_t(c);
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < total; ++c) start_[c + 1] += start_[c];
  order_.resize(points.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) order_[fill[cell_of[i]]++] = std::uint32_t(i);
}

int PointGrid::clamp_cell(int axis, double coordinate) const {
  if (!(coordinate > 0)) return 0;  // also NaN
  return int(std::min<double>(std::floor(coordinate), dims_[axis] - 1));
}

}  // namespace meshloom::centerline::extraction
