// Translated periodic pairs (a cascade passage's periodic lines) and wall control on j = nj - 1.
#include <gtest/gtest.h>

#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
constexpr double kLength = 2, kHeight = 1;

// The affine grid of a sheared strip: j = 0 along y = 0 with spacing dx, j = nj - 1 one height up
// and `offset` points back, so that point i of j = 0 plus (0, kHeight) is point i + offset of
// j = nj - 1. Winslow's equations hold exactly on it.
Grid2 sheared_strip(std::size_t ni, std::size_t nj, long offset) {
  Grid2 g(ni, nj, 2);
  const double dx = kLength / double(ni - 1);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) {
      const double s = double(j) / double(nj - 1);
      g.at(i, j)[0] = dx * (double(i) - s * double(offset));
      g.at(i, j)[1] = kHeight * s;
    }
  return g;
}
// `exact` with its interior and the free points of j = 0 (and their partners) moved.
Grid2 wobbled(const Grid2& exact, long offset, double amount) {
  Grid2 g = exact;
  for (std::size_t i = 1; i + 1 < g.ni; ++i)
    for (std::size_t j = 1; j + 1 < g.nj; ++j) {
      g.at(i, j)[0] += amount * std::sin(3.0 * double(i) + 5.0 * double(j));
      g.at(i, j)[1] += amount * std::cos(2.0 * double(i) - 7.0 * double(j));
    }
  const std::size_t first = offset < 0 ? std::size_t(-offset) : 0, last = g.ni - 1 - (offset > 0 ? std::size_t(offset) : 0);
  for (std::size_t i = first + 1; i < last; ++i) {
    g.at(i, 0)[0] += amount * std::sin(1.7 * double(i));
    g.at(std::size_t(long(i) + offset), g.nj - 1)[0] = g.at(i, 0)[0];
  }
  return g;
}
EllipticOptions strip_options(std::size_t ni, long offset) {
  EllipticOptions o;
  o.wall_control = false;
  o.interior_control = false;  // plain Winslow: the affine grid is its solution
  o.translation = {0, kHeight};
  const std::size_t first = offset < 0 ? std::size_t(-offset) : 0, last = ni - 1 - (offset > 0 ? std::size_t(offset) : 0);
  o.translated_pairs = {{first, last, offset}};
  o.tolerance = 1e-11;
  return o;
}
double max_error(const Grid2& a, const Grid2& b) {
  double e = 0;
  for (std::size_t q = 0; q < a.xyz.size(); ++q) e = std::max(e, std::abs(a.xyz[q] - b.xyz[q]));
  return e;
}
}  // namespace

TEST(EllipticTranslated, ShearedStripComesBackThroughItsPeriodicLines) {
  for (long offset : {0L, 3L, -2L})
    for (auto solver : {LinearSolver::Direct, LinearSolver::Multigrid}) {
      const Grid2 exact = sheared_strip(25, 13, offset);
      EllipticOptions o = strip_options(25, offset);
      o.linear_solver = solver;
      const auto r = elliptic_2d(wobbled(exact, offset, 0.02), o);
      EXPECT_TRUE(r.converged) << offset;
      EXPECT_LT(max_error(r.grid, exact), 1e-9) << offset;
      const auto& pair = o.translated_pairs[0];
      for (std::size_t i = pair.first; i <= pair.last; ++i) {  // copies exactly one translation away
        EXPECT_EQ(r.grid.at(std::size_t(long(i) + offset), 12)[0], r.grid.at(i, 0)[0]);
        EXPECT_EQ(r.grid.at(std::size_t(long(i) + offset), 12)[1], r.grid.at(i, 0)[1] + kHeight);
      }
    }
}

TEST(EllipticTranslated, HeldPeriodicLinesKeepTheirKinks) {
  const Grid2 exact = sheared_strip(25, 13, 3);
  EllipticOptions o = strip_options(25, 3);
  o.translated_pairs.clear();
  const auto r = elliptic_2d(wobbled(exact, 3, 0.02), o);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(max_error(r.grid, exact), 1e-3);  // the moved j = 0 points stay where they were put
}

TEST(EllipticTranslated, WallControlOnBothSidesOfAChannel) {
  // A channel between two bumped walls, lines clustered toward both; j = nj - 1 is the upper wall.
  const std::size_t ni = 41, nj = 25;
  Grid2 g(ni, nj, 2);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) {
      const double x = 3.0 * double(i) / double(ni - 1), s = double(j) / double(nj - 1);
      const double bottom = 0.15 * std::exp(-8 * (x - 1.2) * (x - 1.2)), top = 1 - 0.1 * std::exp(-8 * (x - 1.8) * (x - 1.8));
      const double t = 0.5 * (1 + std::tanh(3 * (2 * s - 1)) / std::tanh(3.0));
      g.at(i, j)[0] = x;
      g.at(i, j)[1] = bottom + (top - bottom) * t;
    }
  EllipticOptions o;
  o.first_cell = 4e-3;
  o.wall_range = {0, ni - 1};
  o.wall_range_top = {0, ni - 1};
  o.sliding = {Side::IMin, Side::IMax};
  const auto r = elliptic_2d(g, o);
  ASSERT_TRUE(r.converged);
  EXPECT_LT(r.wall_angle_max_deg, 0.05);
  EXPECT_LT(r.first_cell_max_error, 1e-3);
  for (std::size_t i = 2; i + 2 < ni; ++i)  // measured here too, on the upper wall
    for (int side = 0; side < 2; ++side) {
      const std::size_t jw = side ? nj - 1 : 0, j1 = side ? nj - 2 : 1;
      const double tx = r.grid.at(i + 1, jw)[0] - r.grid.at(i - 1, jw)[0], ty = r.grid.at(i + 1, jw)[1] - r.grid.at(i - 1, jw)[1];
      const double dx = r.grid.at(i, j1)[0] - r.grid.at(i, jw)[0], dy = r.grid.at(i, j1)[1] - r.grid.at(i, jw)[1];
      const double tl = std::hypot(tx, ty);
      EXPECT_LT(std::abs(tx * dx + ty * dy) / tl, 1e-5) << i << " " << side;
      EXPECT_NEAR(std::abs(tx * dy - ty * dx) / tl, 4e-3, 4e-6) << i << " " << side;
    }
}

TEST(EllipticTranslated, BadPairsAreInputErrors) {
  const Grid2 exact = sheared_strip(25, 13, 3);
  EllipticOptions o = strip_options(25, 3);
  o.translation = {0.1, kHeight};  // not the translation between the lines
  EXPECT_THROW(elliptic_2d(exact, o), InputError);
  o = strip_options(25, 3);
  o.translated_pairs = {{0, 10, 3}, {10, 21, 3}};  // point 10 in both
  EXPECT_THROW(elliptic_2d(exact, o), InputError);
  o = strip_options(25, 3);
  o.translated_pairs = {{0, 23, 3}};  // partners past the end
  EXPECT_THROW(elliptic_2d(exact, o), InputError);
  o = strip_options(25, 3);
  o.wall_control = true;  // no wall_range: j = 0 would be all wall
  EXPECT_THROW(elliptic_2d(exact, o), InputError);
  o = strip_options(25, 3);
  o.wake_points = 3;
  EXPECT_THROW(elliptic_2d(exact, o), InputError);
  o = strip_options(25, 3);
  o.translated_pairs.clear();
  o.translation = {0, 0};
  o.wall_range_top = {4, 5};  // no point between its ends
  o.wall_control = true;
  o.wall_range = {0, 10};
  EXPECT_THROW(elliptic_2d(exact, o), InputError);
  o = strip_options(25, 3);
  o.wall_control = true;
  o.wall_range = {0, 24};  // its points would float with the pair
  EXPECT_THROW(elliptic_2d(exact, o), InputError);
}
