#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic_3d.hpp"
#include "support/elliptic_3d_cases.hpp"
#include "support/vec3.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
using test::minus;
using test::norm;
using test::Vec3;
Vec3 point(const Grid3& g, std::size_t i, std::size_t j, std::size_t k) {
  const double* p = g.at(i, j, k);
  return {p[0], p[1], p[2]};
}

// The unit box with its interior points sheared along y by an amount that vanishes on every face,
// so all six faces stay planar while the i-lines meet x = 0 and x = 1 up to atan(shear) off normal.
Grid3 sheared_box(std::size_t n, double shear) {
  Grid3 g(n, n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k) {
        const double x = double(i) / double(n - 1), y = double(j) / double(n - 1), z = double(k) / double(n - 1);
        double* p = g.at(i, j, k);
        p[0] = x;
        p[1] = y + shear * x * (1 - x) * 16 * y * (1 - y) * z * (1 - z);
        p[2] = z;
      }
  return g;
}
}  // namespace

TEST(Elliptic3dSlide, SlidingSidesMeetTheLinesAtRightAnglesOnTheirPlanes) {
  const std::size_t n = 13;
  const Grid3 g = sheared_box(n, 0.8);
  Elliptic3dOptions fixed;  // interior control from the initial grid keeps its shear
  Elliptic3dOptions slide = fixed;
  slide.sliding = {BlockFace::IMin, BlockFace::IMax};
  const auto a = elliptic_3d(g, fixed), b = elliptic_3d(g, slide);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(b.converged);
  EXPECT_EQ(a.sliding_points, 0);
  EXPECT_EQ(b.sliding_points, int(2 * (n - 2) * (n - 2)));
  auto side_angle = [&](const Grid3& grid) {
    double worst = 0;
    for (std::size_t j = 1; j + 1 < n; ++j)
      for (std::size_t k = 1; k + 1 < n; ++k)
        for (std::size_t i : {std::size_t(0), n - 1}) {
          const Vec3 e = minus(point(grid, i == 0 ? 1 : n - 2, j, k), point(grid, i, j, k));
          worst = std::max(worst, std::acos(std::abs(e[0]) / norm(e)) * 180 / M_PI);
        }
    return worst;
  };
  EXPECT_GT(side_angle(a.grid), 2.0);  // fixed sides: the lines lean
  EXPECT_LT(side_angle(b.grid), 1e-4);
  EXPECT_LT(b.sliding_angle_max_deg, 1e-4);
  double off_plane = 0, moved = 0;
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t k = 0; k < n; ++k) {
      off_plane = std::max({off_plane, std::abs(point(b.grid, 0, j, k)[0]), std::abs(point(b.grid, n - 1, j, k)[0] - 1)});
      moved = std::max(moved, norm(minus(point(b.grid, 0, j, k), point(g, 0, j, k))));
      if (j == 0 || k == 0 || j == n - 1 || k == n - 1)  // edges stay
        EXPECT_EQ(norm(minus(point(b.grid, 0, j, k), point(g, 0, j, k))), 0.0);
    }
  EXPECT_LT(off_plane, 1e-12);
  EXPECT_GT(moved, 1e-3);
}

TEST(Elliptic3dSlide, BadSlidingFacesAreInputErrors) {
  const Grid3 g = sheared_box(7, 0.5);
  Elliptic3dOptions o;
  o.sliding = {BlockFace::JMin, BlockFace::JMin};
  EXPECT_THROW(elliptic_3d(g, o), InputError);
  o.sliding = {BlockFace::KMax};
  o.walls = {BlockFace::KMax};
  EXPECT_THROW(elliptic_3d(g, o), InputError);
  o.walls.clear();
  o.sliding = {static_cast<BlockFace>(7)};
  EXPECT_THROW(elliptic_3d(g, o), InputError);
  // A periodic direction's faces are its cut.
  Grid3 ring(9, 4, 3);
  for (std::size_t i = 0; i < 9; ++i)
    for (std::size_t j = 0; j < 4; ++j)
      for (std::size_t k = 0; k < 3; ++k) {
        const double t = -2 * M_PI * double(i % 8) / 8, r = 1 + 0.3 * double(j);
        double* p = ring.at(i, j, k);
        p[0] = r * std::cos(t);
        p[1] = r * std::sin(t);
        p[2] = 0.2 * double(k);
      }
  Elliptic3dOptions po;
  po.periodic = {true, false, false};
  po.sliding = {BlockFace::IMin};
  EXPECT_THROW(elliptic_3d(ring, po), InputError);
  po.sliding = {BlockFace::KMin, BlockFace::KMax};
  const auto r = elliptic_3d(ring, po);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.sliding_points, int(2 * 8 * 2));  // all around i, off the j edges
}

TEST(Elliptic3dSlide, SlidingEdgesStayOnTheirStraightEdgesAndCornersStay) {
  const std::size_t n = 13;
  const Grid3 g = sheared_box(n, 0.8);
  Elliptic3dOptions o;
  o.sliding = {BlockFace::IMin, BlockFace::IMax};
  o.sliding_edges = true;
  const auto r = elliptic_3d(g, o);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.sliding_edge_points, int(2 * 4 * (n - 2)));
  EXPECT_LT(r.sliding_angle_max_deg, 1e-4);
  double off_line = 0, moved = 0;
  for (std::size_t i : {std::size_t(0), n - 1})
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t side : {std::size_t(0), n - 1}) {
        // The edge along k at j = side and the edge along j at k = side: x, and y or z, stay.
        const Vec3 pk = point(r.grid, i, side, a), pj = point(r.grid, i, a, side);
        const Vec3 qk = point(g, i, side, a), qj = point(g, i, a, side);
        off_line = std::max({off_line, std::abs(pk[0] - qk[0]), std::abs(pk[1] - qk[1]), std::abs(pj[0] - qj[0]),
                             std::abs(pj[2] - qj[2])});
        moved = std::max({moved, norm(minus(pk, qk)), norm(minus(pj, qj))});
        if (a == 0 || a == n - 1) EXPECT_EQ(norm(minus(pk, qk)), 0.0);  // corners stay
      }
  EXPECT_LT(off_line, 1e-12);
  EXPECT_GT(moved, 1e-3);
  // Edges between two fixed faces stay: the i-edges of the box.
  for (std::size_t a = 0; a < n; ++a) EXPECT_EQ(norm(minus(point(r.grid, a, 0, 0), point(g, a, 0, 0))), 0.0);
}

TEST(Elliptic3dSlide, ABadSlidingMarginIsAnInputError) {
  const Grid3 g = sheared_box(7, 0.5);
  Elliptic3dOptions o;
  o.sliding = {BlockFace::IMin};
  for (double m : {-0.1, 1.0, std::nan("")}) {
    o.sliding_margin = m;
    EXPECT_THROW(elliptic_3d(g, o), InputError);
  }
  o.sliding_margin = 0.3;
  EXPECT_TRUE(elliptic_3d(g, o).converged);
}

TEST(Elliptic3dSlide, TheMarginKeepsEverySlidingPointItsShareOfTheIndexDistanceToTheEdges) {
  // The clamp works in face (edge) index coordinates: a point starting at index a of a direction
  // with n points stays in [m a, (n - 1) - m (n - 1 - a)]. On x = 0 of the slanted box those are
  // (n - 1) (y, z), and the foot from the row next to y = 1 (and from its edges' points) lies past
  // the y = 1 edge, so without a margin the points there run onto it.
  const std::size_t n = 9;
  const double last = double(n - 1);
  const Grid3 g0 = test::slanted_box(n, 1.3);
  // The smallest share kept of the initial index distance to either end, over the face's points
  // off its edges (face) and the points of its four edges off the corners (edges).
  auto kept = [&](const Grid3& g, double& face, double& edges) {
    auto share = [&](double now, double start) { return std::min(now / start, (last - now) / (last - start)); };
    face = edges = 1;
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k) {
        const Vec3 p = point(g, 0, j, k);
        const double u = p[1] * last, v = p[2] * last;
        const bool on_j = j == 0 || j == n - 1, on_k = k == 0 || k == n - 1;
        if (!on_j && !on_k) face = std::min({face, share(u, double(j)), share(v, double(k))});
        if (on_j && !on_k) edges = std::min(edges, share(v, double(k)));
        if (on_k && !on_j) edges = std::min(edges, share(u, double(j)));
      }
  };
  Elliptic3dOptions o;
  o.sliding = {BlockFace::IMin};
  o.sliding_edges = true;
  o.sliding_margin = 0.3;
  const auto r = elliptic_3d(g0, o);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.sliding_edge_points, int(4 * (n - 2)));
  double face = 0, edges = 0;
  kept(r.grid, face, edges);
  EXPECT_GE(face, 0.3 - 1e-12);
  EXPECT_GE(edges, 0.3 - 1e-12);
  EXPECT_LT(face, 0.3 + 1e-9);  // the clamp acts on the face and on its edges
  EXPECT_LT(edges, 0.3 + 1e-9);
  // Without a margin the same points come closer (after 10 iterations; converged they pile up
  // against the edge in collapsed cells).
  o.sliding_margin = 0;
  o.max_iterations = 10;
  kept(elliptic_3d(g0, o).grid, face, edges);
  EXPECT_LT(face, 0.3);
  EXPECT_LT(edges, 0.3);
}
