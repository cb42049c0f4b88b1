#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>

#include "meshloom/errors.hpp"
#include "meshloom/structured/quality.hpp"
#include "meshloom/structured/stretching.hpp"
#include "meshloom/structured/tfi.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180 / kPi;

template <class F>
Grid2 make_grid2(std::size_t ni, std::size_t nj, int dim, F&& f) {
  Grid2 g(ni, nj, dim);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) f(double(i), double(j), g.at(i, j));
  return g;
}

template <class F>
Grid3 make_grid3(std::size_t ni, std::size_t nj, std::size_t nk, F&& f) {
  Grid3 g(ni, nj, nk);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j)
      for (std::size_t k = 0; k < nk; ++k) f(double(i), double(j), double(k), g.at(i, j, k));
  return g;
}

// Twice the signed shoelace area of cell (i, j): an independent formula for the planar Jacobian.
double shoelace(const Grid2& g, std::size_t i, std::size_t j) {
  const double* q[4] = {g.at(i, j), g.at(i + 1, j), g.at(i + 1, j + 1), g.at(i, j + 1)};
  double s = 0;
  for (int c = 0; c < 4; ++c) s += q[c][0] * q[(c + 1) % 4][1] - q[(c + 1) % 4][0] * q[c][1];
  return s / 2;
}

void swap_points(Grid2& g, std::size_t i0, std::size_t j0, std::size_t i1, std::size_t j1) {
  for (int d = 0; d < g.dim; ++d) std::swap(g.at(i0, j0)[d], g.at(i1, j1)[d]);
}

}  // namespace

TEST(Quality, CartesianGridIsPerfect) {
  const double dx = 0.5, dy = 0.125;  // binary fractions: every coordinate and length is exact
  const auto g = make_grid2(9, 7, 2, [&](double i, double j, double* p) {
    p[0] = 3 + i * dx;
    p[1] = -1 + j * dy;
  });
  const auto q = grid_quality(g);
  ASSERT_EQ(q.shape, (std::vector<std::size_t>{8, 6}));
  ASSERT_EQ(q.cell_count(), 48u);
  for (std::size_t c = 0; c < q.cell_count(); ++c) {
    EXPECT_EQ(q.jacobian[c], dx * dy);
    EXPECT_EQ(q.min_corner_jacobian[c], dx * dy);
    EXPECT_EQ(q.skewness[c], 0.0);
    EXPECT_FALSE(std::signbit(q.skewness[c]));  // +0, so that tables do not print "-0"
    EXPECT_EQ(q.max_angle_deviation_deg[c], 0.0);
    EXPECT_EQ(q.aspect_ratio[c], dx / dy);
    EXPECT_EQ(q.stretch_i[c], 1.0);
    EXPECT_EQ(q.stretch_j[c], 1.0);
  }
  EXPECT_TRUE(q.stretch_k.empty());
  EXPECT_EQ(q.summary.cells, 48u);
  EXPECT_EQ(q.summary.folded, 0u);
  EXPECT_EQ(q.summary.nonpositive_corner_jacobians, 0u);
  EXPECT_EQ(q.summary.fields.size(), 7u);
  EXPECT_EQ(q.summary.field("aspect_ratio").min, 4.0);
  EXPECT_EQ(q.summary.field("aspect_ratio").max, 4.0);
  EXPECT_EQ(q.summary.field("jacobian").mean, dx * dy);
  EXPECT_THROW(q.summary.field("stretch_k"), InputError);
}

TEST(Quality, NonUniformCartesianJacobianIsTheCellArea) {
  const std::vector<double> x = {0, 0.1, 0.3, 0.7, 1.5}, y = {0, 1, 1.5, 1.75};
  Grid2 g(x.size(), y.size(), 2);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < y.size(); ++j) {
      g.at(i, j)[0] = x[i];
      g.at(i, j)[1] = y[j];
    }
  const auto q = grid_quality(g);
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    for (std::size_t j = 0; j + 1 < y.size(); ++j) {
      const std::size_t c = i * (y.size() - 1) + j;
      const double w = x[i + 1] - x[i], h = y[j + 1] - y[j];
      EXPECT_NEAR(q.jacobian[c], w * h, 1e-15);
      EXPECT_NEAR(q.jacobian[c], shoelace(g, i, j), 1e-15);
      EXPECT_DOUBLE_EQ(q.aspect_ratio[c], std::max(w, h) / std::min(w, h));
      if (i + 2 < x.size()) {
        const double w1 = x[i + 2] - x[i + 1];
        EXPECT_DOUBLE_EQ(q.stretch_i[c], std::max(w1, w) / std::min(w1, w));
      } else {
        EXPECT_EQ(q.stretch_i[c], 1.0);
      }
      EXPECT_EQ(q.skewness[c], 0.0);
    }
  EXPECT_DOUBLE_EQ(q.summary.field("stretch_j").max, 2.0);
}

TEST(Quality, ShearedGridHasTheAnalyticAngles) {
  // x = i dx + j s, y = j dy: every cell is the parallelogram with angles atan2(dy, s) and 180 minus it.
  const double dx = 1.0, dy = 0.5, s = 0.3;
  const auto g = make_grid2(6, 5, 2, [&](double i, double j, double* p) {
    p[0] = i * dx + j * s;
    p[1] = j * dy;
  });
  const auto q = grid_quality(g);
  const double acute = std::atan2(dy, s) * kDeg;
  for (std::size_t c = 0; c < q.cell_count(); ++c) {
    EXPECT_NEAR(q.max_angle_deviation_deg[c], 90 - acute, 1e-12);
    EXPECT_NEAR(q.skewness[c], (90 - acute) / 90, 1e-14);
    EXPECT_NEAR(q.jacobian[c], dx * dy, 1e-15);
    EXPECT_NEAR(q.min_corner_jacobian[c], dx * dy, 1e-15);
    EXPECT_NEAR(q.aspect_ratio[c], dx / std::hypot(s, dy), 1e-15);
  }
  EXPECT_EQ(q.summary.folded, 0u);
}

TEST(Quality, SwappedPointsAreFolded) {
  // Swapping the diagonal points (3,3) and (4,4) of a unit grid turns cell (3,3) clockwise
  // (J = -1); cells (2,3), (3,2), (3,4), (4,3) become triangles with a straight angle (a zero
  // corner Jacobian) but keep a positive area; (2,2) and (4,4) stay convex.
  auto g = make_grid2(8, 8, 2, [](double i, double j, double* p) {
    p[0] = i;
    p[1] = j;
  });
  swap_points(g, 3, 3, 4, 4);
  const auto q = grid_quality(g);
  EXPECT_EQ(q.summary.folded, 1u);
  EXPECT_EQ(q.jacobian[3 * 7 + 3], -1.0);
  EXPECT_EQ(q.summary.nonpositive_corner_jacobians, 5u);
  for (std::size_t c : {2 * 7 + 3, 3 * 7 + 2, 3 * 7 + 4, 4 * 7 + 3}) {
    EXPECT_GT(q.jacobian[c], 0);
    EXPECT_LE(q.min_corner_jacobian[c], 0);
  }
  EXPECT_EQ(q.summary.field("jacobian").min, -1.0);
  for (std::size_t i = 0; i < 7; ++i)
    for (std::size_t j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(q.jacobian[i * 7 + j], shoelace(g, i, j));
}

TEST(Quality, ClockwiseGridIsFoldedEverywhere) {
  const auto g = make_grid2(4, 5, 2, [](double i, double j, double* p) {
    p[0] = i;
    p[1] = -j;
  });
  const auto q = grid_quality(g);
  EXPECT_EQ(q.summary.folded, q.cell_count());
  EXPECT_EQ(q.summary.field("jacobian").max, -1.0);
  EXPECT_EQ(q.summary.field("skewness").max, 0.0);  // angles are unsigned
}

TEST(Quality, GeometricStretchingGivesTheRatio) {
  const double r = 1.2, h = 0.01;
  const auto g = make_grid2(12, 4, 2, [&](double i, double j, double* p) {
    p[0] = h * (std::pow(r, i) - 1) / (r - 1);
    p[1] = 0.25 * j;
  });
  const auto q = grid_quality(g);
  for (std::size_t i = 0; i < 11; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      const std::size_t c = i * 3 + j;
      EXPECT_NEAR(q.stretch_i[c], i + 1 < 11 ? r : 1.0, 1e-12);
      EXPECT_EQ(q.stretch_j[c], 1.0);
    }
  EXPECT_NEAR(q.summary.field("stretch_i").max, r, 1e-12);
  EXPECT_NEAR(q.summary.field("stretch_i").mean, (10 * r + 1) / 11, 1e-12);

  // Shrinking instead of growing gives the same ratio (max(r, 1/r)).
  const auto shrinking = make_grid2(12, 4, 2, [&](double i, double j, double* p) {
    p[0] = -h * (std::pow(r, 11 - i) - 1) / (r - 1);
    p[1] = 0.25 * j;
  });
  EXPECT_NEAR(grid_quality(shrinking).summary.field("stretch_i").max, r, 1e-12);
}

TEST(Quality, TfiTriangleApexIsNotFolded) {
  // A triangle by TFI with the top collapsed to the apex: the top row of cells has one
  // zero-length edge each (positive area, zero corner Jacobian), nothing is folded.
  const std::size_t n = 11;
  const double apex[2] = {0.4, 0.8};
  Points bottom(n, 2), right(n, 2), top(n, 2), left(n, 2);
  for (std::size_t m = 0; m < n; ++m) {
    const double t = double(m) / double(n - 1);
    bottom.at(m)[0] = t;
    bottom.at(m)[1] = 0;
    right.at(m)[0] = 1 + t * (apex[0] - 1);
    right.at(m)[1] = t * apex[1];
    top.at(m)[0] = apex[0];
    top.at(m)[1] = apex[1];
    left.at(m)[0] = apex[0] * (1 - t);
    left.at(m)[1] = apex[1] * (1 - t);
  }
  const auto q = grid_quality(tfi_2d(bottom, right, top, left));
  EXPECT_EQ(q.summary.folded, 0u);
  EXPECT_EQ(q.summary.nonpositive_corner_jacobians, n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const std::size_t c = i * (n - 1) + (n - 2);  // top row
    EXPECT_GT(q.jacobian[c], 0);
    EXPECT_EQ(q.min_corner_jacobian[c], 0.0);
    EXPECT_TRUE(std::isfinite(q.aspect_ratio[c]));
    EXPECT_LT(q.skewness[c], 1.0);
  }
  for (const auto& [name, stats] : q.summary.fields) {
    EXPECT_TRUE(std::isfinite(stats.min) && std::isfinite(stats.max)) << name;
  }
}

TEST(Quality, CollapsedEdgeTakesTheParallelDirection) {
  // One cell (0,0) (1,0) (0.5,1) (0.5,1): the top edge has zero length and borrows the bottom's
  // direction, so the top corners measure 180 minus the bottom angles (atan2(1, 0.5) each).
  Grid2 g(2, 2, 2);
  g.xyz = {0, 0, 0.5, 1, 1, 0, 0.5, 1};
  const auto q = grid_quality(g);
  const double base = std::atan2(1.0, 0.5) * kDeg;
  EXPECT_NEAR(q.max_angle_deviation_deg[0], 90 - base, 1e-12);
  EXPECT_NEAR(q.skewness[0], (90 - base) / 90, 1e-14);
  EXPECT_DOUBLE_EQ(q.aspect_ratio[0], 2 * std::hypot(0.5, 1) / 1.0);
  EXPECT_EQ(q.min_corner_jacobian[0], 0.0);
  EXPECT_DOUBLE_EQ(q.jacobian[0], 0.5);  // the triangle's area
  EXPECT_EQ(q.summary.folded, 0u);

  // A cell collapsed to a segment has no angle and no area.
  g.xyz = {0, 0, 0, 0, 1, 0, 1, 0};
  const auto line = grid_quality(g);
  EXPECT_EQ(line.skewness[0], 1.0);
  EXPECT_EQ(line.max_angle_deviation_deg[0], 90.0);
  EXPECT_EQ(line.aspect_ratio[0], std::numeric_limits<double>::infinity());
  EXPECT_EQ(line.summary.folded, 1u);
}

TEST(Quality, PlanarGridAsSurfaceGivesTheSameNumbers) {
  auto planar = make_grid2(9, 8, 2, [](double i, double j, double* p) {
    p[0] = i + 0.2 * std::sin(1.3 * j + i);
    p[1] = j + 0.15 * std::cos(0.7 * i * j);
  });
  swap_points(planar, 3, 3, 4, 4);
  Grid2 surface(planar.ni, planar.nj, 3);
  for (std::size_t i = 0; i < planar.ni; ++i)
    for (std::size_t j = 0; j < planar.nj; ++j) {
      surface.at(i, j)[0] = planar.at(i, j)[0];
      surface.at(i, j)[1] = planar.at(i, j)[1];
      surface.at(i, j)[2] = 0;
    }
  const auto a = grid_quality(planar), b = grid_quality(surface);
  EXPECT_EQ(a.summary.folded, 1u);
  EXPECT_EQ(b.summary.folded, 1u);
  EXPECT_EQ(a.summary.nonpositive_corner_jacobians, b.summary.nonpositive_corner_jacobians);
  const auto fa = a.fields(), fb = b.fields();
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t f = 0; f < fa.size(); ++f) EXPECT_EQ(*fa[f].second, *fb[f].second) << fa[f].first;
}

TEST(Quality, SurfaceGridHasNoOrientationOfItsOwn) {
  // A quarter cylinder of radius R: cells are exact rectangles, jacobian = their area; reversing
  // j (which reverses every normal) changes nothing. A swapped point pair is a fold.
  const double R = 2, dz = 0.25, dt = kPi / 2 / 12;
  auto cylinder = [&](bool reverse) {
    return make_grid2(13, 6, 3, [&](double i, double j, double* p) {
      const double jj = reverse ? 5 - j : j;
      p[0] = R * std::cos(i * dt);
      p[1] = R * std::sin(i * dt);
      p[2] = jj * dz;
    });
  };
  const double chord = 2 * R * std::sin(dt / 2);
  for (bool reverse : {false, true}) {
    const auto q = grid_quality(cylinder(reverse));
    EXPECT_EQ(q.summary.folded, 0u);
    for (std::size_t c = 0; c < q.cell_count(); ++c) {
      EXPECT_NEAR(q.jacobian[c], chord * dz, 1e-12);
      EXPECT_NEAR(q.min_corner_jacobian[c], chord * dz, 1e-12);
      EXPECT_NEAR(q.skewness[c], 0, 1e-12);
    }
  }
  auto folded = cylinder(false);
  swap_points(folded, 5, 2, 6, 3);
  const auto q = grid_quality(folded);
  EXPECT_EQ(q.summary.folded, 1u);
  EXPECT_LT(q.jacobian[5 * 5 + 2], 0);
}

TEST(Quality, CartesianCube) {
  const double dx = 0.5, dy = 0.25, dz = 2;
  const auto g = make_grid3(5, 4, 3, [&](double i, double j, double k, double* p) {
    p[0] = i * dx;
    p[1] = 1 + j * dy;
    p[2] = k * dz;
  });
  const auto q = grid_quality(g);
  ASSERT_EQ(q.shape, (std::vector<std::size_t>{4, 3, 2}));
  ASSERT_EQ(q.fields().size(), 8u);
  for (std::size_t c = 0; c < q.cell_count(); ++c) {
    EXPECT_DOUBLE_EQ(q.jacobian[c], dx * dy * dz);
    EXPECT_DOUBLE_EQ(q.min_corner_jacobian[c], dx * dy * dz);
    EXPECT_EQ(q.skewness[c], 0.0);
    EXPECT_EQ(q.max_angle_deviation_deg[c], 0.0);
    EXPECT_EQ(q.aspect_ratio[c], dz / dy);
    EXPECT_EQ(q.stretch_i[c], 1.0);
    EXPECT_EQ(q.stretch_j[c], 1.0);
    EXPECT_EQ(q.stretch_k[c], 1.0);
  }
  EXPECT_EQ(q.summary.folded, 0u);
  EXPECT_EQ(q.summary.cells, 24u);
}

TEST(Quality, ShearedAndStretchedBlock) {
  // x = i dx + k s: faces j = const are parallelograms with angle atan2(dz, s), all others
  // rectangles; z grows geometrically with ratio r.
  const double dx = 1, dy = 0.5, dz = 0.5, s = 0.4, r = 1.5;
  const auto g = make_grid3(4, 3, 6, [&](double i, double j, double k, double* p) {
    const double z = dz * (std::pow(r, k) - 1) / (r - 1);
    p[0] = i * dx + z * s / dz;
    p[1] = j * dy;
    p[2] = z;
  });
  const auto q = grid_quality(g);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 2; ++j)
      for (std::size_t k = 0; k < 5; ++k) {
        const std::size_t c = (i * 2 + j) * 5 + k;
        const double h = dz * std::pow(r, k);
        const double acute = std::atan2(dz, s) * kDeg;
        EXPECT_NEAR(q.max_angle_deviation_deg[c], 90 - acute, 1e-12);
        EXPECT_NEAR(q.skewness[c], (90 - acute) / 90, 1e-14);
        EXPECT_NEAR(q.jacobian[c], dx * dy * h, 1e-12);
        EXPECT_NEAR(q.min_corner_jacobian[c], dx * dy * h, 1e-12);
        EXPECT_NEAR(q.stretch_k[c], k + 1 < 5 ? r : 1.0, 1e-12);
        EXPECT_EQ(q.stretch_j[c], 1.0);
      }
}

TEST(Quality, SwappedPointsFoldABlock) {
  // Swapping the opposite corners (2,2,2) and (3,3,3) of one unit cube inverts that cell's
  // trilinear map (centre Jacobian -1/2); the 14 other cells touching a moved point stay positive.
  auto g = make_grid3(6, 6, 6, [](double i, double j, double k, double* p) {
    p[0] = i;
    p[1] = j;
    p[2] = k;
  });
  for (int d = 0; d < 3; ++d) std::swap(g.at(2, 2, 2)[d], g.at(3, 3, 3)[d]);
  const auto q = grid_quality(g);
  // The centre Jacobian from the mean edges, written out independently.
  double mi[3] = {0, 0, 0}, mj[3] = {0, 0, 0}, mk[3] = {0, 0, 0};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int d = 0; d < 3; ++d) {
        mi[d] += (g.at(3, 2 + a, 2 + b)[d] - g.at(2, 2 + a, 2 + b)[d]) / 4;
        mj[d] += (g.at(2 + a, 3, 2 + b)[d] - g.at(2 + a, 2, 2 + b)[d]) / 4;
        mk[d] += (g.at(2 + a, 2 + b, 3)[d] - g.at(2 + a, 2 + b, 2)[d]) / 4;
      }
  const double expected = mi[0] * (mj[1] * mk[2] - mj[2] * mk[1]) - mi[1] * (mj[0] * mk[2] - mj[2] * mk[0]) +
                          mi[2] * (mj[0] * mk[1] - mj[1] * mk[0]);
  EXPECT_NEAR(q.jacobian[(2 * 5 + 2) * 5 + 2], expected, 1e-15);
  EXPECT_DOUBLE_EQ(expected, -0.5);
  EXPECT_EQ(q.summary.folded, 1u);
  EXPECT_GT(q.summary.nonpositive_corner_jacobians, 1u);
}

TEST(Quality, PolarAxisWedgesKeepFiniteAngles) {
  // Cylinder (r, theta, z) with r starting at 0: the cells at the axis are wedges whose i = 0 face
  // is a segment. Their kmin/kmax faces are isosceles triangles with base angles 90 - dt/2; the
  // collapsed corners borrow the outer chord and measure 90 + dt/2.
  const double dr = 0.5, dt = kPi / 8, dz = 0.3;
  const auto g = make_grid3(4, 5, 3, [&](double i, double j, double k, double* p) {
    p[0] = i * dr * std::cos(j * dt);
    p[1] = i * dr * std::sin(j * dt);
    p[2] = k * dz;
  });
  const auto q = grid_quality(g);
  EXPECT_EQ(q.summary.folded, 0u);
  EXPECT_EQ(q.summary.nonpositive_corner_jacobians, 4u * 2u);  // the axis cells
  for (std::size_t c = 0; c < 4 * 2; ++c) {                    // i = 0: the first 8 cells
    EXPECT_NEAR(q.max_angle_deviation_deg[c], dt / 2 * kDeg, 1e-12);
    EXPECT_GT(q.jacobian[c], 0);
    EXPECT_EQ(q.min_corner_jacobian[c], 0.0);
  }
}

TEST(Quality, RigidMotionChangesNothing) {
  auto base = make_grid3(5, 6, 4, [](double i, double j, double k, double* p) {
    p[0] = i + 0.1 * std::sin(j + 2 * k);
    p[1] = j * 0.7 + 0.1 * std::cos(i * k);
    p[2] = k * 1.3 + 0.05 * i * j;
  });
  Grid3 moved = base;
  const double c = std::cos(0.7), s = std::sin(0.7);
  for (std::size_t n = 0; n < moved.xyz.size() / 3; ++n) {
    double* p = &moved.xyz[3 * n];
    const double x = p[0], y = p[1];
    p[0] = c * x - s * y + 4;
    p[1] = s * x + c * y - 2;
    p[2] += 1;
  }
  const auto a = grid_quality(base), b = grid_quality(moved);
  const auto fa = a.fields(), fb = b.fields();
  for (std::size_t f = 0; f < fa.size(); ++f)
    for (std::size_t n = 0; n < a.cell_count(); ++n)
      EXPECT_NEAR((*fa[f].second)[n], (*fb[f].second)[n], 1e-10 * std::max(1.0, std::abs((*fa[f].second)[n])))
          << fa[f].first;
}

TEST(Quality, BadInputIsAnInputError) {
  EXPECT_THROW(grid_quality(Grid2(1, 5, 2)), InputError);
  EXPECT_THROW(grid_quality(Grid2(3, 3, 4)), InputError);
  Grid2 g(3, 3, 2);
  g.xyz[4] = std::nan("");
  EXPECT_THROW(grid_quality(g), InputError);
  EXPECT_THROW(grid_quality(Grid3(2, 2, 1)), InputError);
  Grid3 h(2, 2, 2);
  h.xyz[7] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(grid_quality(h), InputError);
  h.xyz.resize(5);
  EXPECT_THROW(grid_quality(h), InputError);
}

TEST(Quality, ProgressCanCancel) {
  const auto g = make_grid2(50, 50, 2, [](double i, double j, double* p) {
    p[0] = i;
    p[1] = j;
  });
  EXPECT_THROW(grid_quality(g, [](double, const std::string&) { return false; }), Cancelled);
}
