#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "meshloom/errors.hpp"
#include "structured/elliptic_3d/edge_curve.hpp"
#include "support/vec3.hpp"

using namespace meshloom;
using meshloom::structured::internal::EdgeCurve;

namespace {
using test::dot;
using test::minus;
using test::norm;
using test::Vec3;
}  // namespace

TEST(EdgeCurve, ProjectionOnAStraightEdgeIsTheOrthogonalFootAndClampsAtTheEnds) {
  // Unevenly spaced points on a line through (1, 2, 3) along (1, -2, 0.5).
  const Vec3 o{1, 2, 3}, dir{1 / std::sqrt(5.25), -2 / std::sqrt(5.25), 0.5 / std::sqrt(5.25)};
  const double at[] = {0, 0.1, 0.35, 0.9, 1.2, 2.0};
  std::vector<Vec3> p;
  for (double s : at) p.push_back({o[0] + s * dir[0], o[1] + s * dir[1], o[2] + s * dir[2]});
  const EdgeCurve c(p);
  EXPECT_EQ(c.size(), 6u);
  EXPECT_LT(norm(minus(c.point(3), p[3])), 1e-15);
  // A point off the line by a vector perpendicular to it, over the chord 3..4, from t = 1.
  const Vec3 off{2 / std::sqrt(5.0), 1 / std::sqrt(5.0), 0};
  const double s = 1.0;  // between 0.9 and 1.2: t = 3 + 1/3
  const Vec3 q{o[0] + s * dir[0] + 0.7 * off[0], o[1] + s * dir[1] + 0.7 * off[1], o[2] + s * dir[2] + 0.7 * off[2]};
  double t = 1;
  const Vec3 foot = c.project(q, t);
  EXPECT_NEAR(t, 3 + 0.1 / 0.3, 1e-12);
  EXPECT_NEAR(dot(minus(q, foot), dir), 0, 1e-12);  // perpendicular
  const Vec3 from_o = minus(foot, o);
  EXPECT_LT(norm(minus(from_o, Vec3{dot(from_o, dir) * dir[0], dot(from_o, dir) * dir[1], dot(from_o, dir) * dir[2]})), 1e-12);
  // Beyond an end: clamped to it.
  t = 4;
  c.project({o[0] + 5 * dir[0], o[1] + 5 * dir[1], o[2] + 5 * dir[2]}, t);
  EXPECT_DOUBLE_EQ(t, 5);
  t = 1.5;
  c.project({o[0] - dir[0], o[1] - dir[1], o[2] - dir[2]}, t);
  EXPECT_DOUBLE_EQ(t, 0);
  // The window bounds the search: one chord from the start.
  t = 0.5;
  c.project({o[0] + 2 * dir[0], o[1] + 2 * dir[1], o[2] + 2 * dir[2]}, t, 1);
  EXPECT_LE(t, 2.0);
  EXPECT_GT(t, 1.0);
}

TEST(EdgeCurve, AClosedCircleWrapsAcrossItsCutAndFeetLieOnTheChords) {
  const std::size_t n = 17;  // 16 chords around the unit circle in z = 0.5
  std::vector<Vec3> p;
  for (std::size_t a = 0; a < n; ++a) {
    const double t = 2 * M_PI * double(a % (n - 1)) / double(n - 1);
    p.push_back({std::cos(t), std::sin(t), 0.5});
  }
  const EdgeCurve c(p, true);
  // From t = 0.5 toward angle -0.2: the foot is just before the cut (t < 0), not near t = 16.
  double t = 0.5;
  const Vec3 q{1.4 * std::cos(-0.2), 1.4 * std::sin(-0.2), 0.9};
  const Vec3 foot = c.project(q, t);
  EXPECT_LT(t, 0);
  EXPECT_GT(t, -1);
  EXPECT_LT(norm(minus(c.point(t), c.point(t + 16))), 1e-12);
  EXPECT_NEAR(foot[2], 0.5, 1e-15);
  // The foot is on the chord between the points at t = -1 and 0 and perpendicular to it.
  const Vec3 chord = minus(p[0], p[15]);
  EXPECT_NEAR(dot(minus(q, foot), chord), 0, 1e-12);
  const double sag = 1 - std::cos(M_PI / 16);
  const double r = std::hypot(foot[0], foot[1]);
  EXPECT_LE(r, 1 + 1e-12);
  EXPECT_GE(r, 1 - sag);
}

TEST(EdgeCurve, BadInputIsAnInputError) {
  EXPECT_THROW(EdgeCurve(std::vector<Vec3>(1)), InputError);
  EXPECT_THROW(EdgeCurve(std::vector<Vec3>(2), true), InputError);
  std::vector<Vec3> bad(3, Vec3{0, 0, 0});
  bad[1][2] = std::nan("");
  EXPECT_THROW(EdgeCurve(bad, false), InputError);
  const EdgeCurve c({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{2, 0, 0}});
  double t = std::nan("");
  EXPECT_THROW(c.project({0, 0, 0}, t), InputError);
  t = 0;
  EXPECT_THROW(c.project({0, std::nan(""), 0}, t), InputError);
  EXPECT_THROW(c.project({0, 0, 0}, t, -1), InputError);
}
