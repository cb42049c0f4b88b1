#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic_3d.hpp"
#include "meshloom/structured/face_surface.hpp"
#include "support/elliptic_3d_cases.hpp"
#include "support/vec3.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
using test::dot;
using test::minus;
using test::norm;
using test::Vec3;
Vec3 point(const Grid3& g, std::size_t i, std::size_t j, std::size_t k) {
  const double* p = g.at(i, j, k);
  return {p[0], p[1], p[2]};
}

// A quarter of the cylinder r = 2 (u around, v along z), coarse so that its chords sag visibly.
FaceSurface cylinder(std::size_t nu, std::size_t nv, double radius = 2) {
  std::vector<Vec3> p;
  for (std::size_t a = 0; a < nu; ++a)
    for (std::size_t b = 0; b < nv; ++b) {
      const double t = 0.5 * M_PI * double(a) / double(nu - 1);
      p.push_back({radius * std::cos(t), radius * std::sin(t), double(b) / double(nv - 1)});
    }
  return FaceSurface(nu, nv, p);
}

// The unit box with its interior points sheared along y by an amount that vanishes on every face,
// so all six faces stay planar while the i-lines meet x = 0 and x = 1 up to atan(shear) off normal.
Grid3 sheared_box(std::size_t n, double shear) {
  Grid3 g(n, n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k) {
        const double x = double(i) / double(n - 1), y = double(j) / double(n - 1), z = double(k) / double(n - 1);
        double* p = g.at(i, j, k);
        p[0] = x;
        p[1] = y + shear * x * (1 - x) * 16 * y * (1 - y) * z * (1 - z);
        p[2] = z;
      }
  return g;
}
}  // namespace

TEST(FaceSurface, PointInterpolatesTheQuadsAndProjectionFindsTheFootOnAPlane) {
  // A plane z = 0.3 x + 0.2 y sampled on a skewed 5 x 4 lattice: every quad lies in the plane.
  std::vector<Vec3> p;
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 4; ++b) {
      const double x = a + 0.3 * b * b * 0.1, y = b + 0.1 * a;
      p.push_back({x, y, 0.3 * x + 0.2 * y});
    }
  const FaceSurface s(5, 4, p);
  EXPECT_LT(norm(minus(s.point(2, 1), p[2 * 4 + 1])), 1e-14);
  const Vec3 n = s.normal(1.3, 2.6);
  const Vec3 plane_normal = {-0.3 / std::sqrt(1.13), -0.2 / std::sqrt(1.13), 1 / std::sqrt(1.13)};
  EXPECT_NEAR(std::abs(dot(n, plane_normal)), 1, 1e-12);
  // A point above the plane, two quads away from the start: the foot is its orthogonal projection.
  const Vec3 on = s.point(3.4, 1.7), q = {on[0] + 0.5 * plane_normal[0], on[1] + 0.5 * plane_normal[1], on[2] + 0.5 * plane_normal[2]};
  double u = 1.2, v = 0.4;
  const Vec3 foot = s.project(q, u, v);
  EXPECT_LT(norm(minus(foot, on)), 1e-12);
  EXPECT_NEAR(u, 3.4, 1e-10);
  EXPECT_NEAR(v, 1.7, 1e-10);
}

TEST(FaceSurface, ProjectionOnACurvedFaceIsPerpendicularAndClampsAtTheEdges) {
  const FaceSurface s = cylinder(9, 5);
  const double sag = 2 * (1 - std::cos(0.5 * M_PI / 8 / 2));  // a chord's sag on r = 2
  // Angles mid-way along a quad (off a crease, where the foot would be the crease itself).
  for (double t : {0.1, 0.49, 0.88}) {
    for (double r : {1.5, 2.6}) {
      const Vec3 q = {r * std::cos(t), r * std::sin(t), 0.37};
      double u = 4, v = 2;
      const Vec3 foot = s.project(q, u, v, 8);
      // On the surface (to the chords' sag) and the offset along the surface normal.
      EXPECT_LT(std::abs(std::hypot(foot[0], foot[1]) - 2), 1.01 * sag);
      const Vec3 d = minus(q, foot), n = s.normal(u, v);
      EXPECT_GT(std::abs(dot(d, n)), (1 - 1e-9) * norm(d));
      EXPECT_NEAR(foot[2], 0.37, 1e-12);
    }
  }
  // Beyond the face's edge: clamped to it.
  double u = 7, v = 2;
  const Vec3 foot = s.project({-0.5, 2.5, 0.5}, u, v, 8);
  EXPECT_DOUBLE_EQ(u, 8);
  EXPECT_NEAR(foot[0], 0, 1e-12);
  // The window bounds the search: from the far end of the face it stops 1 quad away.
  double u1 = 0, v1 = 2;
  s.project({0, 2.5, 0.5}, u1, v1, 1);
  EXPECT_LE(u1, 2.0);
}

TEST(FaceSurface, PeriodicDirectionWrapsAndBadInputIsAnInputError) {
  // A full cylinder, u periodic (the last row is the first).
  const std::size_t nu = 13, nv = 3;
  std::vector<Vec3> p;
  for (std::size_t a = 0; a < nu; ++a)
    for (std::size_t b = 0; b < nv; ++b) {
      const double t = 2 * M_PI * double(a % (nu - 1)) / double(nu - 1);
      p.push_back({std::cos(t), std::sin(t), double(b)});
    }
  const FaceSurface s(nu, nv, p, {true, false});
  // Across the cut: from u = 0.5 to a point at angle -0.2 the foot is at u < 0, not near 12.
  double u = 0.5, v = 1;
  const Vec3 q = {1.5 * std::cos(-0.2), 1.5 * std::sin(-0.2), 1};
  s.project(q, u, v);
  EXPECT_LT(u, 0);
  EXPECT_GT(u, -1);
  EXPECT_LT(norm(minus(s.point(u, v), s.point(u + 12, v))), 1e-12);
  EXPECT_THROW(FaceSurface(1, 3, std::vector<Vec3>(3)), InputError);
  EXPECT_THROW(FaceSurface(3, 3, std::vector<Vec3>(8)), InputError);
  std::vector<Vec3> bad(9, Vec3{0, 0, 0});
  bad[4][1] = std::nan("");
  EXPECT_THROW(FaceSurface(3, 3, bad), InputError);
  double un = std::nan(""), vn = 0;
  EXPECT_THROW(s.project({0, 0, 0}, un, vn), InputError);
}

TEST(Elliptic3dSlide, SlidingSidesMeetTheLinesAtRightAnglesOnTheirPlanes) {
  const std::size_t n = 13;
  const Grid3 g = sheared_box(n, 0.8);
  Elliptic3dOptions fixed;  // interior control from the initial grid keeps its shear
  Elliptic3dOptions slide = fixed;
  slide.sliding = {BlockFace::IMin, BlockFace::IMax};
  const auto a = elliptic_3d(g, fixed), b = elliptic_3d(g, slide);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(b.converged);
  EXPECT_EQ(a.sliding_points, 0);
  EXPECT_EQ(b.sliding_points, int(2 * (n - 2) * (n - 2)));
  auto side_angle = [&](const Grid3& grid) {
    double worst = 0;
    for (std::size_t j = 1; j + 1 < n; ++j)
      for (std::size_t k = 1; k + 1 < n; ++k)
        for (std::size_t i : {std::size_t(0), n - 1}) {
          const Vec3 e = minus(point(grid, i == 0 ? 1 : n - 2, j, k), point(grid, i, j, k));
          worst = std::max(worst, std::acos(std::abs(e[0]) / norm(e)) * 180 / M_PI);
        }
    return worst;
  };
  EXPECT_GT(side_angle(a.grid), 2.0);  // fixed sides: the lines lean
  EXPECT_LT(side_angle(b.grid), 1e-4);
  EXPECT_LT(b.sliding_angle_max_deg, 1e-4);
  double off_plane = 0, moved = 0;
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t k = 0; k < n; ++k) {
      off_plane = std::max({off_plane, std::abs(point(b.grid, 0, j, k)[0]), std::abs(point(b.grid, n - 1, j, k)[0] - 1)});
      moved = std::max(moved, norm(minus(point(b.grid, 0, j, k), point(g, 0, j, k))));
      if (j == 0 || k == 0 || j == n - 1 || k == n - 1)  // edges stay
        EXPECT_EQ(norm(minus(point(b.grid, 0, j, k), point(g, 0, j, k))), 0.0);
    }
  EXPECT_LT(off_plane, 1e-12);
  EXPECT_GT(moved, 1e-3);
}

TEST(Elliptic3dSlide, BadSlidingFacesAreInputErrors) {
  const Grid3 g = sheared_box(7, 0.5);
  Elliptic3dOptions o;
  o.sliding = {BlockFace::JMin, BlockFace::JMin};
  EXPECT_THROW(elliptic_3d(g, o), InputError);
  o.sliding = {BlockFace::KMax};
  o.walls = {BlockFace::KMax};
  EXPECT_THROW(elliptic_3d(g, o), InputError);
  o.walls.clear();
  o.sliding = {static_cast<BlockFace>(7)};
  EXPECT_THROW(elliptic_3d(g, o), InputError);
  // A periodic direction's faces are its cut.
  Grid3 ring(9, 4, 3);
  for (std::size_t i = 0; i < 9; ++i)
    for (std::size_t j = 0; j < 4; ++j)
      for (std::size_t k = 0; k < 3; ++k) {
        const double t = -2 * M_PI * double(i % 8) / 8, r = 1 + 0.3 * double(j);
        double* p = ring.at(i, j, k);
        p[0] = r * std::cos(t);
        p[1] = r * std::sin(t);
        p[2] = 0.2 * double(k);
      }
  Elliptic3dOptions po;
  po.periodic = {true, false, false};
  po.sliding = {BlockFace::IMin};
  EXPECT_THROW(elliptic_3d(ring, po), InputError);
  po.sliding = {BlockFace::KMin, BlockFace::KMax};
  const auto r = elliptic_3d(ring, po);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.sliding_points, int(2 * 8 * 2));  // all around i, off the j edges
}

TEST(Elliptic3dSlide, SlidingEdgesStayOnTheirStraightEdgesAndCornersStay) {
  const std::size_t n = 13;
  const Grid3 g = sheared_box(n, 0.8);
  Elliptic3dOptions o;
  o.sliding = {BlockFace::IMin, BlockFace::IMax};
  o.sliding_edges = true;
  const auto r = elliptic_3d(g, o);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.sliding_edge_points, int(2 * 4 * (n - 2)));
  EXPECT_LT(r.sliding_angle_max_deg, 1e-4);
  double off_line = 0, moved = 0;
  for (std::size_t i : {std::size_t(0), n - 1})
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t side : {std::size_t(0), n - 1}) {
        // The edge along k at j = side and the edge along j at k = side: x, and y or z, stay.
        const Vec3 pk = point(r.grid, i, side, a), pj = point(r.grid, i, a, side);
        const Vec3 qk = point(g, i, side, a), qj = point(g, i, a, side);
        off_line = std::max({off_line, std::abs(pk[0] - qk[0]), std::abs(pk[1] - qk[1]), std::abs(pj[0] - qj[0]),
                             std::abs(pj[2] - qj[2])});
        moved = std::max({moved, norm(minus(pk, qk)), norm(minus(pj, qj))});
        if (a == 0 || a == n - 1) EXPECT_EQ(norm(minus(pk, qk)), 0.0);  // corners stay
      }
  EXPECT_LT(off_line, 1e-12);
  EXPECT_GT(moved, 1e-3);
  // Edges between two fixed faces stay: the i-edges of the box.
  for (std::size_t a = 0; a < n; ++a) EXPECT_EQ(norm(minus(point(r.grid, a, 0, 0), point(g, a, 0, 0))), 0.0);
}

TEST(Elliptic3dSlide, ABadSlidingMarginIsAnInputError) {
  const Grid3 g = sheared_box(7, 0.5);
  Elliptic3dOptions o;
  o.sliding = {BlockFace::IMin};
  for (double m : {-0.1, 1.0, std::nan("")}) {
    o.sliding_margin = m;
    EXPECT_THROW(elliptic_3d(g, o), InputError);
  }
  o.sliding_margin = 0.3;
  EXPECT_TRUE(elliptic_3d(g, o).converged);
}

TEST(Elliptic3dSlide, TheMarginKeepsEverySlidingPointItsShareOfTheIndexDistanceToTheEdges) {
  // The clamp works in face (edge) index coordinates: a point starting at index a of a direction
  // with n points stays in [m a, (n - 1) - m (n - 1 - a)]. On x = 0 of the slanted box those are
  // (n - 1) (y, z), and the foot from the row next to y = 1 (and from its edges' points) lies past
  // the y = 1 edge, so without a margin the points there run onto it.
  const std::size_t n = 9;
  const double last = double(n - 1);
  const Grid3 g0 = test::slanted_box(n, 1.3);
  // The smallest share kept of the initial index distance to either end, over the face's points
  // off its edges (face) and the points of its four edges off the corners (edges).
  auto kept = [&](const Grid3& g, double& face, double& edges) {
    auto share = [&](double now, double start) { return std::min(now / start, (last - now) / (last - start)); };
    face = edges = 1;
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k) {
        const Vec3 p = point(g, 0, j, k);
        const double u = p[1] * last, v = p[2] * last;
        const bool on_j = j == 0 || j == n - 1, on_k = k == 0 || k == n - 1;
        if (!on_j && !on_k) face = std::min({face, share(u, double(j)), share(v, double(k))});
        if (on_j && !on_k) edges = std::min(edges, share(v, double(k)));
        if (on_k && !on_j) edges = std::min(edges, share(u, double(j)));
      }
  };
  Elliptic3dOptions o;
  o.sliding = {BlockFace::IMin};
  o.sliding_edges = true;
  o.sliding_margin = 0.3;
  const auto r = elliptic_3d(g0, o);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.sliding_edge_points, int(4 * (n - 2)));
  double face = 0, edges = 0;
  kept(r.grid, face, edges);
  EXPECT_GE(face, 0.3 - 1e-12);
  EXPECT_GE(edges, 0.3 - 1e-12);
  EXPECT_LT(face, 0.3 + 1e-9);  // the clamp acts on the face and on its edges
  EXPECT_LT(edges, 0.3 + 1e-9);
  // Without a margin the same points come closer (after 10 iterations; converged they pile up
  // against the edge in collapsed cells).
  o.sliding_margin = 0;
  o.max_iterations = 10;
  kept(elliptic_3d(g0, o).grid, face, edges);
  EXPECT_LT(face, 0.3);
  EXPECT_LT(edges, 0.3);
}
