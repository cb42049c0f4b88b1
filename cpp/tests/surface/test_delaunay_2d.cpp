// CGAL's planar Delaunay triangulation, checked by Euler's count and the area it tiles.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "meshloom/errors.hpp"
#include "meshloom/surface/delaunay_2d.hpp"

using namespace meshloom;

TEST(Delaunay2d, CountsMatchEuler) {
  // n points with h on the convex hull triangulate into 2n - 2 - h triangles.
  // The unit square's corners plus interior points: the hull has h = 4 vertices.
  std::vector<std::array<double, 2>> pts = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  unsigned state = 12345;
  auto next = [&] { state = state * 1103515245u + 12345u; return 0.05 + 0.9 * ((state >> 8) & 0xffff) / 65535.0; };
  for (int i = 0; i < 40; ++i) pts.push_back({next(), next()});
  const auto tris = surface::delaunay_2d(pts);
  EXPECT_EQ(int(tris.size()), 2 * int(pts.size()) - 2 - 4);
  double area = 0;
  for (const auto& t : tris) {  // counter-clockwise
    const auto &a = pts[t[0]], &b = pts[t[1]], &c = pts[t[2]];
    const double twice = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    EXPECT_GT(twice, 0.0);
    area += 0.5 * twice;
  }
  EXPECT_NEAR(area, 1.0, 1e-12);  // the triangles tile the hull
}

TEST(Delaunay2d, RejectsDuplicates) {
  std::vector<std::array<double, 2>> pts = {{0, 0}, {1, 0}, {0, 1}, {1, 0}};
  EXPECT_THROW(surface::delaunay_2d(pts), InputError);
}
