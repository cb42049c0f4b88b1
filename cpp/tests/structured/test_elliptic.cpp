#include <gtest/gtest.h>

#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic.hpp"
#include "meshloom/structured/hyperbolic.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
// Annulus O-grid (i periodic, clockwise so that j grows outward on the left), radii 1 and 4,
// with a perturbed interior so that there is something to solve.
Grid2 annulus(std::size_t ni, std::size_t nj, double wobble) {
  Grid2 g(ni, nj, 2);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) {
      const double t = -2 * M_PI * double(i % (ni - 1)) / double(ni - 1);
      const double s = double(j) / double(nj - 1);
      const double r = 1 + 3 * s * s;
      const bool interior = j > 0 && j + 1 < nj;
      const double dt = interior ? wobble * std::sin(3 * t) * s * (1 - s) : 0;
      g.at(i, j)[0] = r * std::cos(t + dt);
      g.at(i, j)[1] = r * std::sin(t + dt);
    }
  return g;
}
double min_signed_area(const Grid2& g) {
  double worst = 1e300;
  for (std::size_t i = 0; i + 1 < g.ni; ++i)
    for (std::size_t j = 0; j + 1 < g.nj; ++j) {
      const double* a = g.at(i, j);
      const double* b = g.at(i + 1, j);
      const double* c = g.at(i + 1, j + 1);
      const double* d = g.at(i, j + 1);
      worst = std::min(worst, (c[0] - a[0]) * (d[1] - b[1]) - (c[1] - a[1]) * (d[0] - b[0]));
    }
  return worst;
}
}  // namespace

TEST(Elliptic, AnnulusConvergesStaysPeriodicAndOrthogonalAtTheWall) {
  const Grid2 g0 = annulus(61, 21, 0.15);
  EllipticOptions o;
  o.periodic_i = true;
  o.first_cell = 0.02;
  const auto r = elliptic_2d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.residual, o.tolerance);
  EXPECT_GT(r.initial_residual, 1e3 * o.tolerance);
  EXPECT_LT(r.wall_angle_max_deg, 0.05);  // the corrections settle at 1e-4 of the first height
  EXPECT_LT(r.first_cell_max_error, 1e-3);
  EXPECT_GT(min_signed_area(r.grid), 0);  // clockwise i, outward j: positive areas
  for (std::size_t j = 0; j < g0.nj; ++j) {
    EXPECT_EQ(r.grid.at(0, j)[0], r.grid.at(g0.ni - 1, j)[0]);
    EXPECT_EQ(r.grid.at(0, j)[1], r.grid.at(g0.ni - 1, j)[1]);
  }
  for (std::size_t i = 0; i + 1 < g0.ni; ++i) {  // first line on the radial normals, 0.02 out
    const double* w = r.grid.at(i, 0);
    const double* f = r.grid.at(i, 1);
    EXPECT_NEAR(std::hypot(f[0], f[1]), 1.02, 2e-5);
    EXPECT_NEAR(w[0] * f[1] - w[1] * f[0], 0, 2e-5);
  }
  // Boundary points do not move.
  for (std::size_t i = 0; i < g0.ni; ++i)
    for (std::size_t j : {std::size_t(0), g0.nj - 1})
      for (int c = 0; c < 2; ++c) EXPECT_EQ(r.grid.at(i, j)[c], g0.at(i, j)[c]);
}

namespace {
// A C-grid around a teardrop with a cusp at (1, 0) and a wake along y = 0 to x = 4, marched by
// the hyperbolic solver: j = 0 runs from the lower wake end clockwise around the body and back.
Grid2 teardrop_c_grid(std::size_t nw, std::size_t ns) {
  Points curve(2 * (nw - 1) + ns, 2);
  std::size_t k = 0;
  for (std::size_t i = nw - 1; i > 0; --i, ++k) curve.at(k)[0] = 1 + 3 * std::pow(double(i) / double(nw - 1), 1.3);
  for (std::size_t i = 0; i < ns; ++i, ++k) {
    const double t = -2 * M_PI * double(i) / double(ns - 1);
    curve.at(k)[0] = std::cos(t);
    curve.at(k)[1] = 0.5 * std::sin(t) * (1 - std::cos(t));
  }
  for (std::size_t i = 1; i < nw; ++i, ++k) curve.at(k)[0] = 1 + 3 * std::pow(double(i) / double(nw - 1), 1.3);
  HyperbolicOptions h;
  for (double d = 0.01, s = 0; h.distances.size() < 16; d *= 1.15) h.distances.push_back(s += d);
  h.start = h.end = MarchEnd::ConstantX;
  return hyperbolic_2d(curve, h);
}
}  // namespace

TEST(Elliptic, CGridWakeCutPointsStayCoincident) {
  const std::size_t nw = 12;
  const Grid2 g0 = teardrop_c_grid(nw, 41);
  EllipticOptions o;
  o.wake_points = nw;
  o.first_cell = 0.01;
  o.smoothing_passes = 20;
  o.wall_mode = WallControl::Hold;
  const auto r = elliptic_2d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(min_signed_area(r.grid), 0);
  const std::size_t ni = g0.ni;
  double moved = 0;
  for (std::size_t i = 0; i < nw; ++i) {
    for (int c = 0; c < 2; ++c) EXPECT_EQ(r.grid.at(i, 0)[c], r.grid.at(ni - 1 - i, 0)[c]);
    moved = std::max(moved, std::hypot(r.grid.at(i, 0)[0] - g0.at(i, 0)[0], r.grid.at(i, 0)[1] - g0.at(i, 0)[1]));
  }
  EXPECT_GT(moved, 1e-6);  // the cut points are solved for, not held
  for (std::size_t i = nw; i + nw < ni; ++i) {  // on the body: first line normal, 0.01 out
    const double* w = r.grid.at(i, 0);
    const double* f = r.grid.at(i, 1);
    const double tx = r.grid.at(i + 1, 0)[0] - r.grid.at(i - 1, 0)[0], ty = r.grid.at(i + 1, 0)[1] - r.grid.at(i - 1, 0)[1];
    const double nx = f[0] - w[0], ny = f[1] - w[1];
    EXPECT_NEAR(std::hypot(nx, ny), 0.01, 1e-12);
    EXPECT_NEAR(tx * nx + ty * ny, 0, 1e-12);
  }
}

TEST(Elliptic, BadInput) {
  Grid2 g = annulus(21, 7, 0.1);
  EllipticOptions o;
  EXPECT_THROW(elliptic_2d(Grid2(2, 5, 2), o), InputError);
  Grid2 g3(5, 5, 3);
  EXPECT_THROW(elliptic_2d(g3, o), InputError);
  o.tolerance = 0;
  EXPECT_THROW(elliptic_2d(g, o), InputError);
  o = {};
  o.periodic_i = true;
  o.wake_points = 3;
  EXPECT_THROW(elliptic_2d(g, o), InputError);
  o = {};
  o.wake_points = 4;  // the ends of j = 0 of an annulus do not coincide beyond the first point
  EXPECT_THROW(elliptic_2d(g, o), InputError);
  Grid2 open = g;
  open.at(g.ni - 1, 3)[0] += 0.1;
  o = {};
  o.periodic_i = true;
  EXPECT_THROW(elliptic_2d(open, o), InputError);
  Grid2 folded = g;
  std::swap(folded.xyz[2 * (5 * g.nj + 3)], folded.xyz[2 * (6 * g.nj + 3)]);
  std::swap(folded.xyz[2 * (5 * g.nj + 3) + 1], folded.xyz[2 * (6 * g.nj + 3) + 1]);
  EXPECT_THROW(elliptic_2d(folded, o), InputError);
}

namespace {
// Largest deviation from 90 degrees (deg) and largest relative first-height error of the lines
// leaving j = 0 at wall points i0..i1, from the grid alone.
void wall_figures(const Grid2& g, std::size_t i0, std::size_t i1, double height, double& angle, double& error) {
  angle = error = 0;
  for (std::size_t i = i0; i <= i1; ++i) {
    const double* w = g.at(i, 0);
    const double* f = g.at(i, 1);
    const std::size_t e = i + 1 < g.ni ? i + 1 : 1, west = i > 0 ? i - 1 : g.ni - 2;
    const double tx = g.at(e, 0)[0] - g.at(west, 0)[0], ty = g.at(e, 0)[1] - g.at(west, 0)[1];
    const double dx = f[0] - w[0], dy = f[1] - w[1], tl = std::hypot(tx, ty);
    const double along = (tx * dx + ty * dy) / tl, off = std::abs(tx * dy - ty * dx) / tl;
    angle = std::max(angle, std::atan2(std::abs(along), off) * 180 / M_PI);
    error = std::max(error, std::abs(off / height - 1));
  }
}
}  // namespace

TEST(Elliptic, HilgenstockWhiteReachesTheWallTargetsOnACGrid) {
  const std::size_t nw = 12;
  const Grid2 g0 = teardrop_c_grid(nw, 41);
  EllipticOptions o;
  o.wake_points = nw;
  o.first_cell = 0.008;  // the initial grid has 0.01: the control must move the first line
  const auto r = elliptic_2d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(min_signed_area(r.grid), 0);
  double angle0, error0, angle, error;
  wall_figures(g0, nw, g0.ni - 1 - nw, o.first_cell, angle0, error0);
  wall_figures(r.grid, nw, g0.ni - 1 - nw, o.first_cell, angle, error);
  EXPECT_GT(error0, 0.2);
  EXPECT_LT(angle, 0.05);
  EXPECT_LT(error, 1e-3);
  EXPECT_NEAR(angle, r.wall_angle_max_deg, 1e-9);
  EXPECT_NEAR(error, r.first_cell_max_error, 1e-9);
  // Not a held line: the points beyond it moved under the decaying corrections too.
  EllipticOptions hold = o;
  hold.wall_mode = WallControl::Hold;
  const auto h = elliptic_2d(g0, hold);
  double differ = 0;
  for (std::size_t i = nw; i + nw < g0.ni; ++i)
    differ = std::max(differ, std::hypot(r.grid.at(i, 2)[0] - h.grid.at(i, 2)[0], r.grid.at(i, 2)[1] - h.grid.at(i, 2)[1]));
  EXPECT_GT(differ, 1e-5);
  for (std::size_t i = 0; i < nw; ++i)
    for (int c = 0; c < 2; ++c) EXPECT_EQ(r.grid.at(i, 0)[c], r.grid.at(g0.ni - 1 - i, 0)[c]);
}

namespace {
// A rectangle [0, 2] x [0, 1] with geometric point distributions on its sides (ratio 1.15 in x,
// 1.2 in y) and the tensor grid of them, its interior points perturbed.
Grid2 stretched_rectangle(std::size_t ni, std::size_t nj, double wobble, std::vector<double>& xs, std::vector<double>& ys) {
  auto geometric = [](std::size_t n, double ratio, double length) {
    std::vector<double> v(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) v[k] = v[k - 1] + std::pow(ratio, double(k));
    for (auto& a : v) a *= length / v.back();
    return v;
  };
  xs = geometric(ni, 1.15, 2.0);
  ys = geometric(nj, 1.2, 1.0);
  Grid2 g(ni, nj, 2);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) {
      const bool interior = i > 0 && j > 0 && i + 1 < ni && j + 1 < nj;
      const double d = interior ? wobble * std::sin(7.0 * double(i)) * std::cos(5.0 * double(j)) : 0;
      g.at(i, j)[0] = xs[i] + d * (xs[std::min(i + 1, ni - 1)] - xs[i]);
      g.at(i, j)[1] = ys[j] + d * (ys[std::min(j + 1, nj - 1)] - ys[j]);
    }
  return g;
}
}  // namespace

TEST(Elliptic, ThomasMiddlecoffKeepsTheBoundaryDistributions) {
  // The tensor grid of the side distributions solves the equations with Thomas-Middlecoff control
  // exactly, so it is recovered from a perturbed start; plain Winslow pulls the lines toward even
  // spacing instead, and the initial-grid control keeps much of the perturbation.
  std::vector<double> xs, ys;
  const Grid2 g0 = stretched_rectangle(25, 17, 0.3, xs, ys);
  auto deviation = [&](const Grid2& g) {
    double worst = 0;
    for (std::size_t i = 0; i < g.ni; ++i)
      for (std::size_t j = 0; j < g.nj; ++j)
        worst = std::max(worst, std::hypot(g.at(i, j)[0] - xs[i], g.at(i, j)[1] - ys[j]));
    return worst;
  };
  EllipticOptions o;
  o.wall_control = false;
  o.smoothing_passes = 0;
  o.interior_source = InteriorControl::ThomasMiddlecoff;
  const auto tm = elliptic_2d(g0, o);
  EXPECT_TRUE(tm.converged);
  EXPECT_LT(deviation(tm.grid), 1e-7);
  o.interior_control = false;
  const auto plain = elliptic_2d(g0, o);
  EXPECT_TRUE(plain.converged);
  EXPECT_GT(deviation(plain.grid), 1e-3);
  EXPECT_GT(deviation(g0), 1e-3);
}

namespace {
// A channel widening from height 1 at x = 0 to 2 at x = 2 over a flat bottom: TFI-like straight
// lines, so j-lines meet the vertical outflow x = 2 at up to 27 degrees off normal.
Grid2 diverging_channel(std::size_t ni, std::size_t nj) {
  Grid2 g(ni, nj, 2);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) {
      const double x = 2.0 * double(i) / double(ni - 1), s = double(j) / double(nj - 1);
      g.at(i, j)[0] = x;
      g.at(i, j)[1] = s * (1 + 0.5 * x);
    }
  return g;
}
// Largest deviation from 90 degrees (deg) where the j-lines meet the side i = ni-1.
double outflow_angle(const Grid2& g) {
  double worst = 0;
  const std::size_t i = g.ni - 1;
  for (std::size_t j = 1; j + 1 < g.nj; ++j) {
    const double tx = g.at(i, j + 1)[0] - g.at(i, j - 1)[0], ty = g.at(i, j + 1)[1] - g.at(i, j - 1)[1];
    const double dx = g.at(i, j)[0] - g.at(i - 1, j)[0], dy = g.at(i, j)[1] - g.at(i - 1, j)[1];
    worst = std::max(worst, 90 - std::acos(std::abs(tx * dx + ty * dy) / std::hypot(tx, ty) / std::hypot(dx, dy)) * 180 / M_PI);
  }
  return worst;
}
}  // namespace

TEST(Elliptic, SlidingPointsStayOnTheirSideAndMeetItOrthogonally) {
  const Grid2 g0 = diverging_channel(31, 16);
  EllipticOptions o;
  o.wall_control = false;
  o.interior_control = false;
  const auto fixed = elliptic_2d(g0, o);
  o.sliding = {Side::IMax};
  const auto slid = elliptic_2d(g0, o);
  EXPECT_TRUE(fixed.converged);
  EXPECT_TRUE(slid.converged);
  EXPECT_GT(min_signed_area(slid.grid), 0);
  const std::size_t i = g0.ni - 1;
  for (std::size_t j = 0; j < g0.nj; ++j) {
    EXPECT_NEAR(slid.grid.at(i, j)[0], 2.0, 1e-12);  // on the line x = 2, between its corners
    EXPECT_GE(slid.grid.at(i, j)[1], 0.0);
    EXPECT_LE(slid.grid.at(i, j)[1], 2.0);
    if (j > 0) EXPECT_GT(slid.grid.at(i, j)[1], slid.grid.at(i, j - 1)[1]);
  }
  EXPECT_EQ(slid.grid.at(i, 0)[1], 0.0);  // corners stay
  EXPECT_EQ(slid.grid.at(i, g0.nj - 1)[1], 2.0);
  EXPECT_GT(outflow_angle(fixed.grid), 5);
  EXPECT_LT(outflow_angle(slid.grid), 0.1);
}

TEST(Elliptic, BadOptionsOfTheNewControls) {
  Grid2 g = annulus(21, 7, 0.1);
  EllipticOptions o;
  o.periodic_i = true;
  o.sliding = {Side::IMin};
  EXPECT_THROW(elliptic_2d(g, o), InputError);  // the branch cut
  o.sliding = {Side::JMin};
  EXPECT_THROW(elliptic_2d(g, o), InputError);  // under wall control
  o.sliding = {Side::JMax, Side::JMax};
  EXPECT_THROW(elliptic_2d(g, o), InputError);
  o.sliding = {};
  o.wall_decay = -1;
  EXPECT_THROW(elliptic_2d(g, o), InputError);
  o.wall_decay = 0.4;
  o.smoothing_passes_q = -2;
  EXPECT_THROW(elliptic_2d(g, o), InputError);
}

TEST(Elliptic, MultigridGivesTheDirectSolversGrid) {
  const Grid2 g0 = annulus(129, 49, 0.15);
  EllipticOptions o;
  o.periodic_i = true;
  o.wall_control = false;
  o.interior_control = false;
  o.linear_solver = LinearSolver::Direct;
  const auto direct = elliptic_2d(g0, o);
  o.linear_solver = LinearSolver::Multigrid;
  const auto mg = elliptic_2d(g0, o);
  EXPECT_TRUE(direct.converged);
  EXPECT_TRUE(mg.converged);
  EXPECT_TRUE(mg.multigrid);
  EXPECT_FALSE(direct.multigrid);
  EXPECT_GT(mg.krylov_iterations, 0);
  double worst = 0;
  for (std::size_t q = 0; q < g0.ni * g0.nj; ++q)
    worst = std::max(worst, std::hypot(mg.grid.xyz[2 * q] - direct.grid.xyz[2 * q], mg.grid.xyz[2 * q + 1] - direct.grid.xyz[2 * q + 1]));
  EXPECT_LT(worst, 1e-7);  // the spacing is ~0.05 here, the tolerance 1e-8 of it
}

TEST(Elliptic, ThomasMiddlecoffKeepsASymmetricWakeCutOnItsLine) {
  // The teardrop C-grid is symmetric about y = 0, its wake cut on that line: Q at the cut points
  // from the distribution across the cut (zero here) keeps them there; the outflow lines' value
  // next to their corner (about -0.14) pushed them 0.037 off it, several first-cell heights.
  const std::size_t nw = 12;
  const Grid2 g0 = teardrop_c_grid(nw, 41);
  EllipticOptions o;
  o.wake_points = nw;
  o.interior_source = InteriorControl::ThomasMiddlecoff;
  for (bool wall : {false, true}) {
    o.wall_control = wall;
    const auto r = elliptic_2d(g0, o);
    EXPECT_TRUE(r.converged);
    EXPECT_GT(min_signed_area(r.grid), 0);
    for (std::size_t i = 0; i < nw; ++i) EXPECT_NEAR(r.grid.at(i, 0)[1], 0, 1e-7);
  }
}

TEST(Elliptic, HeldBranchCutKeepsItsLineAndLeavesItsWallPointUncontrolled) {
  // A Dirichlet cut under wall control: the cut line cannot move, so its wall point is not
  // asked to meet the targets, and the rest of the wall still does.
  const Grid2 g0 = annulus(65, 21, 0.15);
  EllipticOptions o;
  o.periodic_i = true;
  o.periodic_cut = false;
  o.first_cell = 0.01;  // the initial grid's is 0.0075
  const auto r = elliptic_2d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.wall_angle_max_deg, 0.5);
  EXPECT_LT(r.first_cell_max_error, 0.01);
  for (std::size_t j = 0; j < g0.nj; ++j)
    for (int c = 0; c < 2; ++c) {
      EXPECT_EQ(r.grid.xyz[2 * j + c], g0.xyz[2 * j + c]);
      EXPECT_EQ(r.grid.xyz[2 * ((g0.ni - 1) * g0.nj + j) + c], g0.xyz[2 * j + c]);
    }
}

namespace {
// A channel over [0, 3] x [0, 1] with a bump of height 0.2 on x in [1, 2] in its floor; vertical
// grid lines clustered to the floor (not orthogonal to the bump). The bump is points 20..40.
Grid2 bumped_channel(std::size_t ni, std::size_t nj) {
  Grid2 g(ni, nj, 2);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) {
      const double x = 3.0 * double(i) / double(ni - 1), s = double(j) / double(nj - 1);
      const double floor = x > 1 && x < 2 ? 0.2 * std::pow(std::sin(M_PI * (x - 1)), 2) : 0.0;
      g.at(i, j)[0] = x;
      g.at(i, j)[1] = floor + (1 - floor) * s * s;
    }
  return g;
}
}  // namespace

TEST(Elliptic, WallRangeControlsOnlyItsPartOfTheFloor) {
  const Grid2 g0 = bumped_channel(61, 21);
  EllipticOptions o;
  o.first_cell = 2e-3;
  o.wall_range = {20, 40};
  const auto r = elliptic_2d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(min_signed_area(r.grid), 0);
  EXPECT_LT(r.wall_angle_max_deg, 0.5);
  EXPECT_LT(r.first_cell_max_error, 0.01);
  for (std::size_t i = 0; i < g0.ni; ++i) {  // the floor stays, bump and flat parts
    EXPECT_EQ(r.grid.at(i, 0)[0], g0.at(i, 0)[0]);
    EXPECT_EQ(r.grid.at(i, 0)[1], g0.at(i, 0)[1]);
  }
  // On the flanks of the bump the first line is on the wall normal with the requested height.
  for (std::size_t i : {24u, 30u, 36u}) {
    const double* w = r.grid.at(i, 0);
    const double* a = r.grid.at(i - 1, 0);
    const double* b = r.grid.at(i + 1, 0);
    const double* f = r.grid.at(i, 1);
    const double tx = b[0] - a[0], ty = b[1] - a[1], tl = std::hypot(tx, ty);
    const double dx = f[0] - w[0], dy = f[1] - w[1];
    EXPECT_NEAR((tx * dx + ty * dy) / tl, 0.0, 2e-3 * 0.01);
    EXPECT_NEAR((tx * dy - ty * dx) / tl, 2e-3, 2e-3 * 0.01);
  }
  // Without the range the flat floor would be under wall control too: its first line then moves.
  EllipticOptions whole = o;
  whole.wall_range = {0, 0};
  const auto all = elliptic_2d(g0, whole);
  EXPECT_GT(std::abs(all.grid.at(5, 1)[1] - g0.at(5, 1)[1]), 1e-4);
  EXPECT_LT(std::abs(r.grid.at(5, 1)[1] - g0.at(5, 1)[1]), std::abs(all.grid.at(5, 1)[1] - g0.at(5, 1)[1]));
}

TEST(Elliptic, BadWallRange) {
  const Grid2 g = bumped_channel(21, 7);
  EllipticOptions o;
  o.wall_range = {10, 5};
  EXPECT_THROW(elliptic_2d(g, o), InputError);
  o.wall_range = {10, 11};  // its ends are corners: nothing between them
  EXPECT_THROW(elliptic_2d(g, o), InputError);
  o.wall_range = {3, 21};
  EXPECT_THROW(elliptic_2d(g, o), InputError);
  o.wall_range = {3, 10};
  o.wake_points = 3;
  EXPECT_THROW(elliptic_2d(g, o), InputError);  // a C-grid's wall is set by its wake cut
}
