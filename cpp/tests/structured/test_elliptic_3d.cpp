#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic_3d.hpp"
#include "meshloom/structured/hyperbolic_3d.hpp"
#include "support/elliptic_3d_cases.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
using test::min_corner_jacobian;
using Map = std::function<void(double, double, double, double*)>;

// A grid from a map of the unit cube, its interior moved by `wobble` (a smooth bump that vanishes
// on the boundary) so that there is something to solve.
Grid3 mapped(std::size_t ni, std::size_t nj, std::size_t nk, const Map& f, double wobble) {
  Grid3 g(ni, nj, nk);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j)
      for (std::size_t k = 0; k < nk; ++k) {
        double u = double(i) / double(ni - 1), v = double(j) / double(nj - 1), w = double(k) / double(nk - 1);
        const double bump = wobble * std::sin(M_PI * u) * std::sin(M_PI * v) * std::sin(M_PI * w);
        f(u + bump * std::sin(3 * v), v + bump * std::cos(2 * w), w + bump * std::sin(2 * u), g.at(i, j, k));
      }
  return g;
}
void box(double u, double v, double w, double* p) {
  p[0] = 2 * u;
  p[1] = v;
  p[2] = 1.5 * w;
}
// Cylindrical annulus 1 <= r <= 3, 0 <= z <= 1, theta = -2 pi u (i periodic), radius from v by `radial`.
Map annulus(std::function<double(double)> radial) {
  return [radial](double u, double v, double w, double* p) {
    const double r = radial(v), t = -2 * M_PI * u;  // clockwise: a right-handed grid
    p[0] = r * std::cos(t);
    p[1] = r * std::sin(t);
    p[2] = w;
  };
}
}  // namespace

TEST(Elliptic3d, PlainWinslowMakesABoxWithUniformBoundaryPointsUniform) {
  const Grid3 g0 = mapped(13, 11, 9, box, 0.08);
  Elliptic3dOptions o;
  o.interior_control = false;
  const auto r = elliptic_3d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.residual, o.tolerance);
  EXPECT_GT(r.initial_residual, 1e-2);
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
  const Grid3 exact = mapped(13, 11, 9, box, 0);
  for (std::size_t q = 0; q < exact.xyz.size(); ++q) EXPECT_NEAR(r.grid.xyz[q], exact.xyz[q], 1e-7);
}

TEST(Elliptic3d, PeriodicAnnulusKeepsRadialLinesWithTheLogDistribution) {
  // ln r is harmonic: plain Winslow puts the radial points at r = a (b/a)^s, on radial lines
  // equally spaced in theta, whatever the initial interior.
  const std::size_t ni = 49, nj = 17, nk = 5;
  auto log_radius = [](double s) { return std::pow(3.0, s); };
  Grid3 g0 = mapped(ni, nj, nk, annulus([](double s) { return 1 + 2 * s; }), 0.03);
  const Grid3 exact = mapped(ni, nj, nk, annulus(log_radius), 0);
  for (std::size_t i = 0; i < ni; ++i)  // boundary points as the exact answer, interior not
    for (std::size_t j = 0; j < nj; ++j)
      for (std::size_t k = 0; k < nk; ++k)
        if (j == 0 || j == nj - 1 || k == 0 || k == nk - 1)
          for (int x = 0; x < 3; ++x) g0.at(i, j, k)[x] = exact.at(i, j, k)[x];
  for (std::size_t j = 0; j < nj; ++j)  // the mapped wobble breaks the seam a little: close it
    for (std::size_t k = 0; k < nk; ++k)
      for (int x = 0; x < 3; ++x) g0.at(ni - 1, j, k)[x] = g0.at(0, j, k)[x];
  Elliptic3dOptions o;
  o.periodic = {true, false, false};
  o.interior_control = false;
  const auto r = elliptic_3d(g0, o);
  ASSERT_TRUE(r.converged);
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
  double worst_r = 0, worst_t = 0;
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j)
      for (std::size_t k = 0; k < nk; ++k) {
        const double* p = r.grid.at(i, j, k);
        const double* e = exact.at(i, j, k);
        worst_r = std::max(worst_r, std::abs(std::hypot(p[0], p[1]) / std::hypot(e[0], e[1]) - 1));
        worst_t = std::max(worst_t, std::abs(std::remainder(std::atan2(p[1], p[0]) - std::atan2(e[1], e[0]), 2 * M_PI)));
        EXPECT_NEAR(p[2], e[2], 1e-7);
      }
  EXPECT_LT(worst_r, 2e-3);   // the discretization error of the log profile
  EXPECT_LT(worst_t, 1e-7);   // radial lines stay radial
  EXPECT_GT(worst_r, 1e-6);   // ... and the check above is not trivially the initial grid
  for (std::size_t j = 0; j < nj; ++j)
    for (std::size_t k = 0; k < nk; ++k)
      for (int x = 0; x < 3; ++x) EXPECT_EQ(r.grid.at(0, j, k)[x], r.grid.at(ni - 1, j, k)[x]);
}

TEST(Elliptic3d, InitialControlReproducesASmoothStretchedGrid) {
  auto stretched = [](double u, double v, double w, double* p) {
    p[0] = 2 * std::expm1(2 * u) / std::expm1(2);
    p[1] = std::sinh(2 * v) / std::sinh(2);
    p[2] = w * w + 0.5 * w;
  };
  const Grid3 g0 = mapped(15, 13, 11, stretched, 0);
  Elliptic3dOptions o;
  const auto r = elliptic_3d(g0, o);
  EXPECT_TRUE(r.converged);
  for (std::size_t q = 0; q < g0.xyz.size(); ++q) EXPECT_NEAR(r.grid.xyz[q], g0.xyz[q], 1e-8);
  // Plain Winslow on the same grid moves the points: the control is what holds them.
  o.interior_control = false;
  const auto plain = elliptic_3d(g0, o);
  double moved = 0;
  for (std::size_t q = 0; q < g0.xyz.size(); ++q) moved = std::max(moved, std::abs(plain.grid.xyz[q] - g0.xyz[q]));
  EXPECT_GT(moved, 1e-2);
}

TEST(Elliptic3d, RejectsBadInput) {
  const Grid3 good = mapped(5, 5, 5, box, 0);
  Elliptic3dOptions o;
  EXPECT_THROW(elliptic_3d(mapped(5, 2, 5, box, 0), o), InputError);
  Grid3 nan = good;
  nan.at(2, 2, 2)[1] = std::nan("");
  EXPECT_THROW(elliptic_3d(nan, o), InputError);
  Grid3 folded = good;
  folded.at(2, 2, 2)[0] = 1.9;  // beyond its i-neighbours
  EXPECT_THROW(elliptic_3d(folded, o), InputError);
  Elliptic3dOptions periodic;
  periodic.periodic = {false, true, false};  // the box's j = 0 and j = 4 planes differ
  EXPECT_THROW(elliptic_3d(good, periodic), InputError);
  Elliptic3dOptions bad = o;
  bad.tolerance = 0;
  EXPECT_THROW(elliptic_3d(good, bad), InputError);
  bad = o;
  bad.max_iterations = 0;
  EXPECT_THROW(elliptic_3d(good, bad), InputError);
  EXPECT_NO_THROW(elliptic_3d(good, o));
}

TEST(Elliptic3d, ProgressCanStopTheSolve) {
  Elliptic3dOptions o;
  o.interior_control = false;
  int calls = 0;
  o.progress = [&](double, const std::string&) { return ++calls < 2; };
  EXPECT_THROW(elliptic_3d(mapped(17, 17, 17, box, 0.08), o), Cancelled);
  EXPECT_EQ(calls, 2);
}

TEST(Elliptic3d, LeftHandedGridsAreSolvedToo) {
  Grid3 g0 = mapped(9, 9, 9, box, 0.08);
  for (std::size_t q = 0; q < g0.xyz.size(); q += 3) g0.xyz[q] = -g0.xyz[q];  // mirror x
  Elliptic3dOptions o;
  o.interior_control = false;
  const auto r = elliptic_3d(g0, o);
  EXPECT_TRUE(r.converged);
  Grid3 exact = mapped(9, 9, 9, box, 0);
  for (std::size_t q = 0; q < exact.xyz.size(); q += 3) exact.xyz[q] = -exact.xyz[q];
  for (std::size_t q = 0; q < exact.xyz.size(); ++q) EXPECT_NEAR(r.grid.xyz[q], exact.xyz[q], 1e-7);
}

TEST(Elliptic3d, LinearIterationsPerSolveStayBoundedWhenTheGridDoubles) {
  // The multigrid preconditioner's point: BiCGSTAB needs about as many iterations on 33^3 as on
  // 17^3 (an unpreconditioned or ILU solver would need about twice as many).
  Elliptic3dOptions o;
  o.interior_control = false;
  double per_solve[2];
  const std::size_t sizes[2] = {17, 33};
  for (int s = 0; s < 2; ++s) {
    const auto r = elliptic_3d(mapped(sizes[s], sizes[s], sizes[s], box, 0.08), o);
    ASSERT_TRUE(r.converged);
    per_solve[s] = double(r.linear_iterations) / (3.0 * r.iterations);
  }
  EXPECT_LT(per_solve[1], 1.5 * per_solve[0]);
}

// A grid with poles (hyperbolic_3d off a whole sphere): the cells at the axis have collapsed
// corners, which are not folds; the solve smooths it with the poles fixed.
TEST(Elliptic3d, GridWithPolesIsSmoothed) {
  const std::size_t n_lon = 24, n_lat = 13;
  Grid2 s(n_lon, n_lat, 3);
  for (std::size_t i = 0; i < n_lon; ++i)
    for (std::size_t j = 0; j < n_lat; ++j) {
      const double lon = 2 * M_PI * double(i) / double(n_lon), lat = -M_PI / 2 + M_PI * double(j) / double(n_lat - 1);
      const bool pole = j == 0 || j + 1 == n_lat;
      double* p = s.at(i, j);
      p[0] = pole ? 0.0 : std::cos(lat) * std::cos(lon);
      p[1] = pole ? 0.0 : std::cos(lat) * std::sin(lon);
      p[2] = pole ? (j == 0 ? -1.0 : 1.0) : std::sin(lat);
    }
  Hyperbolic3dOptions h;
  for (int l = 1; l <= 12; ++l) h.distances.push_back(0.01 * (std::pow(1.3, l) - 1) / 0.3);
  h.periodic_i = true;
  h.j_min = h.j_max = PatchEdge::Pole;
  const Grid3 g = hyperbolic_3d(s, h);
  Elliptic3dOptions o;
  o.periodic = {true, false, false};
  const auto r = elliptic_3d(g, o);
  EXPECT_TRUE(r.converged);
  double moved = 0;
  for (std::size_t i = 0; i < g.ni; ++i)
    for (std::size_t k = 0; k < g.nk; ++k)
      for (std::size_t j : {std::size_t(0), n_lat - 1})
        for (int x = 0; x < 3; ++x) EXPECT_EQ(r.grid.at(i, j, k)[x], g.at(i, j, k)[x]);  // the poles stay
  for (std::size_t q = 0; q < g.xyz.size(); ++q) moved = std::max(moved, std::abs(r.grid.xyz[q] - g.xyz[q]));
  EXPECT_GT(moved, 1e-4);  // the interior is solved, not returned as given
  // No cell folds: every corner not on the collapsed axis keeps its sign.
  for (std::size_t i = 0; i + 1 < r.grid.ni; ++i)
    for (std::size_t j = 1; j + 2 < r.grid.nj; ++j)
      for (std::size_t k = 0; k + 1 < r.grid.nk; ++k) {
        const double* a = r.grid.at(i, j, k);
        const double* b = r.grid.at(i + 1, j, k);
        const double* c = r.grid.at(i, j + 1, k);
        const double* d = r.grid.at(i, j, k + 1);
        const double e[3][3] = {{b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                                {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
                                {d[0] - a[0], d[1] - a[1], d[2] - a[2]}};
        const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                           e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                           e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
        EXPECT_GT(det, 0) << i << ", " << j << ", " << k;
      }
}
