#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/structured/hyperbolic.hpp"
#include "meshloom/structured/quality.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
Points circle(std::size_t n, double r, bool clockwise) {
  Points p(n, 2);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = (clockwise ? -1 : 1) * 2 * M_PI * double(k) / double(n);
    p.at(k)[0] = r * std::cos(t);
    p.at(k)[1] = r * std::sin(t);
  }
  return p;
}
std::vector<double> geometric_distances(std::size_t layers, double first, double ratio) {
  std::vector<double> d;
  double h = first, s = 0;
  for (std::size_t l = 0; l < layers; ++l, h *= ratio) d.push_back(s += h);
  return d;
}
}  // namespace

TEST(Hyperbolic, FlatPlateMarchesStraightUp) {
  Points plate(21, 2);
  for (std::size_t k = 0; k < 21; ++k) plate.at(k)[0] = double(k) / 20;
  HyperbolicOptions opt;
  opt.distances = geometric_distances(30, 1e-3, 1.2);
  opt.start = MarchEnd::ConstantX;
  opt.end = MarchEnd::ConstantX;
  const auto g = hyperbolic_2d(plate, opt);
  ASSERT_EQ(g.ni, 21u);
  ASSERT_EQ(g.nj, 31u);
  for (std::size_t k = 0; k < 21; ++k)
    for (std::size_t l = 1; l < 31; ++l) {
      EXPECT_NEAR(g.at(k, l)[0], double(k) / 20, 1e-12);
      EXPECT_NEAR(g.at(k, l)[1], opt.distances[l - 1], 1e-12);
    }
}

TEST(Hyperbolic, CircleGivesConcentricOrthogonalLayers) {
  HyperbolicOptions opt;
  opt.distances = geometric_distances(40, 1e-3, 1.15);
  opt.periodic = true;
  const std::size_t n = 64;
  const auto g = hyperbolic_2d(circle(n, 1.0, true), opt);  // clockwise: march outward
  ASSERT_EQ(g.ni, n + 1);
  for (std::size_t l = 0; l < g.nj; ++l) {
    const double r0 = std::hypot(g.at(0, l)[0], g.at(0, l)[1]);
    for (std::size_t k = 0; k < n; ++k) {
      const double r = std::hypot(g.at(k, l)[0], g.at(k, l)[1]);
      EXPECT_NEAR(r, r0, 1e-9 * r0);  // symmetry: every layer is a circle
      // Radial grid lines: the point stays on its ray.
      const double angle = std::atan2(g.at(k, l)[1], g.at(k, l)[0]);
      EXPECT_NEAR(std::remainder(angle + 2 * M_PI * double(k) / double(n), 2 * M_PI), 0.0, 1e-9);
    }
    if (l > 0) EXPECT_NEAR(r0 - 1.0, opt.distances[l - 1], 0.03 * opt.distances[l - 1]);  // marched distance
    EXPECT_DOUBLE_EQ(g.at(n, l)[0], g.at(0, l)[0]);  // the closing line repeats the first
  }
}

TEST(Hyperbolic, FoldsAreReportedWithTheirLayer) {
  HyperbolicOptions opt;
  opt.distances = geometric_distances(30, 0.05, 1.2);  // marches 9.9, far past the centre
  opt.periodic = true;
  opt.dissipation = 0;
  try {
    hyperbolic_2d(circle(32, 1.0, false), opt);  // counter-clockwise: marches inward
    FAIL() << "no fold reported";
  } catch (const MeshingError& e) {
    EXPECT_NE(std::string(e.what()).find("folds at layer"), std::string::npos) << e.what();
  }
}

TEST(Hyperbolic, BadInputs) {
  HyperbolicOptions opt;
  Points two(2, 2);
  two.xyz = {0, 0, 1, 0};
  opt.distances = {0.1, 0.2};
  EXPECT_THROW(hyperbolic_2d(two, opt), InputError);
  Points plate(5, 2);
  for (std::size_t k = 0; k < 5; ++k) plate.at(k)[0] = double(k);
  opt.distances = {0.1, 0.1};
  EXPECT_THROW(hyperbolic_2d(plate, opt), InputError);  // not increasing
  opt.distances = {};
  EXPECT_THROW(hyperbolic_2d(plate, opt), InputError);
  opt.distances = {0.1};
  plate.at(2)[0] = plate.at(1)[0];
  EXPECT_THROW(hyperbolic_2d(plate, opt), InputError);  // duplicate points
}

// An open curve with a mildly concave corner (6 degrees each side, toward the marching side) and
// points clustered geometrically toward it, like a C-grid's trailing edge.
TEST(Hyperbolic, ClusteredConcaveCornerMarchesManyLayersWithoutFolding) {
  const std::size_t half = 60;
  std::vector<double> s(half, 0.0);
  double h = 1e-3;
  for (std::size_t k = 1; k < half; ++k, h *= 1.08) s[k] = s[k - 1] + h;
  const double a = 6.0 * M_PI / 180.0;
  Points curve(2 * half - 1, 2);
  for (std::size_t k = 0; k < 2 * half - 1; ++k) {
    const double sk = k < half ? -s[half - 1 - k] : s[k - half + 1];
    curve.at(k)[0] = sk * std::cos(a);
    curve.at(k)[1] = std::abs(sk) * std::sin(a);
  }
  HyperbolicOptions opt;
  opt.distances = geometric_distances(200, 1e-4, 1.04);
  const double far = opt.distances.back();
  const auto g = hyperbolic_2d(curve, opt);  // defaults: dissipation and area smoothing on
  for (std::size_t k = 0; k + 1 < g.ni; ++k)
    for (std::size_t l = 0; l + 1 < g.nj; ++l) {
      const double* p = g.at(k, l);
      const double* q = g.at(k + 1, l + 1);
      const double* u = g.at(k + 1, l);
      const double* v = g.at(k, l + 1);
      const double area2 = (q[0] - p[0]) * (v[1] - u[1]) - (q[1] - p[1]) * (v[0] - u[0]);
      ASSERT_GT(area2, 0) << "cell " << k << ", " << l;
    }
  // The first layer is the requested height along the curve normal (no smoothing there).
  const std::size_t c = half - 1;
  EXPECT_NEAR(g.at(c, 1)[0], 0.0, 1e-12);
  EXPECT_NEAR(g.at(c, 1)[1], 1e-4, 1e-9);
  EXPECT_GT(g.at(c, g.nj - 1)[1], 0.98 * far);  // the corner's line reaches the outer distance
  const auto worst_angle = [](const Grid2& grid) {
    const auto q = grid_quality(grid);
    return *std::max_element(q.max_angle_deviation_deg.begin(), q.max_angle_deviation_deg.end());
  };
  EXPECT_LT(worst_angle(g), 10.0);
  // Without smoothing the corner's grid lines converge until cells fold or shear by over 45 degrees.
  opt.dissipation = 0;
  opt.area_smoothing = 0;
  try {
    EXPECT_GT(worst_angle(hyperbolic_2d(curve, opt)), 45.0);
  } catch (const MeshingError&) {
  }
}

// A closed lens (two parabolic arcs, 23 degrees included at both tips) with points clustered toward
// the tips, marched outward: the sharp convex tips are Chan & Steger corners, like an O-grid's
// sharp trailing edge.
TEST(Hyperbolic, SharpConvexCornersMarchTheirLayerIncrementsWithoutJumps) {
  const std::size_t m = 64, n = 2 * m;
  Points lens(n, 2);
  for (std::size_t k = 0; k < n; ++k) {  // clockwise from the tip at x = 1: lower arc, then upper
    const double x = std::cos(M_PI * double(k) / double(m));
    lens.at(k)[0] = x;
    lens.at(k)[1] = (k < m ? -0.1 : 0.1) * (1 - x * x);
  }
  HyperbolicOptions opt;
  opt.distances = geometric_distances(60, 1e-4, 1.12);
  opt.periodic = true;
  const auto g = hyperbolic_2d(lens, opt);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t l = 0; l + 1 < g.nj; ++l) {
      const double* p = g.at(k, l);
      const double* q = g.at(k + 1, l + 1);
      const double* u = g.at(k + 1, l);
      const double* v = g.at(k, l + 1);
      ASSERT_GT((q[0] - p[0]) * (v[1] - u[1]) - (q[1] - p[1]) * (v[0] - u[0]), 0) << "cell " << k << ", " << l;
    }
  auto spacing = [&](std::size_t k, std::size_t l) {
    return std::hypot(g.at(k, l + 1)[0] - g.at(k, l)[0], g.at(k, l + 1)[1] - g.at(k, l)[1]);
  };
  // Each tip's line marches the layer increments exactly, along the symmetry axis.
  for (std::size_t tip : {std::size_t(0), m})
    for (std::size_t l = 0; l + 1 < g.nj; ++l) {
      const double increment = opt.distances[l] - (l ? opt.distances[l - 1] : 0.0);
      EXPECT_NEAR(spacing(tip, l), increment, 1e-9 * increment) << "tip " << tip << ", layer " << l;
      EXPECT_NEAR(g.at(tip, l + 1)[1], 0.0, 1e-9);
    }
  // No spacing jump along any line near the tips (smoothing the tip used to stall its line for
  // layers and then jump by orders of magnitude).
  for (std::size_t k : {std::size_t(0), std::size_t(1), std::size_t(2), m - 2, m - 1, m, m + 1, m + 2, n - 2, n - 1})
    for (std::size_t l = 0; l + 2 < g.nj; ++l) {
      const double ratio = spacing(k, l + 1) / spacing(k, l);
      EXPECT_GT(ratio, 1 / 1.5) << "line " << k << ", layer " << l;
      EXPECT_LT(ratio, 1.5) << "line " << k << ", layer " << l;
    }
}
