#include <gtest/gtest.h>

#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/structured/curve.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
Points circle(std::size_t n, double r) {
  Points p(n, 2);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * M_PI * double(i) / double(n);
    p.at(i)[0] = r * std::cos(t);
    p.at(i)[1] = r * std::sin(t);
  }
  return p;
}
}  // namespace

TEST(Curve, PolylineArcLength) {
  Points p(3, 2);
  p.xyz = {0, 0, 3, 0, 3, 4};
  Polyline line(p);
  EXPECT_DOUBLE_EQ(line.length(), 7.0);
  const auto q = line.point_at(5.0 / 7.0);
  EXPECT_NEAR(q[0], 3.0, 1e-12);
  EXPECT_NEAR(q[1], 2.0, 1e-12);
}

TEST(Curve, PeriodicSplineOfACircle) {
  CubicSpline spline(circle(24, 2.0), true);
  EXPECT_NEAR(spline.length(), 4 * M_PI, 1e-3);
  // Equal arc-length fractions give points on the circle, equally spaced.
  std::vector<double> s;
  for (int i = 0; i <= 48; ++i) s.push_back(i / 48.0);
  const auto pts = spline.points_at(s);
  for (std::size_t i = 0; i < pts.count; ++i) EXPECT_NEAR(std::hypot(pts.at(i)[0], pts.at(i)[1]), 2.0, 2e-4);
  for (std::size_t i = 1; i < pts.count; ++i)
    EXPECT_NEAR(distance(pts.at(i - 1), pts.at(i), 2), distance(pts.at(0), pts.at(1), 2), 1e-4);
  EXPECT_NEAR(distance(pts.at(0), pts.at(48), 2), 0.0, 1e-12);  // closed
}

TEST(Curve, OpenSplineInterpolatesItsPoints) {
  Points p(4, 3);
  p.xyz = {0, 0, 0, 1, 1, 0, 2, 0, 1, 3, 1, 1};
  CubicSpline spline(p);
  const auto end = spline.point_at(1.0);
  EXPECT_NEAR(end[0], 3, 1e-12);
  EXPECT_NEAR(end[2], 1, 1e-12);
}

TEST(Curve, BadInputs) {
  Points one(1, 2);
  EXPECT_THROW(Polyline{one}, InputError);
  Points same(3, 2);
  EXPECT_THROW(Polyline{same}, InputError);  // zero length
  Points dup(3, 2);
  dup.xyz = {0, 0, 1, 0, 1, 0};
  EXPECT_THROW(CubicSpline{dup}, InputError);
  Points nan(2, 2);
  nan.xyz = {0, 0, std::nan(""), 1};
  EXPECT_THROW(Polyline{nan}, InputError);
}
