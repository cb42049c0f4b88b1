#include "meshloom/surface/self_intersections.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "meshloom/errors.hpp"

namespace meshloom::surface {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = Kernel::Point_3;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t>;

// c strictly inside the corner of triangle (v, a, b) at v, all four in one plane.
bool in_corner(const P& v, const P& a, const P& b, const P& c) {
  return CGAL::coplanar_orientation(v, a, b, c) == CGAL::POSITIVE &&
         CGAL::coplanar_orientation(v, b, a, c) == CGAL::POSITIVE;
}

bool meet(const std::array<P, 3>& s, const std::array<P, 3>& t, const std::array<std::int64_t, 3>& si,
          const std::array<std::int64_t, 3>& ti) {
  // Which corners of t are corners of s.
  int shared = 0, s_at[3] = {-1, -1, -1};
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q)
      if (si[r] == ti[q]) s_at[r] = q, ++shared;
  if (shared == 3) return true;
  if (shared == 0) return CGAL::do_intersect(Kernel::Triangle_3(s[0], s[1], s[2]), Kernel::Triangle_3(t[0], t[1], t[2]));
  if (shared == 2) {
    int r_free = 0, q_free = 0;
    while (s_at[r_free] >= 0) ++r_free;
    bool used[3] = {false, false, false};
    for (int r = 0; r < 3; ++r)
      if (s_at[r] >= 0) used[s_at[r]] = true;
    while (used[q_free]) ++q_free;
    const P& a = s[(r_free + 1) % 3];
    const P& b = s[(r_free + 2) % 3];
    if (CGAL::orientation(a, b, s[r_free], t[q_free]) != CGAL::COPLANAR) return false;
    return CGAL::coplanar_orientation(a, b, s[r_free], t[q_free]) == CGAL::POSITIVE;
  }
  // One shared vertex: v = s[r] = t[q].
  int r = 0;
  while (s_at[r] < 0) ++r;
  const int q = s_at[r];
  const P& v = s[r];
  const P &a = s[(r + 1) % 3], &b = s[(r + 2) % 3], &c = t[(q + 1) % 3], &d = t[(q + 2) % 3];
  const Kernel::Triangle_3 ts(v, a, b), tt(v, c, d);
  if (CGAL::do_intersect(Kernel::Segment_3(a, b), tt) || CGAL::do_intersect(Kernel::Segment_3(c, d), ts)) return true;
  if (CGAL::orientation(v, a, b, c) != CGAL::COPLANAR || CGAL::orientation(v, a, b, d) != CGAL::COPLANAR) return false;
  return in_corner(v, a, b, c) || in_corner(v, a, b, d) || in_corner(v, c, d, a) || in_corner(v, c, d, b);
}

}  // namespace

std::vector<std::array<std::int64_t, 2>> self_intersections(const std::vector<std::array<double, 3>>& points,
                                                           const std::vector<std::array<std::int64_t, 3>>& triangles,
                                                           const ProgressCallback& progress) {
  for (const auto& p : points)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError("self_intersections: the points must be finite");
  // Vertices at the same position are one vertex here: the two sides of a crack touch, they do not
  // cross (a crack is the open ends' check's business).
  std::vector<std::size_t> order(points.size());
  for (std::size_t v = 0; v < order.size(); ++v) order[v] = v;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return points[a] < points[b]; });
  std::vector<std::int64_t> same(points.size());
  for (std::size_t n = 0; n < order.size(); ++n)
    same[order[n]] = n > 0 && points[order[n]] == points[order[n - 1]] ? same[order[n - 1]] : std::int64_t(order[n]);
  std::vector<std::array<std::int64_t, 3>> canonical;
  canonical.reserve(triangles.size());
  std::vector<std::array<P, 3>> corners;
  std::vector<Box> boxes;
  std::vector<std::size_t> kept;  // non-degenerate triangles: index into `triangles`
  corners.reserve(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    std::array<P, 3> c;
    for (int k = 0; k < 3; ++k) {
      const std::int64_t v = triangles[f][k];
      if (v < 0 || std::size_t(v) >= points.size())
        throw InputError("self_intersections: triangle " + std::to_string(f) + " names vertex " + std::to_string(v) +
                         " of " + std::to_string(points.size()));
      c[k] = P(points[v][0], points[v][1], points[v][2]);
    }
    if (CGAL::collinear(c[0], c[1], c[2])) continue;
    canonical.push_back({same[triangles[f][0]], same[triangles[f][1]], same[triangles[f][2]]});
    const auto box = c[0].bbox() + c[1].bbox() + c[2].bbox();
    boxes.emplace_back(box, kept.size());
    kept.push_back(f);
    corners.push_back(c);
  }
  std::vector<std::array<std::int64_t, 2>> found;
  std::size_t tested = 0;
  const std::size_t every = std::max<std::size_t>(1, boxes.size());
  auto callback = [&](const Box& x, const Box& y) {
    const std::size_t i = x.info(), j = y.info();
    if (progress && ++tested % (8 * every) == 0) progress(0.5, "self-intersections");
    if (meet(corners[i], corners[j], canonical[i], canonical[j])) {
      const auto a = std::int64_t(kept[i]), b = std::int64_t(kept[j]);
      found.push_back({std::min(a, b), std::max(a, b)});
    }
  };
  // Closed boxes: triangles that share a vertex touch, and must be looked at.
  CGAL::box_self_intersection_d<CGAL::Sequential_tag>(boxes.begin(), boxes.end(), callback, std::ptrdiff_t(10),
                                                      CGAL::Box_intersection_d::CLOSED);
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  return found;
}

}  // namespace meshloom::surface
