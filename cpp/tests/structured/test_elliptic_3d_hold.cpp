#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic_3d.hpp"
#include "support/elliptic_3d_cases.hpp"

using namespace meshloom;
using namespace meshloom::structured;
using namespace meshloom::test;

namespace {
// The largest displacement between two grids over the points with index along `axis` >= from.
double moved_beyond(const Grid3& a, const Grid3& b, std::size_t axis, std::size_t from) {
  double worst = 0;
  for (std::size_t i = 0; i < a.ni; ++i)
    for (std::size_t j = 0; j < a.nj; ++j)
      for (std::size_t k = 0; k < a.nk; ++k) {
        const std::size_t c[3] = {i, j, k};
        if (c[axis] >= from) worst = std::max(worst, norm(minus(point(a, i, j, k), point(b, i, j, k))));
      }
  return worst;
}
// The largest angle (degrees) of the first edges off the k = 0 face's central-difference normal,
// at the face's points off its edges.
double kmin_wall_angle_deg(const Grid3& g) {
  double worst = 0;
  for (std::size_t i = 1; i + 1 < g.ni; ++i)
    for (std::size_t j = 1; j + 1 < g.nj; ++j) {
      const Vec3 nrm = cross(minus(point(g, i + 1, j, 0), point(g, i - 1, j, 0)),
                             minus(point(g, i, j + 1, 0), point(g, i, j - 1, 0)));
      const Vec3 e = minus(point(g, i, j, 1), point(g, i, j, 0));
      worst = std::max(worst, std::acos(std::abs(dot(nrm, e)) / (norm(nrm) * norm(e))) * 180 / M_PI);
    }
  return worst;
}
Elliptic3dOptions hold(std::vector<BlockFace> walls, int layers = 1) {
  Elliptic3dOptions o;
  o.walls = std::move(walls);
  o.wall_mode = Elliptic3dWallMode::Hold;
  o.hold_layers = layers;
  o.max_iterations = 300;
  return o;
}
}  // namespace

TEST(Elliptic3dHold, TheFirstLayerOffTheWallStaysBitIdenticalAndTheRestIsSolved) {
  const Grid3 g0 = twisted_shell(17, 17);
  const double lean = kmin_wall_angle_deg(g0);
  ASSERT_GT(lean, 30);  // far off the normal: wall control would move these points
  const auto r = elliptic_3d(g0, hold({BlockFace::KMin}));
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.residual, 1e-8);
  EXPECT_TRUE(same_slab(r.grid, g0, 2, 0, 1));
  EXPECT_GT(moved_beyond(r.grid, g0, 2, 2), 1e-4);  // the field beyond is solved, not copied
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
  EXPECT_EQ(r.held_points, 15 * 15);
  EXPECT_EQ(r.wall_points, 15 * 15);
  // The result reports the held first cells: the initial grid's lean, its heights exactly.
  EXPECT_NEAR(r.wall_angle_max_deg, lean, 1e-9);
  EXPECT_EQ(r.first_cell_max_error, 0.0);
  // Wall control on the same wall moves the first layer (so the hold is what keeps it).
  Elliptic3dOptions hw;
  hw.walls = {BlockFace::KMin};
  hw.max_iterations = 300;
  const auto w = elliptic_3d(g0, hw);
  EXPECT_FALSE(same_slab(w.grid, g0, 2, 1, 1));
  EXPECT_LT(w.wall_angle_max_deg, 0.5);
}

TEST(Elliptic3dHold, HeldLayersOfThePeriodicAnnulusStayAndTheFieldBeyondKinksLess) {
  const Grid3 g0 = sheared_annulus(33, 17, 9);
  for (int layers : {1, 3}) {
    const auto r = elliptic_3d(g0, [&] {
      auto o = hold({BlockFace::JMin}, layers);
      o.periodic = {true, false, false};
      return o;
    }());
    const std::size_t h = std::size_t(layers);
    EXPECT_TRUE(r.converged) << layers;
    EXPECT_LT(r.residual, 1e-8);
    EXPECT_TRUE(same_slab(r.grid, g0, 1, 0, h)) << layers;
    EXPECT_GT(min_corner_jacobian(r.grid), 0);
    EXPECT_EQ(r.held_points, int(32 * 7 * h));  // all around i, off the end faces
    EXPECT_EQ(r.first_cell_max_error, 0.0);
    // The solved points' grid lines turn less than the initial grid's at the same points.
    const double before = max_turn_deg(g0, true, 1, h + 1), after = max_turn_deg(r.grid, true, 1, h + 1);
    EXPECT_LT(after, 0.9 * before) << layers << ": " << before << " -> " << after;
  }
}

TEST(Elliptic3dHold, TwoHeldWallsMeetingAtAnEdgeKeepBothSlabs) {
  const Grid3 g0 = twisted_shell(17, 17);
  const auto r = elliptic_3d(g0, hold({BlockFace::KMin, BlockFace::IMin}));
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(same_slab(r.grid, g0, 2, 0, 1));
  EXPECT_TRUE(same_slab(r.grid, g0, 0, 0, 1));
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
  EXPECT_EQ(r.held_points, 2 * 15 * 15 - 15);  // the line both slabs share counted once
  EXPECT_EQ(r.wall_points, 2 * 15 * 15);       // every line measured, the shared edge's too
  EXPECT_EQ(r.first_cell_max_error, 0.0);
  // Opposite held walls with exactly one free layer between them.
  const Grid3 thin = twisted_shell(9, 9);
  const auto o = elliptic_3d(thin, hold({BlockFace::KMin, BlockFace::KMax}, 3));
  EXPECT_TRUE(o.converged);
  EXPECT_TRUE(same_slab(o.grid, thin, 2, 0, 3));
  EXPECT_TRUE(same_slab(o.grid, thin, 2, 5, 8));
  EXPECT_GT(moved_beyond(o.grid, thin, 2, 4), 0);
  EXPECT_EQ(o.held_points, 6 * 7 * 7);
}

TEST(Elliptic3dHold, TheShellsOuterWallHeldConvergesWhereWallControlFolds) {
  // Squaring the lines to r = 3 next to the fixed, twisted side edges folds the corner cells;
  // held, the outer wall keeps its initial first cells and the field between converges.
  const Grid3 g0 = twisted_shell(17, 17);
  Elliptic3dOptions hw;
  hw.walls = {BlockFace::KMax};
  hw.max_iterations = 300;
  EXPECT_THROW(elliptic_3d(g0, hw), MeshingError);
  const auto r = elliptic_3d(g0, hold({BlockFace::KMax}));
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(same_slab(r.grid, g0, 2, 15, 16));
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
}

TEST(Elliptic3dHold, SlidingFacesAndEdgesDoNotMoveTheHeldSlab) {
  const Grid3 g0 = twisted_shell(17, 17);
  auto o = hold({BlockFace::KMin});
  o.sliding = {BlockFace::IMin, BlockFace::IMax, BlockFace::JMin, BlockFace::JMax};
  o.sliding_edges = true;
  o.sliding_margin = 0.3;
  const auto r = elliptic_3d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
  EXPECT_TRUE(same_slab(r.grid, g0, 2, 0, 1));  // the sides' points there included
  EXPECT_EQ(r.sliding_points, 4 * 15 * 14);     // off the held layer
  double side_moved = 0;
  for (std::size_t j = 1; j < 16; ++j)
    for (std::size_t k = 2; k < 16; ++k)
      side_moved = std::max(side_moved, norm(minus(point(r.grid, 0, j, k), point(g0, 0, j, k))));
  EXPECT_GT(side_moved, 1e-3);
}

TEST(Elliptic3dHold, TheHeldSlabIsAFixedEdgeOfASlidingFaceForTheMargin) {
  // x = 0 slides; the foot from its row next to the y = 1 edge lies past it. With y = 1 + s x held
  // two layers deep, the rows j = 6, 7 stay and j <= 5 keep 0.3 of their index distance from j = 6.
  const std::size_t n = 9, top = 6;
  const Grid3 g0 = slanted_box(n, 1.3);
  auto o = hold({BlockFace::JMax}, 2);
  o.sliding = {BlockFace::IMin};
  o.sliding_margin = 0.3;
  const auto r = elliptic_3d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(same_slab(r.grid, g0, 1, top, n - 1));
  double kept = 1;
  for (std::size_t j = 1; j < top; ++j)
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double u = point(r.grid, 0, j, k)[1] * double(n - 1);
      kept = std::min(kept, (double(top) - u) / double(top - j));
    }
  EXPECT_GE(kept, 0.3 - 1e-12);
  EXPECT_LT(kept, 0.3 + 1e-9);  // the clamp acts: some point is stopped by it
}

TEST(Elliptic3dHold, RejectsBadHoldOptions) {
  const Grid3 g0 = twisted_shell(9, 9);
  Elliptic3dOptions o = hold({BlockFace::KMin});
  o.wall_mode = static_cast<Elliptic3dWallMode>(7);
  EXPECT_THROW(elliptic_3d(g0, o), InputError);
  o = hold({BlockFace::KMin}, 0);
  EXPECT_THROW(elliptic_3d(g0, o), InputError);
  o = hold({BlockFace::KMin}, 7);  // 7 interior layers in k: none left free
  EXPECT_THROW(elliptic_3d(g0, o), InputError);
  EXPECT_NO_THROW(elliptic_3d(g0, hold({BlockFace::KMin}, 6)));
  o = hold({BlockFace::KMin, BlockFace::KMax}, 4);
  EXPECT_THROW(elliptic_3d(g0, o), InputError);
  o = hold({BlockFace::KMin});
  o.first_cell = 0.01;  // a held first cell cannot be given another height
  EXPECT_THROW(elliptic_3d(g0, o), InputError);
  o = hold({});
  EXPECT_THROW(elliptic_3d(g0, o), InputError);
  Elliptic3dOptions hw;  // layers to hold without holding
  hw.walls = {BlockFace::KMin};
  hw.hold_layers = 2;
  EXPECT_THROW(elliptic_3d(g0, hw), InputError);
}
