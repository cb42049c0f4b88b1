#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic_3d.hpp"
#include "support/elliptic_3d_cases.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
using namespace meshloom::test;  // Vec3 helpers, twisted_shell, sheared_annulus, min_corner_jacobian

// The first cells off a wall face, measured against the face's own discrete normal (central
// differences along the face): the largest angle off the normal (degrees) and the heights.
struct FirstCells {
  double angle_max_deg = 0, height_min = std::numeric_limits<double>::infinity(), height_max = 0;
};
// Face j = 0 (periodic in i) or k = 0, interior face points only.
FirstCells first_cells(const Grid3& g, bool face_j, bool periodic_i) {
  FirstCells f;
  const long ni = long(g.ni), nt = long(face_j ? g.nk : g.nj);
  for (long i = periodic_i ? 0 : 1; i < ni - 1; ++i)
    for (long t = 1; t < nt - 1; ++t) {
      const long iw = periodic_i && i == 0 ? ni - 2 : i - 1;
      auto at = [&](long a, long b, long off) { return face_j ? point(g, a, off, b) : point(g, a, b, off); };
      const Vec3 c = at(i, t, 0), first = minus(at(i, t, 1), c);
      Vec3 nrm = cross(minus(at(i + 1, t, 0), at(iw, t, 0)), minus(at(i, t + 1, 0), at(i, t - 1, 0)));
      const double len = std::sqrt(dot(nrm, nrm)) * (dot(nrm, first) < 0 ? -1 : 1);
      nrm = {nrm[0] / len, nrm[1] / len, nrm[2] / len};
      const double h = dot(first, nrm);
      f.angle_max_deg = std::max(f.angle_max_deg, std::acos(std::min(1.0, h / std::sqrt(dot(first, first)))) * 180 / M_PI);
      f.height_min = std::min(f.height_min, h);
      f.height_max = std::max(f.height_max, h);
    }
  return f;
}
}  // namespace

TEST(Elliptic3dWall, ShellLinesLeaveTheInnerSphereNormalAtTheRequestedHeight) {
  const Grid3 g0 = twisted_shell(17, 17);
  const FirstCells before = first_cells(g0, false, false);
  ASSERT_GT(before.angle_max_deg, 30);  // the case is a real test
  Elliptic3dOptions o;
  o.walls = {BlockFace::KMin};
  o.first_cell = 0.012;
  o.max_iterations = 300;
  const auto r = elliptic_3d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.residual, 1e-8);
  EXPECT_EQ(r.wall_points, 15 * 15);
  const FirstCells after = first_cells(r.grid, false, false);
  EXPECT_LT(after.angle_max_deg, 0.5);
  EXPECT_NEAR(after.height_min, 0.012, 0.012e-2);
  EXPECT_NEAR(after.height_max, 0.012, 0.012e-2);
  EXPECT_NEAR(r.wall_angle_max_deg, after.angle_max_deg, 1e-6);
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
  // Boundary points stay.
  for (std::size_t i = 0; i < 17; ++i)
    for (std::size_t j = 0; j < 17; ++j)
      for (std::size_t k : {std::size_t(0), std::size_t(16)})
        for (int x = 0; x < 3; ++x) EXPECT_EQ(r.grid.at(i, j, k)[x], g0.at(i, j, k)[x]);
}

TEST(Elliptic3dWall, WithoutAFirstCellTheInitialHeightsAreKept) {
  const Grid3 g0 = twisted_shell(13, 13);
  Elliptic3dOptions o;
  o.walls = {BlockFace::KMin};
  const auto r = elliptic_3d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.first_cell_max_error, 1e-2);
  EXPECT_LT(r.wall_angle_max_deg, 0.5);
  // Without wall control the solve keeps the initial lean.
  const auto plain = elliptic_3d(g0, Elliptic3dOptions{});
  EXPECT_GT(first_cells(plain.grid, false, false).angle_max_deg, 20);
  EXPECT_EQ(plain.wall_points, 0);
}

TEST(Elliptic3dWall, AnnulusInnerWallThroughThePeriodicCut) {
  const Grid3 g0 = sheared_annulus(33, 17, 9);
  ASSERT_GT(first_cells(g0, true, true).angle_max_deg, 20);
  Elliptic3dOptions o;
  o.periodic = {true, false, false};
  o.walls = {BlockFace::JMin};
  o.first_cell = 0.03;
  o.max_iterations = 300;
  const auto r = elliptic_3d(g0, o);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.wall_points, 32 * 7);  // every point around (the cut is no edge), off the end faces
  const FirstCells after = first_cells(r.grid, true, true);
  EXPECT_LT(after.angle_max_deg, 0.5);
  EXPECT_NEAR(after.height_min, 0.03, 0.03e-2);
  EXPECT_NEAR(after.height_max, 0.03, 0.03e-2);
  EXPECT_GT(min_corner_jacobian(r.grid), 0);
  for (std::size_t j = 0; j < 17; ++j)
    for (std::size_t k = 0; k < 9; ++k)
      for (int x = 0; x < 3; ++x) EXPECT_EQ(r.grid.at(0, j, k)[x], r.grid.at(32, j, k)[x]);
}

TEST(Elliptic3dWall, AMirroredWallAtTheMaxFaceGivesTheMirroredGrid) {
  const Grid3 g0 = twisted_shell(11, 11);
  Grid3 mirrored(11, 11, 11);  // i and k reversed: still right-handed, the wall at k = nk-1
  for (std::size_t i = 0; i < 11; ++i)
    for (std::size_t j = 0; j < 11; ++j)
      for (std::size_t k = 0; k < 11; ++k)
        for (int x = 0; x < 3; ++x) mirrored.at(10 - i, j, 10 - k)[x] = g0.at(i, j, k)[x];
  Elliptic3dOptions o;
  o.walls = {BlockFace::KMin};
  const auto a = elliptic_3d(g0, o);
  o.walls = {BlockFace::KMax};
  const auto b = elliptic_3d(mirrored, o);
  EXPECT_EQ(a.wall_points, b.wall_points);
  EXPECT_LT(b.wall_angle_max_deg, 0.5);
  for (std::size_t i = 0; i < 11; ++i)
    for (std::size_t j = 0; j < 11; ++j)
      for (std::size_t k = 0; k < 11; ++k)
        for (int x = 0; x < 3; ++x) EXPECT_NEAR(b.grid.at(10 - i, j, 10 - k)[x], a.grid.at(i, j, k)[x], 1e-7);
}

TEST(Elliptic3dWall, NoWallsIgnoresTheWallOptions) {
  const Grid3 g0 = twisted_shell(11, 11);
  Elliptic3dOptions o;
  o.first_cell = 0.5;
  o.wall_decay = 2;
  const auto a = elliptic_3d(g0, o), b = elliptic_3d(g0, Elliptic3dOptions{});
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.grid.xyz, b.grid.xyz);
}

TEST(Elliptic3dWall, RejectsBadWallOptions) {
  const Grid3 g0 = twisted_shell(9, 9);
  Elliptic3dOptions o;
  o.walls = {BlockFace::KMin, BlockFace::KMin};
  EXPECT_THROW(elliptic_3d(g0, o), InputError);
  o.walls = {static_cast<BlockFace>(6)};
  EXPECT_THROW(elliptic_3d(g0, o), InputError);
  o.walls = {BlockFace::KMin};
  o.first_cell = -1;
  EXPECT_THROW(elliptic_3d(g0, o), InputError);
  o.first_cell = 0;
  o.wall_decay = std::nan("");
  EXPECT_THROW(elliptic_3d(g0, o), InputError);
  Elliptic3dOptions p;
  p.periodic = {true, false, false};
  p.walls = {BlockFace::IMin};  // the cut of a periodic i is no wall
  EXPECT_THROW(elliptic_3d(sheared_annulus(17, 9, 5), p), InputError);
  Elliptic3dOptions both;
  both.walls = {BlockFace::KMin, BlockFace::KMax};
  EXPECT_THROW(elliptic_3d(twisted_shell(9, 3), both), InputError);  // first points would coincide
  // A first_cell beyond the second layer cannot be reached without folding.
  Elliptic3dOptions deep;
  deep.walls = {BlockFace::KMin};
  deep.first_cell = 1.5;
  EXPECT_THROW(elliptic_3d(g0, deep), MeshingError);
}
