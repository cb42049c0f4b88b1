#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "meshloom/errors.hpp"
#include "meshloom/structured/hyperbolic_3d.hpp"

using namespace meshloom;
using namespace meshloom::structured;

namespace {
// Sphere of radius r as a latitude band: i = longitude (periodic, not repeated), j = latitude
// from -lat to +lat. r_i x r_j (east x north) points outward.
Grid2 sphere_band(std::size_t n_lon, std::size_t n_lat, double lat_deg, double r = 1.0) {
  Grid2 g(n_lon, n_lat, 3);
  const double lat = lat_deg * M_PI / 180;
  for (std::size_t i = 0; i < n_lon; ++i)
    for (std::size_t j = 0; j < n_lat; ++j) {
      const double lon = 2 * M_PI * double(i) / double(n_lon);
      const double phi = -lat + 2 * lat * double(j) / double(n_lat - 1);
      double* p = g.at(i, j);
      p[0] = r * std::cos(phi) * std::cos(lon);
      p[1] = r * std::cos(phi) * std::sin(lon);
      p[2] = r * std::sin(phi);
    }
  return g;
}
Grid2 plate(std::size_t ni, std::size_t nj) {
  Grid2 g(ni, nj, 3);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) {
      g.at(i, j)[0] = double(i) / double(ni - 1);
      g.at(i, j)[1] = double(j) / double(nj - 1);
    }
  return g;
}
std::vector<double> geometric_distances(std::size_t layers, double first, double ratio) {
  std::vector<double> d;
  double h = first, s = 0;
  for (std::size_t l = 0; l < layers; ++l, h *= ratio) d.push_back(s += h);
  return d;
}
double radius(const double* p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }
// Smallest corner Jacobian det[E_i, E_j, E_k] over all hexahedra (edges along increasing index).
double min_corner_jacobian(const Grid3& g) {
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < g.ni; ++i)
    for (std::size_t j = 0; j + 1 < g.nj; ++j)
      for (std::size_t k = 0; k + 1 < g.nk; ++k)
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b)
            for (int c = 0; c < 2; ++c) {
              double e[3][3];
              for (int x = 0; x < 3; ++x) {
                e[0][x] = g.at(i + 1, j + b, k + c)[x] - g.at(i, j + b, k + c)[x];
                e[1][x] = g.at(i + a, j + 1, k + c)[x] - g.at(i + a, j, k + c)[x];
                e[2][x] = g.at(i + a, j + b, k + 1)[x] - g.at(i + a, j + b, k)[x];
              }
              const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                                 e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                                 e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
              worst = std::min(worst, det);
            }
  return worst;
}
}  // namespace

TEST(Hyperbolic3d, FlatPlateBetweenSymmetryPlanesMarchesStraightUp) {
  Hyperbolic3dOptions opt;
  opt.distances = geometric_distances(20, 1e-3, 1.2);
  opt.i_min = opt.i_max = PatchEdge::ConstantX;
  opt.j_min = opt.j_max = PatchEdge::ConstantY;
  const auto g = hyperbolic_3d(plate(9, 7), opt);
  ASSERT_EQ(g.ni, 9u);
  ASSERT_EQ(g.nj, 7u);
  ASSERT_EQ(g.nk, 21u);
  for (std::size_t i = 0; i < 9; ++i)
    for (std::size_t j = 0; j < 7; ++j)
      for (std::size_t k = 1; k < 21; ++k) {
        EXPECT_NEAR(g.at(i, j, k)[0], double(i) / 8, 1e-12);
        EXPECT_NEAR(g.at(i, j, k)[1], double(j) / 6, 1e-12);
        EXPECT_NEAR(g.at(i, j, k)[2], opt.distances[k - 1], 1e-8 * opt.distances[k - 1]);
      }
}

TEST(Hyperbolic3d, SphereBandLayersStaySphericalAndOrthogonal) {
  Hyperbolic3dOptions opt;
  opt.distances = geometric_distances(30, 1e-3, 1.2);
  opt.periodic_i = true;
  const std::size_t n_lon = 48, n_lat = 17;
  const auto g = hyperbolic_3d(sphere_band(n_lon, n_lat, 50.0), opt);
  ASSERT_EQ(g.ni, n_lon + 1);
  ASSERT_EQ(g.nj, n_lat);
  EXPECT_GT(min_corner_jacobian(g), 0);
  for (std::size_t k = 1; k < g.nk; ++k) {
    double lo = 1e300, hi = 0;
    for (std::size_t i = 0; i < g.ni; ++i)
      for (std::size_t j = 0; j < g.nj; ++j) {
        lo = std::min(lo, radius(g.at(i, j, k)));
        hi = std::max(hi, radius(g.at(i, j, k)));
      }
    const double d = opt.distances[k - 1];
    EXPECT_LT(hi - lo, 0.03 * d) << "layer " << k;  // spherical
    EXPECT_NEAR(0.5 * (hi + lo) - 1.0, d, 0.03 * d) << "layer " << k;  // at its distance
    for (std::size_t j = 0; j < g.nj; ++j)  // the closing line repeats the first
      for (int x = 0; x < 3; ++x) EXPECT_DOUBLE_EQ(g.at(n_lon, j, k)[x], g.at(0, j, k)[x]);
  }
  // The first layer leaves the wall radially (the sphere's normal) by the first-cell height.
  for (std::size_t i = 0; i < n_lon; ++i)
    for (std::size_t j = 0; j < n_lat; ++j) {
      const double* p = g.at(i, j, 0);
      const double* q = g.at(i, j, 1);
      const double step[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
      const double len = radius(step);
      const double cosine = (step[0] * p[0] + step[1] * p[1] + step[2] * p[2]) / len;
      EXPECT_GT(cosine, std::cos(0.5 * M_PI / 180)) << i << ", " << j;
      EXPECT_NEAR(len, 1e-3, 1e-6);
    }
}

// Centre Jacobian det[E_i, E_j, E_k] of each hexahedron, the edges averaged over the cell (the
// fold test of hyperbolic_3d and quality.hpp); a pole's cells have collapsed corners.
double min_centre_jacobian(const Grid3& g) {
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < g.ni; ++i)
    for (std::size_t j = 0; j + 1 < g.nj; ++j)
      for (std::size_t k = 0; k + 1 < g.nk; ++k) {
        double e[3][3] = {};
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b)
            for (int x = 0; x < 3; ++x) {
              e[0][x] += g.at(i + 1, j + a, k + b)[x] - g.at(i, j + a, k + b)[x];
              e[1][x] += g.at(i + a, j + 1, k + b)[x] - g.at(i + a, j, k + b)[x];
              e[2][x] += g.at(i + a, j + b, k + 1)[x] - g.at(i + a, j + b, k)[x];
            }
        worst = std::min(worst, e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                                    e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                                    e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]));
      }
  return worst;
}

TEST(Hyperbolic3d, WholeSphereMarchesThroughItsPoles) {
  const std::size_t n_lon = 48, n_lat = 25;
  Grid2 s = sphere_band(n_lon, n_lat, 90.0);
  for (std::size_t i = 0; i < n_lon; ++i)  // exact poles (cos 90 deg is 6e-17)
    for (int x = 0; x < 3; ++x) s.at(i, 0)[x] = x == 2 ? -1.0 : 0.0, s.at(i, n_lat - 1)[x] = x == 2 ? 1.0 : 0.0;
  Hyperbolic3dOptions opt;
  opt.distances = geometric_distances(30, 1e-3, 1.2);
  opt.periodic_i = true;
  opt.j_min = opt.j_max = PatchEdge::Pole;
  const auto g = hyperbolic_3d(s, opt);
  EXPECT_GT(min_centre_jacobian(g), 0);
  for (std::size_t k = 1; k < g.nk; ++k) {
    const double d = opt.distances[k - 1];
    for (std::size_t i = 0; i < g.ni; ++i) {
      for (std::size_t j : {std::size_t(0), n_lat - 1}) {  // one point, on the axis, at the layer distance
        const double* p = g.at(i, j, k);
        EXPECT_EQ(p[0], g.at(0, j, k)[0]);
        EXPECT_NEAR(std::hypot(p[0], p[1]), 0.0, 1e-12);
        EXPECT_NEAR(std::abs(p[2]), 1.0 + d, 1e-12);
      }
      // The rings beside the poles included (2 %, as a latitude band's layers on this coarse
      // surface; averaging cell volumes into the pole drove them 16 % ahead).
      for (std::size_t j = 1; j + 1 < n_lat; ++j)
        EXPECT_NEAR(radius(g.at(i, j, k)), 1.0 + d, 0.02 * d) << i << ", " << j << ", " << k;
    }
  }
  // Without the pole the same surface is refused as degenerate.
  opt.j_min = opt.j_max = PatchEdge::ConstantZ;
  EXPECT_THROW(hyperbolic_3d(s, opt), InputError);
  // Two poles need two rings each: 4 points along the meridian are refused, not marched.
  opt.j_min = opt.j_max = PatchEdge::Pole;
  Grid2 short_meridian = sphere_band(n_lon, 4, 90.0);
  for (std::size_t i = 0; i < n_lon; ++i)
    for (int x = 0; x < 3; ++x)
      short_meridian.at(i, 0)[x] = x == 2 ? -1.0 : 0.0, short_meridian.at(i, 3)[x] = x == 2 ? 1.0 : 0.0;
  EXPECT_THROW(hyperbolic_3d(short_meridian, opt), InputError);
}

TEST(Hyperbolic3d, TorusPeriodicInBothDirections) {
  const std::size_t nu = 40, nv = 20;
  const double R = 3, a = 1;
  Grid2 s(nu, nv, 3);
  for (std::size_t i = 0; i < nu; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * double(i) / double(nu), v = 2 * M_PI * double(j) / double(nv);
      s.at(i, j)[0] = (R + a * std::cos(v)) * std::cos(u);
      s.at(i, j)[1] = (R + a * std::cos(v)) * std::sin(u);
      s.at(i, j)[2] = a * std::sin(v);
    }
  Hyperbolic3dOptions opt;
  opt.distances = geometric_distances(20, 1e-3, 1.25);
  opt.periodic_i = opt.periodic_j = true;
  const auto g = hyperbolic_3d(s, opt);
  ASSERT_EQ(g.ni, nu + 1);
  ASSERT_EQ(g.nj, nv + 1);
  EXPECT_GT(min_corner_jacobian(g), 0);
  for (std::size_t k = 0; k < g.nk; ++k) {
    for (std::size_t i = 0; i < g.ni; ++i)
      for (int x = 0; x < 3; ++x) EXPECT_DOUBLE_EQ(g.at(i, nv, k)[x], g.at(i, 0, k)[x]);
    for (std::size_t j = 0; j < g.nj; ++j)
      for (int x = 0; x < 3; ++x) EXPECT_DOUBLE_EQ(g.at(nu, j, k)[x], g.at(0, j, k)[x]);
    if (k == 0) continue;
    const double d = opt.distances[k - 1];
    for (std::size_t i = 0; i < nu; ++i)
      for (std::size_t j = 0; j < nv; ++j) {
        const double* p = g.at(i, j, k);
        const double tube = std::hypot(std::hypot(p[0], p[1]) - R, p[2]);
        EXPECT_NEAR(tube - a, d, 0.03 * d) << i << ", " << j << ", " << k;
      }
  }
}

TEST(Hyperbolic3d, SymmetryEdgeStaysOnItsPlane) {
  // A quarter band x >= 0 ... as a band of longitudes -90..90 with the edges on the plane x = 0.
  const std::size_t n_lon = 25, n_lat = 11;
  Grid2 s(n_lon, n_lat, 3);
  for (std::size_t i = 0; i < n_lon; ++i)
    for (std::size_t j = 0; j < n_lat; ++j) {
      const double lon = -M_PI / 2 + M_PI * double(i) / double(n_lon - 1);
      const double phi = -0.6 + 1.2 * double(j) / double(n_lat - 1);
      s.at(i, j)[0] = i == 0 || i + 1 == n_lon ? 0.0 : std::cos(phi) * std::cos(lon);
      s.at(i, j)[1] = std::cos(phi) * std::sin(lon);
      s.at(i, j)[2] = std::sin(phi);
    }
  Hyperbolic3dOptions opt;
  opt.distances = geometric_distances(25, 2e-3, 1.2);
  opt.i_min = opt.i_max = PatchEdge::ConstantX;
  const auto g = hyperbolic_3d(s, opt);
  EXPECT_GT(min_corner_jacobian(g), 0);
  for (std::size_t j = 0; j < g.nj; ++j)
    for (std::size_t k = 0; k < g.nk; ++k) {
      EXPECT_EQ(g.at(0, j, k)[0], 0.0);
      EXPECT_EQ(g.at(n_lon - 1, j, k)[0], 0.0);
      // The symmetric half of a sphere marches as the sphere does.
      EXPECT_NEAR(radius(g.at(0, j, k)), radius(g.at(n_lon / 2, j, k)), 0.02 * (radius(g.at(n_lon / 2, j, k)) - 1) + 1e-12);
    }
}

TEST(Hyperbolic3d, FoldsAreReportedWithTheirLayer) {
  Hyperbolic3dOptions opt;
  opt.distances = geometric_distances(30, 0.05, 1.2);  // far past the centre
  opt.periodic_i = true;
  opt.dissipation = 0;
  opt.volume_smoothing = 0;
  Grid2 inward = sphere_band(24, 9, 40.0);
  // Reverse j: r_i x r_j now points into the sphere.
  Grid2 flipped(inward.ni, inward.nj, 3);
  for (std::size_t i = 0; i < inward.ni; ++i)
    for (std::size_t j = 0; j < inward.nj; ++j)
      for (int x = 0; x < 3; ++x) flipped.at(i, j)[x] = inward.at(i, inward.nj - 1 - j)[x];
  try {
    hyperbolic_3d(flipped, opt);
    FAIL() << "no fold reported";
  } catch (const MeshingError& e) {
    EXPECT_NE(std::string(e.what()).find("folds at layer"), std::string::npos) << e.what();
  }
}

TEST(Hyperbolic3d, ProgressIsReportedAndCanStop) {
  Hyperbolic3dOptions opt;
  opt.distances = geometric_distances(10, 1e-3, 1.2);
  double last = 0;
  opt.progress = [&](double f, const std::string&) { return (last = f) < 0.5; };
  EXPECT_THROW(hyperbolic_3d(plate(5, 5), opt), Cancelled);
  EXPECT_GE(last, 0.5);
}

TEST(Hyperbolic3d, BadInputs) {
  Hyperbolic3dOptions opt;
  opt.distances = {0.1, 0.2};
  Grid2 planar(4, 4, 2);
  EXPECT_THROW(hyperbolic_3d(planar, opt), InputError);  // 2 coordinates
  Grid2 s = plate(4, 4);
  s.at(1, 1)[2] = std::nan("");
  EXPECT_THROW(hyperbolic_3d(s, opt), InputError);
  s = plate(4, 4);
  opt.distances = {0.1, 0.1};
  EXPECT_THROW(hyperbolic_3d(s, opt), InputError);  // not increasing
  opt.distances = {};
  EXPECT_THROW(hyperbolic_3d(s, opt), InputError);
  opt.distances = {0.1};
  for (std::size_t j = 0; j < 4; ++j) s.at(1, j)[0] = s.at(0, j)[0];  // collapsed i-line
  EXPECT_THROW(hyperbolic_3d(s, opt), InputError);
  s = plate(4, 4);
  opt.i_min = PatchEdge::ConstantY;  // the i_min edge runs along y
  EXPECT_THROW(hyperbolic_3d(s, opt), InputError);
  opt.i_min = PatchEdge::Free;
  opt.periodic_j = true;  // the plate is not closed, but the rule is about the repeated line
  Grid2 band = sphere_band(8, 5, 30.0);
  Grid2 repeated(9, 5, 3);
  for (std::size_t i = 0; i < 9; ++i)
    for (std::size_t j = 0; j < 5; ++j)
      for (int x = 0; x < 3; ++x) repeated.at(i, j)[x] = band.at(i % 8, j)[x];
  opt.periodic_j = false;
  opt.periodic_i = true;
  EXPECT_THROW(hyperbolic_3d(repeated, opt), InputError);  // the seam repeated
  EXPECT_NO_THROW(hyperbolic_3d(band, opt));
  EXPECT_NO_THROW(hyperbolic_3d(sphere_band(8, 5, 90.0), opt));  // closed at its poles: marched through them
  Grid2 pinched = band;
  for (int x = 0; x < 3; ++x) pinched.at(3, 2)[x] = pinched.at(4, 2)[x];
  EXPECT_THROW(hyperbolic_3d(pinched, opt), InputError);  // coincident points off a pole
  opt.j_max = PatchEdge::Pole;
  EXPECT_THROW(hyperbolic_3d(band, opt), InputError);  // a pole whose points do not coincide
  opt.j_max = PatchEdge::Free;
  opt.periodic_i = false;
  opt.j_min = PatchEdge::Pole;
  EXPECT_THROW(hyperbolic_3d(sphere_band(8, 5, 90.0), opt), InputError);  // a pole needs a periodic ring
  opt.j_min = PatchEdge::Free;
  EXPECT_THROW(hyperbolic_3d(sphere_band(8, 5, 90.0), opt), InputError);  // collapsed, not around a cut
  opt.periodic_i = true;
  opt.i_min = PatchEdge::ConstantX;
  EXPECT_THROW(hyperbolic_3d(band, opt), InputError);  // plane condition on a periodic edge
}
