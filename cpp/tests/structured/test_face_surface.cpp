// The bilinear face surfaces that the 3-D elliptic solver's sliding faces move on (internal).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "meshloom/errors.hpp"
#include "structured/elliptic_3d/face_surface.hpp"
#include "support/vec3.hpp"

using namespace meshloom;
using meshloom::structured::internal::FaceSurface;

namespace {
using test::dot;
using test::minus;
using test::norm;
using test::Vec3;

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
