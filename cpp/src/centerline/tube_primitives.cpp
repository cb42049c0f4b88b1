#include "centerline/tube_primitives.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace meshloom::centerline::detail {
namespace {

double dot(const Point& p, const Point& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; }
Point minus(const Point& p, const Point& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
double norm(const Point& p) { return std::sqrt(dot(p, p)); }
Point cross(const Point& p, const Point& q) {
  return {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
}

// How far past the plane the disc (centre c, radius r, unit normal n) reaches (> 0: it crosses).
double disc_reach(const ClipPlane& plane, const Point& c, double r, const Point& n) {
  // The disc's widest reach along the plane normal t is r |n x t| (sin of their angle).
  return dot(minus(c, plane.point), plane.normal) + r * norm(cross(n, plane.normal));
}

double reach(const ClipPlane& plane, const TubePrimitive& p) {
  if (p.kind == TubePrimitive::Kind::Ball) return dot(minus(p.a, plane.point), plane.normal) + p.ra;
  return std::max(disc_reach(plane, p.a, p.ra, p.axis), disc_reach(plane, p.b, p.rb, p.axis));
}

}  // namespace

double signed_distance(const TubePrimitive& p, const Point& x) {
  const Point d = minus(x, p.a);
  double sd;
  if (p.kind == TubePrimitive::Kind::Ball) {
    sd = norm(d) - p.ra;
  } else {
    // In the meridian half-plane: u along the axis, v from it. The solid is the trapezoid
    // 0 <= u <= L, 0 <= v <= ra + (rb - ra) u / L; its boundary there is the two caps (segments from
    // the axis to the rims) and the lateral segment (0, ra) - (L, rb).
    const double u = dot(d, p.axis);
    const double v = std::sqrt(std::max(0.0, dot(d, d) - u * u));
    const double L = p.length;
    // (sqrt rather than hypot: the lengths are far from overflow, and hypot costs several times more)
    const double cap_a = v <= p.ra ? std::abs(u) : std::sqrt(u * u + (v - p.ra) * (v - p.ra));
    const double cap_b = v <= p.rb ? std::abs(u - L) : std::sqrt((u - L) * (u - L) + (v - p.rb) * (v - p.rb));
    const double ex = L, ey = p.rb - p.ra, wx = u, wy = v - p.ra;
    const double s = std::clamp((wx * ex + wy * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    const double side = std::sqrt((wx - s * ex) * (wx - s * ex) + (wy - s * ey) * (wy - s * ey));
    const double dist = std::min({cap_a, cap_b, side});
    const bool inside = u >= 0 && u <= L && v <= p.ra + ey * u / L;
    sd = inside ? -dist : dist;
  }
  for (const auto& c : p.clips) sd = std::max(sd, dot(minus(x, c.point), c.normal));
  return sd;
}

std::array<Point, 2> bounding_box(const TubePrimitive& p) {
  std::array<Point, 2> box;
  for (int e = 0; e < 3; ++e) {
    if (p.kind == TubePrimitive::Kind::Ball) {
      box[0][e] = p.a[e] - p.ra, box[1][e] = p.a[e] + p.ra;
      continue;
    }
    // A disc of radius r and unit normal n spans r sqrt(1 - n_e^2) about its centre along axis e.
    const double spread = std::sqrt(std::max(0.0, 1.0 - p.axis[e] * p.axis[e]));
    box[0][e] = std::min(p.a[e] - p.ra * spread, p.b[e] - p.rb * spread);
    box[1][e] = std::max(p.a[e] + p.ra * spread, p.b[e] + p.rb * spread);
  }
  return box;
}

std::vector<TubePrimitive> tube_primitives(const CenterlineTree& tree, EndShape ends) {
  const auto& P = tree.points;
  const auto& R = tree.radius;
  std::vector<bool> is_end(P.size(), false);
  const auto end_list = end_points(tree);
  for (auto e : end_list) is_end[std::size_t(e)] = true;
  const bool flat = ends == EndShape::Flat;

  std::vector<TubePrimitive> out;
  std::vector<std::int64_t> ball_of(P.size(), -1);
  std::vector<std::vector<std::int64_t>> frustum_of(tree.branches.size());  // per piece, -1 if none
  for (std::size_t b = 0; b < tree.branches.size(); ++b) {
    const auto& run = tree.branches[b];
    for (auto q : run) {
      if ((flat && is_end[std::size_t(q)]) || ball_of[std::size_t(q)] >= 0) continue;
      TubePrimitive ball;
      ball.a = ball.b = P[std::size_t(q)];
      ball.ra = ball.rb = R[std::size_t(q)];
      ball_of[std::size_t(q)] = std::int64_t(out.size());
      out.push_back(ball);
    }
    for (std::size_t k = 0; k + 1 < run.size(); ++k) {
      TubePrimitive f;
      f.kind = TubePrimitive::Kind::Frustum;
      f.a = P[std::size_t(run[k])], f.b = P[std::size_t(run[k + 1])];
      f.ra = R[std::size_t(run[k])], f.rb = R[std::size_t(run[k + 1])];
      const Point ab = minus(f.b, f.a);
      f.length = norm(ab);
      if (!(f.length > 1e-9 * std::max(f.ra, f.rb))) {
        frustum_of[b].push_back(-1);
        continue;
      }
      f.axis = {ab[0] / f.length, ab[1] / f.length, ab[2] / f.length};
      frustum_of[b].push_back(std::int64_t(out.size()));
      out.push_back(f);
    }
  }
  if (!flat) return out;

  // Flat ends: the root's first point and every leaf's last point.
  std::vector<bool> has_daughter(tree.branches.size(), false);
  for (auto p : tree.parent)
    if (p >= 0) has_daughter[std::size_t(p)] = true;
  auto cut_end = [&](std::size_t b, bool from_front) {
    const auto& run = tree.branches[b];
    const std::size_t m = run.size();
    auto point_at = [&](std::size_t j) { return run[from_front ? j : m - 1 - j]; };  // j steps from the end
    auto piece_at = [&](std::size_t j) {  // the piece between steps j and j + 1
      return frustum_of[b][from_front ? j : m - 2 - j];
    };
    const Point& end = P[std::size_t(point_at(0))];
    ClipPlane plane{end, {0, 0, 0}};
    for (std::size_t j = 0; j + 1 < m; ++j)
      if (piece_at(j) >= 0) {  // the last piece of nonzero length gives the end's direction
        const Point out_dir = minus(end, P[std::size_t(point_at(j + 1))]);
        const double len = norm(out_dir);
        if (len > 0) plane.normal = {out_dir[0] / len, out_dir[1] / len, out_dir[2] / len};
        break;
      }
    if (norm(plane.normal) == 0) return;  // a branch of length 0 has no direction to cut along
    double scale = 0;
    for (int e = 0; e < 3; ++e) scale = std::max(scale, std::abs(end[e]));
    const double tol = 1e-9 * (1.0 + scale + R[std::size_t(point_at(0))]);
    for (std::size_t j = 1; j < m; ++j) {
      const auto piece = piece_at(j - 1);
      if (piece >= 0 && reach(plane, out[std::size_t(piece)]) > tol) out[std::size_t(piece)].clips.push_back(plane);
      const auto ball = ball_of[std::size_t(point_at(j))];
      if (ball < 0) break;  // the branch's other end
      if (reach(plane, out[std::size_t(ball)]) <= tol) break;  // wholly behind: the rest is too
      out[std::size_t(ball)].clips.push_back(plane);
    }
  };
  for (std::size_t b = 0; b < tree.branches.size(); ++b) {
    if (tree.parent[b] < 0) cut_end(b, true);
    if (!has_daughter[b]) cut_end(b, false);
  }
  return out;
}

}  // namespace meshloom::centerline::detail
