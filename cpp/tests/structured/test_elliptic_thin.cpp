#include <gtest/gtest.h>

#include <algorithm>

#include "meshloom/airfoil/section.hpp"
#include "meshloom/structured/elliptic.hpp"
#include "meshloom/structured/hyperbolic.hpp"
#include "meshloom/structured/stretching.hpp"

using namespace meshloom::airfoil;
using namespace meshloom::structured;

namespace {
// The elliptic O-grid of airfoil_grid(naca(code), "O", ni, nj, first_cell, 15, method="elliptic"):
// the hyperbolic O-grid around the redistributed section (clockwise, the sharp TE point once),
// solved with the branch cut from the trailing edge held.
EllipticResult thin_o_grid(const std::string& code, std::size_t ni, std::size_t nj, double first_cell) {
  const Airfoil foil = redistribute(naca(code, 201), ni, 0.4 / double(ni), 0.8 / double(ni));
  Points loop(ni - 1, 2);
  for (std::size_t k = 0; k + 1 < ni; ++k)
    std::copy_n(foil.points.at(foil.points.count - 1 - k), 2, loop.at(k));
  HyperbolicOptions h;
  h.periodic = true;
  const auto positions = geometric(nj, first_cell, 15.0);
  for (std::size_t l = 1; l < nj; ++l) h.distances.push_back(positions[l] * 15.0);
  EllipticOptions o;
  o.periodic_i = true;
  o.periodic_cut = false;
  o.first_cell = first_cell;
  return elliptic_2d(hyperbolic_2d(loop, h), o);
}
double min_signed_area(const Grid2& g) {
  double worst = 1e300;
  for (std::size_t i = 0; i + 1 < g.ni; ++i)
    for (std::size_t j = 0; j + 1 < g.nj; ++j) {
      const double *a = g.at(i, j), *b = g.at(i + 1, j), *c = g.at(i + 1, j + 1), *d = g.at(i, j + 1);
      worst = std::min(worst, (c[0] - a[0]) * (d[1] - b[1]) - (c[1] - a[1]) * (d[0] - b[0]));
    }
  return worst;
}
}  // namespace

TEST(EllipticThin, Naca0006OGridMeetsTheWallTargetsUnfolded) {
  // NACA 0006's nose (radius 0.004 chord) folded its leading-edge cell at iteration 41 under full
  // Hilgenstock-White steps; the reversing steps are now limited.
  const auto r = thin_o_grid("0006", 350, 100, 1.04e-5);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.residual, 1e-8);
  EXPECT_LT(r.wall_angle_max_deg, 0.5);
  EXPECT_LT(r.first_cell_max_error, 0.01);
  EXPECT_GT(min_signed_area(r.grid), 0);  // clockwise i, outward j
}
