// VTK's iso-contour of a sphere, checked by its area and topology.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "meshloom/image/contour_volume.hpp"

using namespace meshloom;

TEST(ContourVolume, SphereIsClosedWithTheRightArea) {
  const std::size_t n = 40;
  const double h = 0.05, r = 0.7, c = 0.5 * (n - 1) * h;
  std::vector<double> f(n * n * n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i)
        f[i + n * (j + n * k)] = std::sqrt(std::pow(i * h - c, 2) + std::pow(j * h - c, 2) + std::pow(k * h - c, 2)) - r;
  const auto s = image::contour_volume(f.data(), {n, n, n}, {h, h, h}, {0, 0, 0}, 0.0);
  ASSERT_GT(s.triangles.size(), 1000u);
  double area = 0;
  std::set<std::pair<std::int64_t, std::int64_t>> directed;
  for (const auto& t : s.triangles) {
    const auto &a = s.points[t[0]], &b = s.points[t[1]], &d = s.points[t[2]];
    double u[3], v[3];
    for (int k = 0; k < 3; ++k) { u[k] = b[k] - a[k]; v[k] = d[k] - a[k]; }
    area += 0.5 * std::sqrt(std::pow(u[1] * v[2] - u[2] * v[1], 2) + std::pow(u[2] * v[0] - u[0] * v[2], 2) +
                            std::pow(u[0] * v[1] - u[1] * v[0], 2));
    for (int e = 0; e < 3; ++e) directed.insert({t[e], t[(e + 1) % 3]});
  }
  EXPECT_NEAR(area, 4 * M_PI * r * r, 0.02 * 4 * M_PI * r * r);
  // Closed and consistently oriented: every directed edge has its reverse.
  for (const auto& [a, b] : directed) EXPECT_TRUE(directed.count({b, a})) << a << " " << b;
  // Euler characteristic of a sphere.
  const long V = long(s.points.size()), F = long(s.triangles.size()), E = long(directed.size()) / 2;
  EXPECT_EQ(V - E + F, 2);
}
