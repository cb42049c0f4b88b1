#pragma once
// A uniform bucket grid over points for the box queries of the noise rule and the radii: points
// sorted by cell (counting sort), so a query visits the cells its box overlaps and nothing else.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "meshloom/centerline/tree.hpp"

namespace meshloom::centerline::extraction {

class PointGrid {
public:
  // `cell` (mm) is grown when the grid of the points' bounding box would have more than
  // max_cells cells (scattered points far apart).
  PointGrid(const std::vector<Point>& points, double cell, std::size_t max_cells = std::size_t(1) << 24);

  // Calls visit(index) for every point in the cells that overlap the box centre +- half (mm).
  template <class Visit>
  void visit_box(const Point& centre, double half, Visit&& visit) const {
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = clamp_cell(a, (centre[a] - half - origin_[a]) / cell_);
      hi[a] = clamp_cell(a, (centre[a] + half - origin_[a]) / cell_);
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j) {
        const std::size_t row = (std::size_t(k) * std::size_t(dims_[1]) + std::size_t(j)) * std::size_t(dims_[0]);
        for (std::size_t c = row + std::size_t(lo[0]); c <= row + std::size_t(hi[0]); ++c)
          for (std::uint32_t s = start_[c]; s < start_[c + 1]; ++s) visit(order_[s]);
      }
  }

  // Calls visit(index) for every point in the cells that overlap the slab |(p - centre) . axis| <=
  // half within `reach` (mm) of centre across the axis (axis a unit vector): the cells of the box
  // along the two axes most across it, and along the third only those the slab passes.
  template <class Visit>
  void visit_slab(const Point& centre, const Point& axis, double reach, double half, Visit&& visit) const {
    int a = 0;
    for (int d = 1; d < 3; ++d)
      if (std::abs(axis[std::size_t(d)]) > std::abs(axis[std::size_t(a)])) a = d;
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const double extent = reach + half;
    int lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = clamp_cell(d, (centre[std::size_t(d)] - extent - origin_[std::size_t(d)]) / cell_);
      hi[d] = clamp_cell(d, (centre[std::size_t(d)] + extent - origin_[std::size_t(d)]) / cell_);
    }
    const double na = axis[std::size_t(a)], nb = axis[std::size_t(b)], nc = axis[std::size_t(c)];
    int cell_index[3];
    for (int ib = lo[b]; ib <= hi[b]; ++ib)
      for (int ic = lo[c]; ic <= hi[c]; ++ic) {
        // The slab's range along axis a over this column: the plane's height at the column's corners.
        const double xb0 = origin_[std::size_t(b)] + ib * cell_ - centre[std::size_t(b)], xb1 = xb0 + cell_;
        const double xc0 = origin_[std::size_t(c)] + ic * cell_ - centre[std::size_t(c)], xc1 = xc0 + cell_;
        const double tb = -nb / na, tc = -nc / na;
        const double low = std::min(tb * xb0, tb * xb1) + std::min(tc * xc0, tc * xc1) - half / std::abs(na);
        const double high = std::max(tb * xb0, tb * xb1) + std::max(tc * xc0, tc * xc1) + half / std::abs(na);
        const int from = std::max(lo[a], clamp_cell(a, (centre[std::size_t(a)] + low - origin_[std::size_t(a)]) / cell_));
        const int to = std::min(hi[a], clamp_cell(a, (centre[std::size_t(a)] + high - origin_[std::size_t(a)]) / cell_));
        cell_index[b] = ib;
        cell_index[c] = ic;
        for (int ia = from; ia <= to; ++ia) {
          cell_index[a] = ia;
          const std::size_t cell = (std::size_t(cell_index[2]) * std::size_t(dims_[1]) + std::size_t(cell_index[1])) *
                                       std::size_t(dims_[0]) + std::size_t(cell_index[0]);
          for (std::uint32_t s = start_[cell]; s < start_[cell + 1]; ++s) visit(order_[s]);
        }
      }
  }

  double cell() const { return cell_; }

private:
  int clamp_cell(int axis, double coordinate) const;

  Point origin_{};
  double cell_ = 1;
  int dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_;  // per cell, into order_ (one more entry than cells)
  std::vector<std::uint32_t> order_;  // point indices sorted by cell
};

}  // namespace meshloom::centerline::extraction
