#pragma once
// Vessels with exact axes for the centerline tests: unions of round cones (the convex hulls of two
// spheres) along polylines, sampled as an image's boundary points are: one point per lattice
// column across the wall (lattice spacing per axis, so anisotropic sampling too), projected onto
// the exact surface, with the exact inward normals.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "meshloom/centerline/tree.hpp"

namespace meshloom::test {

using centerline::Point;

inline Point add(const Point& a, const Point& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Point sub(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Point scale(double s, const Point& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline double inner(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double len(const Point& a) { return std::sqrt(inner(a, a)); }
inline Point normalized(const Point& a) { return scale(1 / len(a), a); }

// Exact signed distance to the round cone from sphere (a, ra) to sphere (b, rb) (Quilez).
inline double round_cone_distance(const Point& p, const Point& a, const Point& b, double ra, double rb) {
  const Point ba = sub(b, a), pa = sub(p, a);
  const double l2 = inner(ba, ba), rr = ra - rb, a2 = l2 - rr * rr, il2 = 1 / l2;
  const double y = inner(pa, ba), z = y - l2;
  const Point q = sub(scale(l2, pa), scale(y, ba));
  const double x2 = inner(q, q), y2 = y * y * l2, z2 = z * z * l2;
  const double k = (rr > 0 ? 1 : rr < 0 ? -1 : 0) * rr * rr * x2;
  if ((z > 0 ? 1 : z < 0 ? -1 : 0) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - rb;
  if ((y > 0 ? 1 : y < 0 ? -1 : 0) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - ra;
  return (std::sqrt(std::max(x2 * a2 * il2, 0.0)) + y * rr) * il2 - ra;
}

struct Branch {
  std::vector<Point> axis;
  std::vector<double> radius;
};

struct Vessel {
  std::vector<Branch> branches;  // daughters start at a point of another branch
  std::vector<std::pair<Point, Point>> open_ends;  // (centre, outward direction): the wall stops there

  double distance(const Point& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& b : branches)
      for (std::size_t s = 0; s + 1 < b.axis.size(); ++s)
        d = std::min(d, round_cone_distance(p, b.axis[s], b.axis[s + 1], b.radius[s], b.radius[s + 1]));
    return d;
  }
  Point gradient(const Point& p, double h) const {
    Point g;
    for (std::size_t a = 0; a < 3; ++a) {
      Point lo = p, hi = p;
      lo[a] -= h;
      hi[a] += h;
      g[a] = distance(hi) - distance(lo);
    }
    return normalized(g);
  }
  void bounds(Point& lo, Point& hi) const {
    lo = {1e300, 1e300, 1e300};
    hi = {-1e300, -1e300, -1e300};
    for (const auto& b : branches)
      for (std::size_t s = 0; s < b.axis.size(); ++s)
        for (std::size_t a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], b.axis[s][a] - b.radius[s]);
          hi[a] = std::max(hi[a], b.axis[s][a] + b.radius[s]);
        }
  }
  // The distance from p to the true axis, the radius there, and whether p lies at least `margin`
  // local radii from every branch's ends (away from ends and branch points), along the axis and in
  // space.
  void axis_distance(const Point& p, double margin, double& d, double& r, bool& away) const {
    d = std::numeric_limits<double>::infinity();
    for (const auto& b : branches) {
      std::vector<double> s(b.axis.size(), 0.0);
      for (std::size_t k = 1; k < s.size(); ++k) s[k] = s[k - 1] + len(sub(b.axis[k], b.axis[k - 1]));
      for (std::size_t k = 0; k + 1 < b.axis.size(); ++k) {
        const Point seg = sub(b.axis[k + 1], b.axis[k]);
        const double l2 = inner(seg, seg);
        const double t = std::clamp(inner(sub(p, b.axis[k]), seg) / l2, 0.0, 1.0);
        const Point q = add(b.axis[k], scale(t, seg));
        const double dq = len(sub(p, q));
        if (dq < d) {
          d = dq;
          r = b.radius[k] + t * (b.radius[k + 1] - b.radius[k]);
          const double at = s[k] + t * std::sqrt(l2);
          away = at > margin * r && s.back() - at > margin * r;
        }
      }
    }
    for (const auto& b : branches)  // and from every branch's ends (branch points), in space too
      for (const Point& end : {b.axis.front(), b.axis.back()}) away = away && len(sub(p, end)) > margin * r;
  }
};

struct Samples {
  std::vector<Point> points, inward;
};

// One point per lattice column across the wall: lattice nodes within half a cell (along the
// normal's dominant axis) of the surface, projected onto it. `shift` offsets the lattice (in cells).
inline Samples sample(const Vessel& v, const Point& spacing, const Point& shift = {0.37, 0.61, 0.23}) {
  Point lo, hi;
  v.bounds(lo, hi);
  Samples out;
  const double h = 1e-6 * std::max({spacing[0], spacing[1], spacing[2]});
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = int((hi[a] - lo[a]) / spacing[a]) + 4;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const Point p{lo[0] + (i - 1.5 + shift[0]) * spacing[0], lo[1] + (j - 1.5 + shift[1]) * spacing[1],
                      lo[2] + (k - 1.5 + shift[2]) * spacing[2]};
        const double d = v.distance(p);
        if (std::abs(d) > std::max({spacing[0], spacing[1], spacing[2]})) continue;
        const Point g = v.gradient(p, h);
        double half = 0;
        for (int a = 0; a < 3; ++a) half = std::max(half, 0.5 * std::abs(g[a]) * spacing[a]);
        if (std::abs(d) > half) continue;
        Point q = p;
        for (int it = 0; it < 4; ++it) q = sub(q, scale(v.distance(q), v.gradient(q, h)));
        bool cut = false;
        for (const auto& [c, u] : v.open_ends) cut = cut || inner(sub(q, c), u) > 0;
        if (cut) continue;
        out.points.push_back(q);
        out.inward.push_back(scale(-1, v.gradient(q, h)));
      }
  return out;
}

// Jitter of the points (standard deviation, mm) and of the vectors (radians, renormalized), and
// `outliers` extra points with random vectors inside the vessels' box.
inline void add_noise(Samples& s, const Vessel& v, double point_sigma, double vector_sigma, int outliers, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    for (std::size_t a = 0; a < 3; ++a) s.points[i][a] += point_sigma * g(rng);
    s.inward[i] = normalized(add(s.inward[i], Point{vector_sigma * g(rng), vector_sigma * g(rng), vector_sigma * g(rng)}));
  }
  Point lo, hi;
  v.bounds(lo, hi);
  std::uniform_real_distribution<double> u(0, 1);
  for (int o = 0; o < outliers; ++o) {
    Point p;
    for (std::size_t a = 0; a < 3; ++a) p[a] = lo[a] + u(rng) * (hi[a] - lo[a]);
    s.points.push_back(p);
    s.inward.push_back(normalized(Point{g(rng), g(rng), g(rng)}));
  }
}

inline Branch line(const Point& a, const Point& b, double ra, double rb, int n = 21) {
  Branch out;
  for (int k = 0; k < n; ++k) {
    const double t = double(k) / (n - 1);
    out.axis.push_back(add(a, scale(t, sub(b, a))));
    out.radius.push_back(ra + t * (rb - ra));
  }
  return out;
}

inline Vessel straight(double radius, double length, const Point& direction) {
  return Vessel{{line({0, 0, 0}, scale(length, normalized(direction)), radius, radius)}, {}};
}

// A torus arc: bend radius `bend`, opening `angle` (radians), in a plane turned 25 degrees about x
// out of the lattice's x-z plane.
inline Vessel arc(double radius, double bend, double angle) {
  Branch b;
  const double c = std::cos(0.436), s = std::sin(0.436);
  for (int k = 0; k <= 120; ++k) {
    const double t = -angle / 2 + angle * k / 120, x = bend * std::sin(t), z = bend * std::cos(t);
    b.axis.push_back({x, -s * z, c * z});
    b.radius.push_back(radius);
  }
  return Vessel{{b}, {}};
}

// A Y: trunk along z to the junction, daughters in a plane at +-half the angle (degrees) from z,
// turned by `roll` about z.
inline Vessel y_bifurcation(double r0, double r1, double r2, double length, double angle, double roll = 0.3) {
  const Point j{0, 0, length};
  const double a1 = angle / 2 * M_PI / 180;
  Point d1{std::sin(a1) * std::cos(roll), std::sin(a1) * std::sin(roll), std::cos(a1)};
  Point d2{-std::sin(a1) * std::cos(roll), -std::sin(a1) * std::sin(roll), std::cos(a1)};
  Vessel v;
  v.branches = {line({0.1, 0.2, 0}, j, r0, r0), line(j, add(j, scale(length, d1)), r1, r1),
                line(j, add(j, scale(length, d2)), r2, r2)};
  return v;
}

inline Vessel trifurcation(double r0, double r1, double length, double angle) {
  const Point j{0, 0, length};
  const double a = angle * M_PI / 180;
  Vessel v;
  v.branches.push_back(line({0.1, 0.2, 0}, j, r0, r0));
  for (int k = 0; k < 3; ++k) {
    const double phi = 2 * M_PI * k / 3 + 0.2;
    const Point d{std::sin(a) * std::cos(phi), std::sin(a) * std::sin(phi), std::cos(a)};
    v.branches.push_back(line(j, add(j, scale(length, d)), r1, r1));
  }
  return v;
}

}  // namespace meshloom::test
