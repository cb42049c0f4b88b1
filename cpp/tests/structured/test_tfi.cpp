#include <gtest/gtest.h>

#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/structured/tfi.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
// Sides of the annular sector r in [1, 2], theta in [0, pi/2], counter-clockwise: the inner
// arc from (0, 1) to (1, 0), out along the x axis, the outer arc back to (0, 2), down the y axis.
void annulus_sides(std::size_t ni, std::size_t nj, Points& b, Points& r, Points& t, Points& l) {
  b = Points(ni, 2); t = Points(ni, 2); r = Points(nj, 2); l = Points(nj, 2);
  for (std::size_t i = 0; i < ni; ++i) {
    const double u = double(i) / double(ni - 1);
    b.at(i)[0] = std::cos(0.5 * M_PI * (1 - u)); b.at(i)[1] = std::sin(0.5 * M_PI * (1 - u));
    t.at(i)[0] = 2 * std::cos(0.5 * M_PI * u); t.at(i)[1] = 2 * std::sin(0.5 * M_PI * u);
  }
  for (std::size_t j = 0; j < nj; ++j) {
    const double v = double(j) / double(nj - 1);
    r.at(j)[0] = 1 + v; r.at(j)[1] = 0;
    l.at(j)[0] = 0; l.at(j)[1] = 2 - v;
  }
}
}  // namespace

TEST(Tfi2d, ReproducesBoundariesAndOrdersAgree) {
  Points b, r, t, l;
  annulus_sides(17, 9, b, r, t, l);
  Tfi2dOptions opt;
  const auto g = tfi_2d(b, r, t, l, opt);
  ASSERT_EQ(g.ni, 17u);
  ASSERT_EQ(g.nj, 9u);
  for (std::size_t i = 0; i < g.ni; ++i) {
    EXPECT_DOUBLE_EQ(g.at(i, 0)[0], b.at(i)[0]);
    EXPECT_DOUBLE_EQ(g.at(i, 8)[1], t.at(16 - i)[1]);
  }
  for (auto order : {TfiOrder::XiFirst, TfiOrder::EtaFirst}) {
    opt.order = order;
    const auto h = tfi_2d(b, r, t, l, opt);
    for (std::size_t q = 0; q < g.xyz.size(); ++q) EXPECT_NEAR(h.xyz[q], g.xyz[q], 1e-13);
  }
}

TEST(Tfi2d, HermiteLeavesTheWallOrthogonallyAtTheRequestedHeight) {
  Points b, r, t, l;
  annulus_sides(21, 11, b, r, t, l);
  Tfi2dOptions opt;
  opt.orthogonal_spacing = {0.01, 0, 0, 0};
  const auto g = tfi_2d(b, r, t, l, opt);
  for (std::size_t i = 1; i + 1 < g.ni; ++i) {
    const double* p0 = g.at(i, 0);
    const double* p1 = g.at(i, 1);
    const double dx = p1[0] - p0[0], dy = p1[1] - p0[1];
    EXPECT_NEAR(std::hypot(dx, dy), 0.01, 1e-12);
    // Radial direction = normal of the inner circle.
    EXPECT_NEAR(dx * p0[1] - dy * p0[0], 0.0, 1e-12);
  }
}

TEST(Tfi2d, BadInputsAreNamed) {
  Points b, r, t, l;
  annulus_sides(5, 4, b, r, t, l);
  Points moved = r;
  moved.at(0)[0] += 0.1;
  try {
    tfi_2d(b, moved, t, l);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bottom-right"), std::string::npos) << e.what();
  }
  Points short_top(4, 2);
  EXPECT_THROW(tfi_2d(b, r, short_top, l), InputError);
  // Clockwise: swap the roles.
  auto rev = [](const Points& p) {
    Points q(p.count, p.dim);
    for (std::size_t i = 0; i < p.count; ++i) std::copy(p.at(p.count - 1 - i), p.at(p.count - 1 - i) + 2, q.at(i));
    return q;
  };
  EXPECT_THROW(tfi_2d(rev(l), rev(t), rev(r), rev(b)), InputError);
}

TEST(Tfi3d, ReproducesALinearMapExactly) {
  // TFI reproduces any trilinear map; take a sheared box.
  const std::size_t ni = 6, nj = 5, nk = 4;
  auto map = [](double u, double v, double w, double* out) {
    out[0] = 2 * u + 0.3 * v;
    out[1] = v + 0.2 * w;
    out[2] = 1.5 * w + 0.1 * u;
  };
  BlockFaces f{Grid2(nj, nk, 3), Grid2(nj, nk, 3), Grid2(ni, nk, 3), Grid2(ni, nk, 3), Grid2(ni, nj, 3), Grid2(ni, nj, 3)};
  auto U = [&](std::size_t i) { return double(i) / (ni - 1); };
  auto V = [&](std::size_t j) { return double(j) / (nj - 1); };
  auto W = [&](std::size_t k) { return double(k) / (nk - 1); };
  for (std::size_t j = 0; j < nj; ++j)
    for (std::size_t k = 0; k < nk; ++k) { map(0, V(j), W(k), f.imin.at(j, k)); map(1, V(j), W(k), f.imax.at(j, k)); }
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t k = 0; k < nk; ++k) { map(U(i), 0, W(k), f.jmin.at(i, k)); map(U(i), 1, W(k), f.jmax.at(i, k)); }
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) { map(U(i), V(j), 0, f.kmin.at(i, j)); map(U(i), V(j), 1, f.kmax.at(i, j)); }
  const auto g = tfi_3d(f);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j)
      for (std::size_t k = 0; k < nk; ++k) {
        double expect[3];
        map(U(i), V(j), W(k), expect);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(g.at(i, j, k)[c], expect[c], 1e-12);
      }
  // Hermite on the jmin face: first line at the requested height along the face normal (+y).
  Tfi3dOptions opt;
  opt.orthogonal_spacing = {0, 0, 0.05, 0, 0, 0};
  BlockFaces straight = f;
  const auto h = tfi_3d(straight, opt);
  for (std::size_t i = 1; i + 1 < ni; ++i)
    for (std::size_t k = 1; k + 1 < nk; ++k) {
      const double* p0 = h.at(i, 0, k);
      const double* p1 = h.at(i, 1, k);
      double d[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
      EXPECT_NEAR(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), 0.05, 1e-12);
      // The jmin face spans (2, 0, 0.1) and (0, 0.2, 1.5): d is parallel to their cross product.
      const double n[3] = {0 * 1.5 - 0.1 * 0.2, 0.1 * 0 - 2 * 1.5, 2 * 0.2 - 0};
      const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      const double cosang = std::abs(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / (0.05 * nn);
      EXPECT_NEAR(cosang, 1.0, 1e-10);
    }
  f.kmax.at(2, 2)[0] += 1.0;  // interior of a face may move; an edge may not
  EXPECT_NO_THROW(tfi_3d(f));
  f.kmax.at(0, 2)[0] += 1.0;
  EXPECT_THROW(tfi_3d(f), InputError);
}

TEST(Tfi3d, ProgressReportsAndCancels) {
  const std::size_t n = 30;
  BlockFaces f{Grid2(n, n, 3), Grid2(n, n, 3), Grid2(n, n, 3), Grid2(n, n, 3), Grid2(n, n, 3), Grid2(n, n, 3)};
  auto fill = [&](Grid2& g, int fixed_axis, double value) {
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        double p[3];
        const double u = double(a) / (n - 1), v = double(b) / (n - 1);
        const int other[2] = {fixed_axis == 0 ? 1 : 0, fixed_axis == 2 ? 1 : 2};
        p[fixed_axis] = value;
        p[other[0]] = u;
        p[other[1]] = v;
        std::copy(p, p + 3, g.at(a, b));
      }
  };
  fill(f.imin, 0, 0); fill(f.imax, 0, 1); fill(f.jmin, 1, 0); fill(f.jmax, 1, 1); fill(f.kmin, 2, 0); fill(f.kmax, 2, 1);
  Tfi3dOptions opt;
  double last = -1;
  int calls = 0;
  opt.progress = [&](double fraction, const std::string&) { last = fraction; ++calls; return true; };
  tfi_3d(f, opt);
  EXPECT_EQ(last, 1.0);
  EXPECT_GE(calls, 1);  // reports come from the calling thread only, however few items it ran
  opt.progress = [&](double fraction, const std::string&) { return fraction < 0.3; };
  EXPECT_THROW(tfi_3d(f, opt), Cancelled);
}
