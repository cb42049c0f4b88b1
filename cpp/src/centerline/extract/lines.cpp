#include "centerline/extract/lines.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "centerline/extract/vec.hpp"
#include "internal/parallel.hpp"

namespace meshloom::centerline::extraction {

namespace {

// A raw point farther than this many robust standard deviations (1.4826 x the median residual)
// from the first fit, and farther than kOutlierFloor radii, is left out of the second.
constexpr double kOutlierSigmas = 3.0;
constexpr double kOutlierFloor = 0.05;

// Arc length along a polyline.
std::vector<double> arc_length(const std::vector<Point>& p) {
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t k = 1; k < p.size(); ++k) s[k] = s[k - 1] + distance(p[k - 1], p[k]);
  return s;
}

// The Gaussian-weighted local quadratic fit of (t, p) at t0 with width sigma (mm), over the points
// with use[k]; linear, then a weighted mean, where there are too few points for more.
Point local_fit(const std::vector<double>& t, const std::vector<Point>& p, const std::vector<char>& use, double t0,
                double sigma) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d rhs = Eigen::Matrix3d::Zero();  // one column per coordinate
  int count = 0;
  const auto lo = std::lower_bound(t.begin(), t.end(), t0 - 3 * sigma) - t.begin();
  for (std::size_t k = std::size_t(lo); k < t.size() && t[k] <= t0 + 3 * sigma; ++k) {
    if (!use[k]) continue;
    const double d = (t[k] - t0) / sigma, w = std::exp(-0.5 * d * d);
    const Eigen::Vector3d basis(1, d, d * d);
    m += w * basis * basis.transpose();
    rhs += w * basis * Eigen::RowVector3d(p[k][0], p[k][1], p[k][2]);
    ++count;
  }
  for (int degree = 2; degree >= 0; --degree) {
    const int size = degree + 1;
    if (count < size + 1 && degree > 0) continue;
    const Eigen::MatrixXd a = m.topLeftCorner(size, size);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
    if (lu.rank() < size || std::abs(lu.determinant()) < 1e-9 * std::pow(a(0, 0), size)) continue;
    const Eigen::MatrixXd x = lu.solve(rhs.topRows(size));
    return {x(0, 0), x(0, 1), x(0, 2)};
  }
  return {std::nan(""), 0, 0};
}

}  // namespace

Polyline smooth_branch(const std::vector<Point>& raw, const std::vector<double>& radius, bool fixed_first,
                       bool fixed_last, double spacing, const ExtractOptions& options) {
  const std::size_t n = raw.size();
  // The parameter: arc length along a 5-point moving average, which does not zigzag where
  // neighbouring center points are out of order along the axis.
  std::vector<Point> coarse(raw);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const std::size_t a = k >= 2 ? k - 2 : 0, b = std::min(n - 1, k + 2);
    Point sum{0, 0, 0};
    for (std::size_t j = a; j <= b; ++j) sum = sum + raw[j];
    coarse[k] = (1.0 / double(b - a + 1)) * sum;
  }
  const std::vector<double> t = arc_length(coarse);
  std::vector<double> local(n);  // the radius scale of the smoothing: a running median of the estimates
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k >= 3 ? k - 3 : 0, b = std::min(n - 1, k + 3);
    local[k] = median_of(std::vector<double>(radius.begin() + std::ptrdiff_t(a), radius.begin() + std::ptrdiff_t(b + 1)));
  }
  std::vector<Point> smooth(raw);
  if (options.smoothing > 0 && n > 2) {
    std::vector<char> use(n, 1);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<double> residual(n, 0.0);
      for (std::size_t k = 0; k < n; ++k) {
        const Point q = local_fit(t, raw, use, t[k], std::max(options.smoothing * local[k], 1e-9));
        smooth[k] = std::isfinite(q[0]) ? q : raw[k];
        residual[k] = distance(smooth[k], raw[k]);
      }
      if (pass == 1) break;
      const double scale = 1.4826 * median_of(residual);
      bool dropped = false;
      for (std::size_t k = 1; k + 1 < n; ++k)
        if (residual[k] > kOutlierSigmas * scale && residual[k] > kOutlierFloor * local[k]) {
          use[k] = 0;
          dropped = true;
        }
      if (!dropped) break;
    }
    for (std::size_t k = 0; k < n; ++k) {  // no point moves more than max_shift radii
      const Point move = smooth[k] - raw[k];
      const double limit = options.max_shift * local[k];
      if (length(move) > limit) smooth[k] = raw[k] + limit * unit(move);
    }
  }
  if (fixed_first) smooth.front() = raw.front();
  if (fixed_last) smooth.back() = raw.back();
  // Resampled at equal arc length, as close to `spacing` as a whole number of steps allows.
  const std::vector<double> s = arc_length(smooth);
  const double total = s.back();
  const std::size_t steps = std::max<std::size_t>(1, std::size_t(std::llround(total / spacing)));
  Polyline out;
  std::size_t seg = 0;
  for (std::size_t j = 0; j <= steps; ++j) {
    const double at = total * double(j) / double(steps);
    while (seg + 2 < n && s[seg + 1] < at) ++seg;
    const double span = s[seg + 1] - s[seg];
    const double w = span > 0 ? std::clamp((at - s[seg]) / span, 0.0, 1.0) : 0.0;
    out.points.push_back((1 - w) * smooth[seg] + w * smooth[seg + 1]);
    out.radius.push_back((1 - w) * local[seg] + w * local[seg + 1]);
  }
  out.points.front() = smooth.front();
  out.points.back() = smooth.back();
  return out;
}

std::vector<Polyline> finish_lines(const RawTree& tree, const Wall& wall, double spacing, const ExtractOptions& options,
                                   const ProgressCallback& callback) {
  const std::size_t nb = tree.branches.size();
  std::vector<Polyline> lines(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const RawBranch& raw = tree.branches[b];
    lines[b] = smooth_branch(raw.points, raw.radius, raw.parent >= 0, raw.has_daughters, spacing, options);
  }
  // Radii in the slices normal to the lines, in parallel over all points.
  std::vector<std::pair<std::size_t, std::size_t>> where;
  for (std::size_t b = 0; b < nb; ++b)
    for (std::size_t k = 0; k < lines[b].points.size(); ++k) where.emplace_back(b, k);
  std::vector<double> measured(where.size(), -1.0);
  Progress progress(callback, "centerlines: radii", where.size());
  internal::parallel_for(where.size(), [&](std::size_t i) {
    const auto [b, k] = where[i];
    const auto& p = lines[b].points;
    const std::size_t a = k > 0 ? k - 1 : k, c = std::min(p.size() - 1, k + 1);
    const Slice slice{p[k], unit(p[c] - p[a]), lines[b].radius[k]};
    const auto support = slice_support(wall, slice, 2 * options.sectors, options.min_directions);
    if (auto r = slice_radius(support, 2 * options.sectors)) measured[i] = *r;
  }, progress);
  for (std::size_t i = 0, b = 0; b < nb; ++b) {
    auto& line = lines[b];
    const std::size_t m = line.points.size();
    std::vector<double> r(measured.begin() + std::ptrdiff_t(i), measured.begin() + std::ptrdiff_t(i + m));
    i += m;
    // Junction zones take the radius just past them (the slices there cut through several vessels).
    const std::vector<double> s = arc_length(line.points);
    const double head = tree.branches[b].parent >= 0 ? options.spur_length * line.radius.front() : 0.0;
    const double tail = tree.branches[b].has_daughters ? options.spur_length * line.radius.back() : 0.0;
    for (std::size_t k = 0; k < m; ++k)
      if (s[k] < head || s.back() - s[k] < tail) r[k] = -1;
    // Points without a measurement take the nearest measured one along the branch, else the estimate.
    std::size_t valid = 0;
    for (double v : r) valid += v > 0;
    if (valid == 0) continue;  // the estimates stay
    for (std::size_t k = 0; k < m; ++k) {
      if (r[k] > 0) continue;
      std::size_t lo = k, hi = k;
      while (lo > 0 && r[lo] <= 0) --lo;
      while (hi + 1 < m && r[hi] <= 0) ++hi;
      const bool use_lo = r[lo] > 0 && (!(r[hi] > 0) || k - lo <= hi - k);
      line.radius[k] = use_lo ? r[lo] : r[hi];
    }
    for (std::size_t k = 0; k < m; ++k)
      if (r[k] > 0) line.radius[k] = r[k];
  }
  for (std::size_t b = 0; b < nb; ++b)  // parents first: a daughter's first radius is its parent's last
    if (tree.branches[b].parent >= 0) lines[b].radius.front() = lines[std::size_t(tree.branches[b].parent)].radius.back();
  return lines;
}

}  // namespace meshloom::centerline::extraction
