#include <gtest/gtest.h>

#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/structured/stretching.hpp"
#include "meshloom/structured/successive_layers.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {

const double kPi = std::acos(-1.0);

Points line(std::size_t n, double x0, double x1) {
  Points p(n, 2);
  for (std::size_t k = 0; k < n; ++k) p.at(k)[0] = x0 + (x1 - x0) * double(k) / double(n - 1);
  return p;
}

// Ellipse x = a cos t, y = b sin t, counter-clockwise, first point not repeated.
Points ellipse(std::size_t n, double a, double b) {
  Points p(n, 2);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 2 * kPi * double(k) / double(n);
    p.at(k)[0] = a * std::cos(t);
    p.at(k)[1] = b * std::sin(t);
  }
  return p;
}

double quad_area(const Grid2& g, std::size_t i, std::size_t j) {
  const double* a = g.at(i, j); const double* b = g.at(i + 1, j);
  const double* c = g.at(i + 1, j + 1); const double* d = g.at(i, j + 1);
  return 0.5 * ((c[0] - a[0]) * (d[1] - b[1]) - (c[1] - a[1]) * (d[0] - b[0]));
}

double edge(const Grid2& g, std::size_t i0, std::size_t j0, std::size_t i1, std::size_t j1) {
  return distance(g.at(i0, j0), g.at(i1, j1), 2);
}

}  // namespace

TEST(SuccessiveLayers, PlateGivesRectanglesAtTheStretchedDistances) {
  const auto g = successive_layers(line(11, 0, 2), 1.0, 8, -2.0);
  ASSERT_EQ(g.ni, 11u);
  ASSERT_EQ(g.nj, 9u);
  const auto delta = exponential(1.0, 8, -2.0);
  for (std::size_t i = 0; i < g.ni; ++i)
    for (std::size_t j = 0; j < g.nj; ++j) {
      EXPECT_NEAR(g.at(i, j)[0], 0.2 * double(i), 1e-12);
      EXPECT_NEAR(g.at(i, j)[1], delta[j], 1e-12);  // the grid lies on the left of the point order
    }
}

TEST(SuccessiveLayers, UndampedCellsHaveTheAreasOfEq335) {
  // An open arc of a circle, convex toward the grid, with uneven spacing.
  Points p(15, 2);
  for (std::size_t k = 0; k < p.count; ++k) {
    const double u = double(k) / 14, th = kPi * (0.8 - 0.6 * u * (0.6 + 0.4 * u));
    p.at(k)[0] = std::cos(th);
    p.at(k)[1] = std::sin(th);
  }
  for (double eps : {0.0, 0.25, 1.0}) {
    SuccessiveLayersOptions o;
    o.epsilon = eps;
    o.damping = 0;
    o.corner_angle_deg = 180;  // the exact areas of eq. 3.3.5, without the corner variation of h
    const auto g = successive_layers(p, 0.5, 6, -3.0, o);
    const auto delta = exponential(0.5, 6, -3.0);
    for (std::size_t j = 0; j + 1 < g.nj; ++j)
      for (std::size_t i = 0; i + 1 < g.ni; ++i) {
        const double want = (eps * edge(g, i, j, i + 1, j) + (1 - eps) * edge(g, i, 0, i + 1, 0)) * (delta[j + 1] - delta[j]);
        EXPECT_NEAR(quad_area(g, i, j), want, 1e-12 * want + 1e-15) << "eps " << eps << " cell " << i << "," << j;
      }
  }
}

TEST(SuccessiveLayers, EllipseGrowsOutwardWithoutFolds) {
  const auto curve = ellipse(80, 1.0, 0.1);
  for (std::size_t damping : {0u, 5u}) {
    SuccessiveLayersOptions o;
    o.damping = damping;
    o.closure = Closure::Closed;
    const auto g = successive_layers(curve, 0.1, 10, -5.0, o);
    ASSERT_EQ(g.ni, 80u);
    // Counter-clockwise input runs clockwise in the grid (exterior on the left): p0 first, then p79.
    EXPECT_NEAR(g.at(1, 0)[0], curve.at(79)[0], 1e-15);
    for (std::size_t i = 0; i < g.ni; ++i) {
      const std::size_t i1 = (i + 1) % g.ni;
      for (std::size_t j = 0; j + 1 < g.nj; ++j) {
        const double* a = g.at(i, j); const double* b = g.at(i1, j);
        const double* c = g.at(i1, j + 1); const double* d = g.at(i, j + 1);
        const double area = 0.5 * ((c[0] - a[0]) * (d[1] - b[1]) - (c[1] - a[1]) * (d[0] - b[0]));
        EXPECT_GT(area, 0) << "cell " << i << "," << j;
      }
      const double x = g.at(i, 10)[0], y = g.at(i, 10)[1];
      EXPECT_GT(x * x + y * y / 0.01, 1.0);  // outside the ellipse
    }
  }
}

TEST(SuccessiveLayers, RepeatedSeamPointIsKept) {
  auto curve = ellipse(40, 1.0, 0.5);
  Points closed(41, 2);
  std::copy(curve.xyz.begin(), curve.xyz.end(), closed.xyz.begin());
  closed.at(40)[0] = curve.at(0)[0];
  closed.at(40)[1] = curve.at(0)[1];
  const auto g = successive_layers(closed, 0.2, 4, 0.0);
  ASSERT_EQ(g.ni, 41u);
  for (std::size_t j = 0; j < g.nj; ++j) {
    EXPECT_EQ(g.at(0, j)[0], g.at(40, j)[0]);
    EXPECT_EQ(g.at(0, j)[1], g.at(40, j)[1]);
  }
}

TEST(SuccessiveLayers, LinesLeaveTheWallAlongTheBisector) {
  SuccessiveLayersOptions o;
  o.closure = Closure::Closed;
  const auto g = successive_layers(ellipse(120, 1.0, 0.6), 0.05, 3, 0.0, o);
  const std::size_t n = g.ni;
  std::size_t off_bisector = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double* a = g.at((i + n - 1) % n, 0); const double* b = g.at(i, 0); const double* c = g.at((i + 1) % n, 0);
    const double* e = g.at(i, 1);
    // Angles of the grid line to the normals of the two edges at b, and the turning angle at b.
    auto angle = [](double ux, double uy, double vx, double vy) {
      return std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy);
    };
    const double lx = e[0] - b[0], ly = e[1] - b[1];
    const double to_ab = angle(lx, ly, -(b[1] - a[1]), b[0] - a[0]);
    const double to_bc = angle(lx, ly, -(c[1] - b[1]), c[0] - b[0]);
    const double turn = angle(b[0] - a[0], b[1] - a[1], c[0] - b[0], c[1] - b[1]);
    EXPECT_LE(std::max(to_ab, to_bc), turn + 1e-12) << "point " << i;
    if (std::abs(to_ab - to_bc) > 1e-9) ++off_bisector;
  }
  EXPECT_LE(off_bisector, 2u);  // the two points of the rectangular first cell
}

TEST(SuccessiveLayers, FoldingIsAMeshingError) {
  // Inside a semicircle of radius 1 marching 2 units: the lines meet at the centre.
  Points p(21, 2);
  for (std::size_t k = 0; k < p.count; ++k) {
    const double th = -kPi * double(k) / 20;  // clockwise upper half: the centre is on the left
    p.at(k)[0] = std::cos(th + kPi);
    p.at(k)[1] = -std::sin(th + kPi);
  }
  try {
    successive_layers(p, 2.0, 20, 0.0);
    FAIL() << "no MeshingError";
  } catch (const MeshingError& e) {
    EXPECT_NE(std::string(e.what()).find("layer"), std::string::npos) << e.what();
  }
}

TEST(SuccessiveLayers, BadInputIsAnInputError) {
  EXPECT_THROW(successive_layers(line(2, 0, 1), 1, 4, 0), InputError);
  EXPECT_THROW(successive_layers(line(5, 0, 1), 1, 0, 0), InputError);
  EXPECT_THROW(successive_layers(line(5, 0, 1), -1, 4, 0), InputError);
  SuccessiveLayersOptions o;
  o.epsilon = 1.5;
  EXPECT_THROW(successive_layers(line(5, 0, 1), 1, 4, 0, o), InputError);
  auto nan = line(5, 0, 1);
  nan.at(2)[1] = std::nan("");
  EXPECT_THROW(successive_layers(nan, 1, 4, 0), InputError);
  auto twice = line(5, 0, 1);
  twice.at(2)[0] = twice.at(1)[0];
  EXPECT_THROW(successive_layers(twice, 1, 4, 0), InputError);
  Points bow(5, 2);  // a figure-eight: edges 0-1 and 2-3 cross
  bow.xyz = {0, 0, 1, 1, 1, 0, 0, 1, -1, 2};
  EXPECT_THROW(successive_layers(bow, 0.1, 4, 0), InputError);
  Points flat(4, 2);
  flat.xyz = {0, 0, 1, 0, 2, 0, 0, 0};
  o = {};
  o.closure = Closure::Closed;
  EXPECT_THROW(successive_layers(flat, 0.1, 2, 0, o), InputError);
  Points space(4, 3);
  EXPECT_THROW(successive_layers(space, 0.1, 2, 0), InputError);
}
