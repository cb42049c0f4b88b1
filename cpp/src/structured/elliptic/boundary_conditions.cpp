// elliptic_2d's boundary conditions besides the wall: translated periodic pairs, sliding sides,
// and which points (cut and pair points included) are unknowns (see state.hpp for the parts).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "meshloom/errors.hpp"
#include "structured/elliptic/state.hpp"

namespace meshloom::structured::internal::elliptic2d {

void Polyline::point(double t, double& px, double& py) const {
  if (closed) t -= length() * std::floor(t / length());
  t = std::clamp(t, 0.0, length());
  std::size_t k = std::size_t(std::upper_bound(s.begin(), s.end(), t) - s.begin());
  k = std::clamp<std::size_t>(k, 1, s.size() - 1) - 1;
  const double u = (t - s[k]) / (s[k + 1] - s[k]);
  px = x[k] + u * (x[k + 1] - x[k]);
  py = y[k] + u * (y[k + 1] - y[k]);
}

double Polyline::project(double px, double py, std::size_t& seg) const {
  const long segments = long(s.size()) - 1, window = 4;
  double best = 1e300, t = 0;
  std::size_t best_seg = seg;
  for (long d = -window; d <= window; ++d) {
    long k = long(seg) + d;
    if (closed)
      k = ((k % segments) + segments) % segments;
    else if (k < 0 || k >= segments)
      continue;
    const std::size_t a = std::size_t(k);
    const double ex = x[a + 1] - x[a], ey = y[a + 1] - y[a], len2 = ex * ex + ey * ey;
    const double u = std::clamp(((px - x[a]) * ex + (py - y[a]) * ey) / len2, 0.0, 1.0);
    const double dist = std::hypot(x[a] + u * ex - px, y[a] + u * ey - py);
    if (dist < best) {
      best = dist;
      best_seg = a;
      t = s[a] + u * (s[a + 1] - s[a]);
    }
  }
  seg = best_seg;
  return t;
}

void pair_translated_points(Problem& pb, const EllipticOptions& o, double scale) {
  Solver& S = pb.S;
  const std::size_t ni = S.ni, nj = S.nj;
  require(std::isfinite(o.translation[0]) && std::isfinite(o.translation[1]), "translation must be finite");
  S.tx = o.translation[0];
  S.ty = o.translation[1];
  S.below.assign(ni, -1);
  for (const auto& pair : o.translated_pairs) {
    const std::string name = "translated pair (" + std::to_string(pair.first) + ", " + std::to_string(pair.last) +
                             ", offset " + std::to_string(pair.offset) + ")";
    require(pair.first <= pair.last && pair.last < ni, name + ": need first <= last < ni (" + std::to_string(ni) + ")");
    require(long(pair.first) + pair.offset >= 0 && long(pair.last) + pair.offset < long(ni),
            name + ": its partners run past the ends of j = nj - 1");
    for (std::size_t i = pair.first; i <= pair.last; ++i) {
      require(S.below[i] < 0, name + ": point " + std::to_string(i) + " of j = 0 is in another pair too");
      S.below[i] = long(i) + pair.offset;
      const std::size_t partner = S.at(std::size_t(S.below[i]), nj - 1), q = S.at(i, 0);
      require(std::hypot(S.x[q] + S.tx - S.x[partner], S.y[q] + S.ty - S.y[partner]) <= 1e-9 * scale,
              name + ": point " + std::to_string(i) + " of j = 0 moved by the translation is not point " +
                  std::to_string(S.below[i]) + " of j = nj - 1");
    }
  }
}

void add_sliding_sides(Problem& pb, const EllipticOptions& o) {
  const Solver& S = pb.S;
  const std::size_t ni = S.ni, nj = S.nj, wake = S.wake;
  // Sliding sides: the points between the corners, each with its inner neighbour.
  std::vector<Side> sides = o.sliding;
  std::sort(sides.begin(), sides.end());
  require(std::adjacent_find(sides.begin(), sides.end()) == sides.end(), "sliding: a side is listed twice");
  pb.sliding.assign(ni * nj, 0);
  for (Side side : sides) {
    const bool along_i = side == Side::JMin || side == Side::JMax;
    require(!(S.periodic && !along_i), "sliding: i = 0 and i = ni-1 of a periodic grid are its branch cut");
    require(!(side == Side::JMin && wake > 0), "sliding: j = 0 of a C-grid holds its wake cut");
    require(!(side == Side::JMin && o.wall_control), "sliding: j = 0 is under wall control (set wall_control false)");
    require(!(side == Side::JMax && pb.top_ranged), "sliding: j = nj - 1 is under wall control (wall_range_top)");
    require(!(along_i && pb.translated), "sliding: j = 0 and j = nj - 1 hold translated periodic pairs");
    Polyline line;
    line.closed = along_i && S.periodic;
    const std::size_t count = along_i ? ni : nj, fixed = side == Side::IMin ? 0 : side == Side::IMax ? ni - 1
                                                        : side == Side::JMin ? 0 : nj - 1;
    auto point_of = [&](std::size_t k) { return along_i ? S.at(k, fixed) : S.at(fixed, k); };
    auto inner_of = [&](std::size_t k) {
      return side == Side::IMin ? S.at(1, k) : side == Side::IMax ? S.at(ni - 2, k)
           : side == Side::JMin ? S.at(k, 1) : S.at(k, nj - 2);
    };
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t q = point_of(k);
      line.s.push_back(k == 0 ? 0 : line.s.back() + std::hypot(S.x[q] - line.x.back(), S.y[q] - line.y.back()));
      line.x.push_back(S.x[q]);
      line.y.push_back(S.y[q]);
    }
    const std::size_t first = line.closed ? 0 : 1, last = count - 2;  // last: inclusive
    for (std::size_t k = first; k <= last; ++k) {
      pb.sliders.push_back({point_of(k), inner_of(k), pb.lines.size(), k});
      pb.sliding[point_of(k)] = 1;
    }
    pb.lines.push_back(std::move(line));
  }
}

void number_unknowns(Problem& pb, const EllipticOptions& o) {
  Solver& S = pb.S;
  const std::size_t ni = S.ni, nj = S.nj, wake = S.wake;
  auto& points = pb.points;
  // Unknowns: interior master points not held, plus the lower copy of each wake-cut point.
  S.unknown.assign(ni * nj, -1);
  const std::size_t i_first = S.periodic ? 0 : 1;
  pb.paired_inside.assign(ni, 0);
  pb.copied_inside.assign(ni, 0);
  for (const auto& pair : o.translated_pairs)
    for (std::size_t i = pair.first + 1; i < pair.last; ++i) {
      pb.paired_inside[i] = 1;
      pb.copied_inside[std::size_t(S.below[i])] = 1;
    }
  // A wall point must stay where it is: none may be a floating pair point.
  auto check_wall = [&](const std::array<std::size_t, 2>& range, const std::vector<char>& floating,
                        const std::string& name) {
    for (std::size_t i = range[0] + 1; i < range[1]; ++i)
      require(!floating[i], name + " (" + std::to_string(range[0]) + ", " + std::to_string(range[1]) +
                                ") overlaps a translated pair at point " + std::to_string(i));
  };
  if (pb.ranged && o.wall_control) check_wall(o.wall_range, pb.paired_inside, "wall_range");
  if (pb.top_ranged) check_wall(o.wall_range_top, pb.copied_inside, "wall_range_top");
  for (std::size_t i = i_first; i + 1 < ni; ++i)
    for (std::size_t j = 0; j + 1 < nj; ++j) {
      const bool cut = j == 0 && wake > 0 && i >= 1 && i + 1 < wake;
      const bool free_j0 = (cut && o.periodic_cut) || pb.paired_inside[i];
      if ((j == 0 && !free_j0) || pb.held[S.at(i, j)] || pb.sliding[S.at(i, j)]) continue;
      if (S.periodic && i == 0 && !o.periodic_cut) continue;
      S.unknown[S.at(i, j)] = long(points.size());
      points.push_back(S.at(i, j));
    }
  if (pb.translated) {
    S.unknown.resize(S.x.size(), -1);
    for (std::size_t i = 0; i < ni; ++i)
      if (S.below[i] >= 0) {  // the copy on j = nj - 1 and the ghost are their masters' unknowns
        const std::size_t partner = std::size_t(S.below[i]);
        S.unknown[S.at(partner, nj - 1)] = S.unknown[S.at(i, 0)];
        S.unknown[S.ghost(i)] = S.unknown[S.at(partner, nj - 2)];
      }
  }
  const std::size_t n = points.size();
  require(n > 0, "elliptic_2d: the grid has no interior points to solve for");
  pb.stencils.resize(n);
  for (std::size_t k = 0; k < n; ++k) pb.stencils[k] = S.stencil(points[k] / nj, points[k] % nj);
}

void place_sliders(Problem& pb, const Eigen::VectorXd& v, Eigen::Index slide_at) {
  for (std::size_t k = 0; k < pb.sliders.size(); ++k) {
    const auto& sl = pb.sliders[k];
    pb.lines[sl.line].point(v(slide_at + Eigen::Index(k)), pb.S.x[sl.b], pb.S.y[sl.b]);
  }
}

double slide_map(Problem& pb, const Eigen::VectorXd& u, Eigen::VectorXd& f, Eigen::Index slide_at, double worst) {
  const Solver& S = pb.S;
  for (std::size_t k = 0; k < pb.sliders.size(); ++k) {
    auto& sl = pb.sliders[k];
    const auto& line = pb.lines[sl.line];
    const Eigen::Index at = slide_at + Eigen::Index(k);
    const double t = line.project(S.x[sl.inner], S.y[sl.inner], sl.seg);
    double step = t - u(at);
    if (line.closed) step -= line.length() * std::round(step / line.length());
    f(at) = step;
    const double spacing = std::hypot(S.x[sl.inner] - S.x[sl.b], S.y[sl.inner] - S.y[sl.b]);
    worst = std::max(worst, std::abs(step) / spacing);
  }
  return worst;
}

}  // namespace meshloom::structured::internal::elliptic2d
