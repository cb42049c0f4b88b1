#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "meshloom/errors.hpp"
#include "meshloom/image/boundary_points.hpp"

using namespace meshloom;
using namespace meshloom::image;

namespace {

// The exact gradient (per mm, along i, j, k) of a ball of radius R blurred radially:
// I(r) = erfc((r - R) / (sqrt(2) sigma)) / 2, so |grad I| is a Gaussian in r peaking on the sphere.
struct Field {
  std::vector<float> gi, gj, gk;
};

Field blurred_sphere(const VoxelGeometry& g, const std::array<double, 3>& centre, double radius, double sigma) {
  const std::size_t n = g.size[0] * g.size[1] * g.size[2];
  Field f{std::vector<float>(n), std::vector<float>(n), std::vector<float>(n)};
  for (std::size_t k = 0; k < g.size[2]; ++k)
    for (std::size_t j = 0; j < g.size[1]; ++j)
      for (std::size_t i = 0; i < g.size[0]; ++i) {
        // Position relative to the centre in the volume's own axes (mm).
        const double x = i * g.spacing[0] - centre[0], y = j * g.spacing[1] - centre[1], z = k * g.spacing[2] - centre[2];
        const double r = std::sqrt(x * x + y * y + z * z);
        const double slope = -std::exp(-0.5 * std::pow((r - radius) / sigma, 2)) / (std::sqrt(2 * M_PI) * sigma);
        const std::size_t q = i + g.size[0] * (j + g.size[1] * k);
        f.gi[q] = float(slope * x / r);
        f.gj[q] = float(slope * y / r);
        f.gk[q] = float(slope * z / r);
      }
  return f;
}

// The exact gradient of a ball of radius R convolved with a 3-D Gaussian of sigma (a real blurred
// ball: its magnitude peaks sigma^2 / R inside the sphere). With u(r) = r I(r) = r F - sigma^2 (f(r - R)
// - f(r + R)), F = Phi((r + R) / sigma) - Phi((r - R) / sigma), f the 1-D Gaussian density:
// I'(r) = u' / r - u / r^2 and u' = F - R (f(r - R) + f(r + R)).
Field blurred_ball(const VoxelGeometry& g, const std::array<double, 3>& centre, double radius, double sigma) {
  const std::size_t n = g.size[0] * g.size[1] * g.size[2];
  Field f{std::vector<float>(n), std::vector<float>(n), std::vector<float>(n)};
  auto density = [&](double x) { return std::exp(-0.5 * x * x / (sigma * sigma)) / (std::sqrt(2 * M_PI) * sigma); };
  auto cumulative = [&](double x) { return 0.5 * std::erfc(-x / (std::sqrt(2.0) * sigma)); };
  for (std::size_t k = 0; k < g.size[2]; ++k)
    for (std::size_t j = 0; j < g.size[1]; ++j)
      for (std::size_t i = 0; i < g.size[0]; ++i) {
        const double x = i * g.spacing[0] - centre[0], y = j * g.spacing[1] - centre[1], z = k * g.spacing[2] - centre[2];
        const double r = std::sqrt(x * x + y * y + z * z);
        const double F = cumulative(r + radius) - cumulative(r - radius);
        const double u = r * F - sigma * sigma * (density(r - radius) - density(r + radius));
        const double du = F - radius * (density(r - radius) + density(r + radius));
        const double slope = du / r - u / (r * r);
        const std::size_t q = i + g.size[0] * (j + g.size[1] * k);
        f.gi[q] = float(slope * x / r);
        f.gj[q] = float(slope * y / r);
        f.gk[q] = float(slope * z / r);
      }
  return f;
}

double mean_radius_error(const BoundaryPoints& b, const std::array<double, 3>& centre, double radius) {
  double sum = 0;
  for (const auto& p : b.points)
    sum += std::sqrt(std::pow(p[0] - centre[0], 2) + std::pow(p[1] - centre[1], 2) + std::pow(p[2] - centre[2], 2)) - radius;
  return sum / double(b.points.size());
}

BoundaryOptions plain(double threshold, BoundaryOptions::Fit fit = BoundaryOptions::Fit::parabola) {
  BoundaryOptions o;
  o.threshold = threshold;
  o.fit = fit;
  o.correct_curvature = false;
  return o;
}

// Physical sphere centre of a volume-axes centre.
std::array<double, 3> physical(const VoxelGeometry& g, const std::array<double, 3>& local) {
  std::array<double, 3> p = g.origin;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p[r] += g.direction[3 * r + c] * local[c];
  return p;
}

void expect_on_sphere(const BoundaryPoints& b, const std::array<double, 3>& centre, double radius, double tolerance,
                      double rms_tolerance = std::numeric_limits<double>::infinity()) {
  ASSERT_GT(b.points.size(), 500u);
  ASSERT_EQ(b.normals.size(), b.points.size());
  ASSERT_EQ(b.magnitude.size(), b.points.size());
  double worst = 0, sum2 = 0;
  for (std::size_t p = 0; p < b.points.size(); ++p) {
    std::array<double, 3> d;
    double r = 0, nn = 0, dot = 0;
    for (int c = 0; c < 3; ++c) {
      d[c] = b.points[p][c] - centre[c];
      r += d[c] * d[c];
      nn += b.normals[p][c] * b.normals[p][c];
    }
    r = std::sqrt(r);
    for (int c = 0; c < 3; ++c) dot += b.normals[p][c] * d[c] / r;
    worst = std::max(worst, std::abs(r - radius));
    sum2 += (r - radius) * (r - radius);
    EXPECT_NEAR(nn, 1.0, 1e-9);
    EXPECT_GT(dot, 0.999);  // outward: from the bright ball to the dark background
    EXPECT_GT(b.magnitude[p], 0);
  }
  EXPECT_LT(worst, tolerance) << "rms " << std::sqrt(sum2 / b.points.size());
  EXPECT_LT(std::sqrt(sum2 / b.points.size()), rms_tolerance);
}

}  // namespace

TEST(BoundaryPoints, AnalyticSphereWithinAFractionOfAVoxel) {
  VoxelGeometry g;
  g.size = {40, 40, 40};
  const std::array<double, 3> centre{9.8, 10.1, 9.9};
  const Field f = blurred_sphere(g, centre, 7.0, 1.0);
  // The magnitude is a Gaussian in r peaking on the sphere, so no curvature correction is wanted.
  // The log-parabola is exact for that profile up to the linear interpolation on the cube faces;
  // the chapter's parabola is biased where the step along the gradient is long (voxel diagonals).
  const BoundaryPoints b = boundary_points(f.gi.data(), f.gj.data(), f.gk.data(), g, plain(0.1, BoundaryOptions::Fit::gaussian));
  expect_on_sphere(b, centre, 7.0, 0.05);
  expect_on_sphere(boundary_points(f.gi.data(), f.gj.data(), f.gk.data(), g, plain(0.1)), centre, 7.0, 0.25);
  for (std::size_t p = 0; p < b.points.size(); ++p) {
    EXPECT_NEAR(b.width[p], 1.0, 0.1);                // the profile's sigma
    EXPECT_NEAR(b.mean_curvature[p], 1 / 7.0, 0.02);  // of the isophote through the voxel
  }
}

TEST(BoundaryPoints, CurvatureCorrectionOnABlurredBall) {
  VoxelGeometry g;
  g.size = {36, 36, 36};
  const std::array<double, 3> centre{17.3, 17.6, 17.45};
  const double radius = 6.0, sigma = 1.0;
  const Field f = blurred_ball(g, centre, radius, sigma);
  // Uncorrected, the peak sits about sigma^2 / R = 0.17 voxel inside; corrected, on the sphere.
  const double inside = mean_radius_error(
      boundary_points(f.gi.data(), f.gj.data(), f.gk.data(), g, plain(0.05, BoundaryOptions::Fit::gaussian)), centre, radius);
  EXPECT_LT(inside, -0.12);
  BoundaryOptions o;
  o.threshold = 0.05;
  const BoundaryPoints b = boundary_points(f.gi.data(), f.gj.data(), f.gk.data(), g, o);
  expect_on_sphere(b, centre, radius, 0.05);
  // The correction applied afterwards moves the uncorrected points to the same places.
  BoundaryOptions off = o;
  off.correct_curvature = false;
  BoundaryPoints later = boundary_points(f.gi.data(), f.gj.data(), f.gk.data(), g, off);
  correct_for_curvature(later);
  ASSERT_EQ(later.points.size(), b.points.size());
  for (std::size_t p = 0; p < b.points.size(); ++p)
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(later.points[p][c], b.points[p][c]);
  later.width.pop_back();
  EXPECT_THROW(correct_for_curvature(later), InputError);
}

TEST(BoundaryPoints, AnisotropicSpacingAndRotatedAxes) {
  VoxelGeometry g;
  g.size = {44, 36, 26};
  g.spacing = {0.5, 0.6, 0.8};
  g.origin = {100, -50, 20};
  // i along -y, j along x, k along z: a rotation of 90 degrees about z.
  g.direction = {0, 1, 0, -1, 0, 0, 0, 0, 1};
  const std::array<double, 3> local{10.9, 10.3, 10.1};
  const Field f = blurred_sphere(g, local, 6.0, 1.0);
  const BoundaryPoints b = boundary_points(f.gi.data(), f.gj.data(), f.gk.data(), g, plain(0.1, BoundaryOptions::Fit::gaussian));
  // sigma is only 1.25 voxels along the coarse k axis: the worst point is a tenth of that voxel off,
  // the RMS a twentieth of the finest.
  expect_on_sphere(b, physical(g, local), 6.0, 0.1 * 0.8, 0.05 * 0.5);
}

TEST(BoundaryPoints, ThresholdDropsWeakEdges) {
  VoxelGeometry g;
  g.size = {30, 30, 30};
  const Field f = blurred_sphere(g, {14.6, 14.4, 14.5}, 8.0, 1.0);
  // The peak magnitude is 1 / (sqrt(2 pi) sigma) ~ 0.4: a threshold above it leaves nothing.
  EXPECT_TRUE(boundary_points(f.gi.data(), f.gj.data(), f.gk.data(), g, plain(0.5)).points.empty());
  EXPECT_FALSE(boundary_points(f.gi.data(), f.gj.data(), f.gk.data(), g, plain(0.3)).points.empty());
}

TEST(BoundaryPoints, BadInput) {
  VoxelGeometry g;
  g.size = {8, 8, 8};
  std::vector<float> zero(512, 0.0f), nan = zero;
  nan[100] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(boundary_points(nan.data(), zero.data(), zero.data(), g, plain(0.1)), InputError);
  EXPECT_THROW(boundary_points(zero.data(), zero.data(), zero.data(), g, plain(-1)), InputError);
  EXPECT_THROW(boundary_points(zero.data(), zero.data(), zero.data(), g, plain(std::nan(""))), InputError);
  VoxelGeometry flat = g;
  flat.spacing[1] = 0;
  EXPECT_THROW(boundary_points(zero.data(), zero.data(), zero.data(), flat, plain(0.1)), InputError);
  VoxelGeometry skew = g;
  skew.direction = {1, 0, 0, 0, 2, 0, 0, 0, 1};
  EXPECT_THROW(boundary_points(zero.data(), zero.data(), zero.data(), skew, plain(0.1)), InputError);
  // A flat image has no boundary at all.
  EXPECT_TRUE(boundary_points(zero.data(), zero.data(), zero.data(), g, BoundaryOptions{}).points.empty());
}

// The blurred cylinder's magnitude (up to a constant factor) at radius r, both in units of sigma.
static double cylinder_magnitude(double r, double rho) {
  return std::exp(-0.5 * (r * r + rho * rho)) * std::cyl_bessel_i(1.0, r * rho);
}

TEST(BoundaryPoints, CylinderPeakRadiusIsTheMaximumOfTheBlurredProfile) {
  for (double rho : {0.3, 0.8, 1.2, 2.0, 3.5, 7.0, 15.0}) {
    const double peak = cylinder_peak_radius(rho);
    EXPECT_GT(cylinder_magnitude(peak, rho), cylinder_magnitude(peak + 1e-3, rho)) << rho;
    EXPECT_GT(cylinder_magnitude(peak, rho), cylinder_magnitude(peak - 1e-3, rho)) << rho;
  }
  // Limits: a thin line's blur peaks at one sigma; wide cylinders at rho - 1 / (2 rho).
  EXPECT_NEAR(cylinder_peak_radius(0.0), 1.0, 1e-9);
  EXPECT_NEAR(cylinder_peak_radius(0.01), 1.0, 1e-4);
  EXPECT_NEAR(cylinder_peak_radius(12.0), 12.0 - 1 / 24.0, 1e-3);
  // The asymptotic branch above rho = 20 joins the bisection continuously.
  EXPECT_NEAR(cylinder_peak_radius(19.999), cylinder_peak_radius(20.001) - 0.002, 1e-5);
  // The peak moves outside thin cylinders: the shift changes sign between rho = 1 and 1.5.
  EXPECT_LT(1.0 - cylinder_peak_radius(1.0), 0);
  EXPECT_GT(1.5 - cylinder_peak_radius(1.5), 0);
  EXPECT_THROW(cylinder_peak_radius(-1.0), InputError);
  EXPECT_THROW(cylinder_peak_radius(std::numeric_limits<double>::quiet_NaN()), InputError);
}

TEST(BoundaryPoints, CylinderRadiusFromPeakInvertsThePeakRadius) {
  for (double rho : {0.1, 0.3, 0.6, 0.96, 1.2, 2.0, 3.7, 8.0, 19.9, 20.1, 45.0}) {
    EXPECT_NEAR(cylinder_radius_from_peak(cylinder_peak_radius(rho)), rho, rho < 0.5 ? 1e-3 : 1e-5) << rho;
  }
  // A peak at or inside one sigma: no cylinder blurs to it.
  EXPECT_EQ(cylinder_radius_from_peak(1.0), 0.0);
  EXPECT_EQ(cylinder_radius_from_peak(0.4), 0.0);
  // Wide cylinders: the peak's first-order inward shift is undone.
  EXPECT_NEAR(cylinder_radius_from_peak(30.0), 30.0 + 1 / 60.0, 1e-4);
  EXPECT_THROW(cylinder_radius_from_peak(-0.1), InputError);
  EXPECT_THROW(cylinder_radius_from_peak(std::numeric_limits<double>::infinity()), InputError);
}

TEST(BoundaryPoints, MaxCylinderPeakShiftBoundsEveryRadius) {
  const CylinderPeakShift worst = max_cylinder_peak_shift();
  const double cap = worst.shift;
  EXPECT_GT(cap, 0.1);
  EXPECT_NEAR(worst.radius_over_sigma - cylinder_peak_radius(worst.radius_over_sigma), cap, 1e-12);
  double best = -1;
  for (double rho = 0.05; rho < 30; rho *= 1.05) {
    const double shift = rho - cylinder_peak_radius(rho);
    EXPECT_LE(shift, cap + 1e-9) << rho;
    best = std::max(best, shift);
  }
  EXPECT_NEAR(best, cap, 1e-3);  // and it is reached
  // The first-order shift 1 / (2 r*) overshoots the true one for every rho below the worst case.
  for (double rho : {0.5, 1.0, 1.5, worst.radius_over_sigma})
    EXPECT_GT(1 / (2 * cylinder_peak_radius(rho)), rho - cylinder_peak_radius(rho)) << rho;
}
