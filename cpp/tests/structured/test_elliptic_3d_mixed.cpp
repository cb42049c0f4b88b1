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
constexpr auto kHold = Elliptic3dWallMode::Hold;
constexpr auto kControl = Elliptic3dWallMode::HilgenstockWhite;


// The first cells off a k face of a grid periodic in i, at the face's points with j in [j_lo, j_hi]:
// the largest angle (degrees) of the first edge off the face's central-difference normal and the
// largest |height along it / target - 1| (target 0: each point's height in `reference`).
struct FirstCells {
  double angle_deg = 0, height_error = 0;
};
FirstCells k_face_first_cells(const Grid3& g, bool kmax, std::size_t j_lo, std::size_t j_hi, double target,
                              const Grid3& reference) {
  const std::size_t kw = kmax ? g.nk - 1 : 0, kf = kmax ? g.nk - 2 : 1, period = g.ni - 1;
  FirstCells out;
  auto height = [&](const Grid3& h, std::size_t i, std::size_t j, double& angle) {
    const Vec3 nrm = cross(minus(point(h, (i + 1) % period, j, kw), point(h, (i + period - 1) % period, j, kw)),
                           minus(point(h, i, j + 1, kw), point(h, i, j - 1, kw)));
    const Vec3 e = minus(point(h, i, j, kf), point(h, i, j, kw));
    const double along = std::abs(dot(nrm, e)) / norm(nrm);
    angle = std::acos(std::min(1.0, along / norm(e))) * 180 / M_PI;
    return along;
  };
  for (std::size_t i = 0; i < period; ++i)
    for (std::size_t j = j_lo; j <= j_hi; ++j) {
      double angle = 0, unused = 0;
      const double h = height(g, i, j, angle);
      const double want = target > 0 ? target : height(reference, i, j, unused);
      out.angle_deg = std::max(out.angle_deg, angle);
      out.height_error = std::max(out.height_error, std::abs(h / want - 1));
    }
  return out;
}

// The annulus with z clustered to kmin at 0.03 (a boundary layer there) and 17 points in z.
Grid3 layered_annulus() { return sheared_annulus(33, 17, 17, 0.4, 0.03); }

Elliptic3dOptions mixed(std::vector<std::pair<BlockFace, Elliptic3dWallMode>> modes, int layers, double first_cell) {
  Elliptic3dOptions o;
  o.periodic = {true, false, false};
  for (const auto& [face, mode] : modes) o.walls.push_back(face);
  o.wall_modes = std::move(modes);
  o.hold_layers = layers;
  o.first_cell = first_cell;
  o.max_iterations = 300;
  return o;
}
}  // namespace

TEST(Elliptic3dMixed, AHeldKminSlabStaysWhileTheKmaxWallIsControlledToItsOwnFirstCell) {
  const Grid3 g0 = layered_annulus();
  const std::size_t nk = g0.nk, layers = 3;
  const double top = point(g0, 0, 0, nk - 1)[2] - point(g0, 0, 0, nk - 2)[2], request = 0.8 * top;
  const FirstCells before = k_face_first_cells(g0, true, 1, g0.nj - 2, request, g0);
  ASSERT_GT(before.angle_deg, 30);  // the kmax lines start far off its normal
  const auto r = elliptic_3d(g0, mixed({{BlockFace::KMin, kHold}, {BlockFace::KMax, kControl}}, 3, request));
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.residual, 1e-8);
  EXPECT_TRUE(same_slab(r.grid, g0, 2, 0, layers));
  EXPECT_FALSE(same_slab(r.grid, g0, 2, layers + 1, layers + 1));  // solved beyond the slab
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
  const FirstCells after = k_face_first_cells(r.grid, true, 1, g0.nj - 2, request, g0);
  EXPECT_LT(after.angle_deg, 0.5);
  EXPECT_LT(after.height_error, 0.01);
  // The result reports the controlled wall (every kmax line off the face's edges), not the held one.
  EXPECT_EQ(r.wall_points, int(32 * 15));
  EXPECT_LT(r.wall_angle_max_deg, 0.5);
  EXPECT_LT(r.first_cell_max_error, 0.01);
  EXPECT_EQ(r.held_points, int(32 * 15 * layers));
  EXPECT_GT(k_face_first_cells(r.grid, false, 1, g0.nj - 2, 0, g0).angle_deg, 30);  // kmin still leans as held
}

TEST(Elliptic3dMixed, SwappedModesHoldKmaxAndControlKmin) {
  const Grid3 g0 = layered_annulus();
  const std::size_t nk = g0.nk, layers = 3;
  const double request = 0.025;
  const auto r = elliptic_3d(g0, mixed({{BlockFace::KMin, kControl}, {BlockFace::KMax, kHold}}, 3, request));
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(same_slab(r.grid, g0, 2, nk - 1 - layers, nk - 1));
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
  const FirstCells after = k_face_first_cells(r.grid, false, 1, g0.nj - 2, request, g0);
  EXPECT_LT(after.angle_deg, 0.5);
  EXPECT_LT(after.height_error, 0.01);
  EXPECT_LT(r.wall_angle_max_deg, 0.5);
  EXPECT_LT(r.first_cell_max_error, 0.01);
  // The same wall modes given as wall_mode plus one override give the same grid.
  Elliptic3dOptions o = mixed({}, 3, request);
  o.walls = {BlockFace::KMin, BlockFace::KMax};
  o.wall_mode = kHold;
  o.wall_modes = {{BlockFace::KMin, kControl}};
  const auto same = elliptic_3d(g0, o);
  EXPECT_TRUE(same_slab(same.grid, r.grid, 0, 0, g0.ni - 1));
}

TEST(Elliptic3dMixed, MixedWallsAgainstAllHeldAndAllControlled) {
  // Same grid, same walls, initial heights: all held keeps both slabs (both walls' lean), all
  // controlled squares both walls and moves the kmin layers; mixed does each on its own wall.
  const Grid3 g0 = layered_annulus();
  const std::size_t nk = g0.nk, nj = g0.nj;
  const auto held = elliptic_3d(g0, mixed({{BlockFace::KMin, kHold}, {BlockFace::KMax, kHold}}, 1, 0));
  const auto controlled = elliptic_3d(g0, mixed({{BlockFace::KMin, kControl}, {BlockFace::KMax, kControl}}, 1, 0));
  const auto both = elliptic_3d(g0, mixed({{BlockFace::KMin, kHold}, {BlockFace::KMax, kControl}}, 1, 0));
  for (const auto* r : {&held, &controlled, &both}) {
    EXPECT_TRUE(r->converged);
    EXPECT_GT(min_corner_jacobian(r->grid), 0);
  }
  EXPECT_GT(k_face_first_cells(held.grid, true, 1, nj - 2, 0, g0).angle_deg, 30);
  EXPECT_LT(k_face_first_cells(controlled.grid, true, 1, nj - 2, 0, g0).angle_deg, 0.5);
  EXPECT_LT(k_face_first_cells(both.grid, true, 1, nj - 2, 0, g0).angle_deg, 0.5);
  EXPECT_TRUE(same_slab(held.grid, g0, 2, 0, 1) && same_slab(both.grid, g0, 2, 0, 1));
  EXPECT_FALSE(same_slab(controlled.grid, g0, 2, 1, 1));
  EXPECT_TRUE(same_slab(held.grid, g0, 2, nk - 2, nk - 1));
  EXPECT_FALSE(same_slab(both.grid, g0, 2, nk - 2, nk - 2));
  EXPECT_EQ(held.wall_points, 2 * 32 * 15);  // all held: the held lines are measured
  EXPECT_EQ(both.wall_points, 32 * 15);
  EXPECT_GT(held.wall_angle_max_deg, 30);
  // The grid lines at the points every solve moves turn less than the initial grid's.
  const double turn0 = max_turn_deg(g0, true, 2, 2);
  for (const auto* r : {&held, &controlled, &both}) EXPECT_LT(max_turn_deg(r->grid, true, 2, 2), turn0);
}

TEST(Elliptic3dMixed, AControlledWallNextToAHeldSlabLeavesTheSlabsRowsAlone) {
  // jmin held 3 layers deep, kmin controlled: kmin's lines whose first point is in the jmin slab
  // (rows j = 1..3) are left out and stay, the others leave kmin along its normal.
  const Grid3 g0 = layered_annulus();
  const std::size_t layers = 3;
  const auto r = elliptic_3d(g0, mixed({{BlockFace::JMin, kHold}, {BlockFace::KMin, kControl}}, 3, 0));
  EXPECT_TRUE(r.converged);
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
  EXPECT_TRUE(same_slab(r.grid, g0, 1, 0, layers));  // its points next to the kmin wall included
  EXPECT_EQ(r.wall_points, int(32 * (15 - layers)));
  EXPECT_LT(k_face_first_cells(r.grid, false, layers + 1, g0.nj - 2, 0, g0).angle_deg, 0.5);
  EXPECT_LT(k_face_first_cells(r.grid, false, layers + 1, g0.nj - 2, 0, g0).height_error, 0.01);
  EXPECT_GT(k_face_first_cells(g0, false, layers + 1, g0.nj - 2, 0, g0).angle_deg, 30);
}

TEST(Elliptic3dMixed, RejectsBadWallModes) {
  const Grid3 g0 = twisted_shell(9, 9);
  auto o = [](std::vector<BlockFace> walls, std::vector<std::pair<BlockFace, Elliptic3dWallMode>> modes) {
    Elliptic3dOptions x;
    x.walls = std::move(walls);
    x.wall_modes = std::move(modes);
    return x;
  };
  auto message = [&](const Elliptic3dOptions& x) {
    try {
      elliptic_3d(g0, x);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  EXPECT_NE(message(o({BlockFace::KMin}, {{BlockFace::KMax, kHold}})).find("kmax is not one of the walls"),
            std::string::npos);
  EXPECT_NE(message(o({BlockFace::KMin}, {{BlockFace::KMin, kHold}, {BlockFace::KMin, kControl}}))
                .find("kmin is listed twice"),
            std::string::npos);
  EXPECT_NE(message(o({BlockFace::KMin}, {{BlockFace::KMin, static_cast<Elliptic3dWallMode>(5)}}))
                .find("unknown mode 5 for face kmin"),
            std::string::npos);
  EXPECT_NE(message(o({BlockFace::KMin}, {{static_cast<BlockFace>(9), kHold}})).find("unknown face 9"),
            std::string::npos);
  // first_cell needs a controlled wall; hold_layers a held one.
  auto all_held = o({BlockFace::KMin, BlockFace::KMax}, {{BlockFace::KMin, kHold}, {BlockFace::KMax, kHold}});
  all_held.first_cell = 0.01;
  EXPECT_NE(message(all_held).find("first_cell"), std::string::npos);
  auto none_held = o({BlockFace::KMin}, {{BlockFace::KMin, kControl}});
  none_held.wall_mode = kHold;  // overridden: no wall is held
  none_held.hold_layers = 2;
  EXPECT_NE(message(none_held).find("hold_layers is for held walls"), std::string::npos);
  auto one_held = o({BlockFace::KMin, BlockFace::KMax}, {{BlockFace::KMin, kHold}});
  one_held.first_cell = 0.3;  // kmax controlled: a first cell is fine
  one_held.max_iterations = 2;
  EXPECT_EQ(message(one_held), "no InputError");
}
