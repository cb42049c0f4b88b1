#include "structured/elliptic_3d/edge_curve.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "meshloom/errors.hpp"

namespace meshloom::structured::internal {

EdgeCurve::EdgeCurve(std::vector<Vec3> points, bool periodic) : periodic_(periodic), p_(std::move(points)) {
  const std::size_t need = periodic_ ? 3 : 2;
  require(p_.size() >= need, std::string("EdgeCurve needs at least ") + std::to_string(need) + " points, got " +
                                 std::to_string(p_.size()));
  for (const Vec3& x : p_) require_finite(x.data(), 3, "EdgeCurve points");
}

long EdgeCurve::chord(double t) const {
  const long a = long(std::floor(t));
  return periodic_ ? a : std::clamp(a, 0L, long(p_.size()) - 2);
}

const EdgeCurve::Vec3& EdgeCurve::at(long a) const {
  const long n = long(p_.size());
  if (periodic_) {
    const long period = n - 1;
    return p_[std::size_t(((a % period) + period) % period)];
  }
  return p_[std::size_t(std::clamp(a, 0L, n - 1))];
}

EdgeCurve::Vec3 EdgeCurve::point(double t) const {
  if (!periodic_) t = std::clamp(t, 0.0, double(p_.size() - 1));
  const long a = chord(t);
  const double s = t - double(a);
  const Vec3 &x0 = at(a), &x1 = at(a + 1);
  return {x0[0] + s * (x1[0] - x0[0]), x0[1] + s * (x1[1] - x0[1]), x0[2] + s * (x1[2] - x0[2])};
}

double EdgeCurve::project_chord(long a, const Vec3& q, double& s) const {
  const Vec3 &x0 = at(a), &x1 = at(a + 1);
  const Vec3 e{x1[0] - x0[0], x1[1] - x0[1], x1[2] - x0[2]}, r{q[0] - x0[0], q[1] - x0[1], q[2] - x0[2]};
  const double ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
  s = ee > 0 ? std::clamp((r[0] * e[0] + r[1] * e[1] + r[2] * e[2]) / ee, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int c = 0; c < 3; ++c) {
    const double g = r[std::size_t(c)] - s * e[std::size_t(c)];
    d2 += g * g;
  }
  return d2;
}

EdgeCurve::Vec3 EdgeCurve::project(const Vec3& q, double& t, int window) const {
  require_finite(q.data(), 3, "EdgeCurve::project point");
  require(std::isfinite(t), "EdgeCurve::project: t must be finite");
  require(window >= 0, "EdgeCurve::project: window must be >= 0");
  if (!periodic_) t = std::clamp(t, 0.0, double(p_.size() - 1));
  const long a0 = chord(t), last = long(p_.size()) - 2;
  long a = a0;
  double s = 0;
  double best = project_chord(a, q, s);
  // Descent over the chords: on a chord's end the neighbour across it may be nearer.
  for (int move = 0; move <= 2 * window; ++move) {
    const int dir = s <= 0 ? -1 : (s >= 1 ? 1 : 0);
    const long b = a + dir;
    if (dir == 0 || std::abs(b - a0) > window || (!periodic_ && (b < 0 || b > last))) break;
    double sb = 0;
    const double d2 = project_chord(b, q, sb);
    if (!(d2 < best * (1 - 1e-12))) break;
    a = b;
    s = sb;
    best = d2;
  }
  t = double(a) + s;
  return point(t);
}

}  // namespace meshloom::structured::internal
