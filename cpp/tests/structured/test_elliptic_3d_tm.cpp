#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic_3d.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
// The tensor-product grid of three stretched 1-D distributions (a box), its interior moved by a
// smooth bump that vanishes on the boundary when `wobble` > 0.
Grid3 stretched_box(std::size_t ni, std::size_t nj, std::size_t nk, double wobble) {
  Grid3 g(ni, nj, nk);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j)
      for (std::size_t k = 0; k < nk; ++k) {
        const double u = double(i) / double(ni - 1), v = double(j) / double(nj - 1), w = double(k) / double(nk - 1);
        const double bump = wobble * std::sin(M_PI * u) * std::sin(M_PI * v) * std::sin(M_PI * w);
        double* p = g.at(i, j, k);
        p[0] = 2 * std::expm1(2 * u) / std::expm1(2) + bump * std::sin(3 * v);
        p[1] = std::sinh(2 * v) / std::sinh(2) + bump * std::cos(2 * w);
        p[2] = w * w + 0.5 * w + bump;
      }
  return g;
}
Elliptic3dOptions thomas_middlecoff() {
  Elliptic3dOptions o;
  o.interior_source = InteriorControl::ThomasMiddlecoff;
  o.smoothing_passes = 0;
  return o;
}
}  // namespace

TEST(Elliptic3dThomasMiddlecoff, RecoversTheTensorGridOfTheBoundaryDistributions) {
  // The boundary faces carry the 1-D distributions; whatever the interior starts as, the control
  // from the faces makes the tensor grid of those distributions the solution.
  const Grid3 exact = stretched_box(13, 11, 9, 0), start = stretched_box(13, 11, 9, 0.08);
  const auto r = elliptic_3d(start, thomas_middlecoff());
  EXPECT_TRUE(r.converged);
  double err = 0, moved = 0;
  for (std::size_t q = 0; q < exact.xyz.size(); ++q) {
    err = std::max(err, std::abs(r.grid.xyz[q] - exact.xyz[q]));
    moved = std::max(moved, std::abs(start.xyz[q] - exact.xyz[q]));
  }
  EXPECT_GT(moved, 1e-2);
  EXPECT_LT(err, 1e-7);
  // The initial grid's own control keeps the bump instead.
  const auto kept = elliptic_3d(start, Elliptic3dOptions{});
  double off = 0;
  for (std::size_t q = 0; q < exact.xyz.size(); ++q) off = std::max(off, std::abs(kept.grid.xyz[q] - exact.xyz[q]));
  EXPECT_GT(off, 1e-3);
}

TEST(Elliptic3dThomasMiddlecoff, ALineOfCoincidentPointsIsAnInputError) {
  Grid3 g = stretched_box(7, 7, 7, 0);
  // Collapse the boundary line i = 0, j = 0 along k onto one point: no distribution to take.
  for (std::size_t k = 0; k < 7; ++k)
    for (int x = 0; x < 3; ++x) g.at(0, 0, k)[x] = g.at(0, 0, 0)[x];
  try {
    elliptic_3d(g, thomas_middlecoff());
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Thomas-Middlecoff"), std::string::npos) << e.what();
  }
}
