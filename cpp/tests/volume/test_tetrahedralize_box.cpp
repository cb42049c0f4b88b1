// TetGen's tetrahedralization of a box, checked by the volume it fills.
#include <gtest/gtest.h>

#include <cmath>

#include "meshloom/volume/tetrahedralize_box.hpp"

using namespace meshloom;

TEST(TetrahedralizeBox, FillsTheBoxVolume) {
  const auto mesh = volume::tetrahedralize_box({0, 0, 0}, {2, 1, 0.5}, 0.01);
  ASSERT_GT(mesh.tets.size(), 50u);
  double volume = 0;
  for (const auto& t : mesh.tets) {
    const auto &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]], &d = mesh.points[t[3]];
    double u[3], v[3], w[3];
    for (int k = 0; k < 3; ++k) { u[k] = b[k] - a[k]; v[k] = c[k] - a[k]; w[k] = d[k] - a[k]; }
    const double det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                       u[2] * (v[0] * w[1] - v[1] * w[0]);
    volume += std::abs(det) / 6.0;
    EXPECT_LE(std::abs(det) / 6.0, 0.01 * (1 + 1e-9));
  }
  EXPECT_NEAR(volume, 1.0, 1e-9);
}
