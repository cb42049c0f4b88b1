#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <vector>

#include "meshloom/errors.hpp"
#include "meshloom/image/marching_tetrahedra.hpp"

using namespace meshloom;
using namespace meshloom::image;

namespace {

struct Topology {
  long vertices, edges, faces, components;
  bool closed_and_oriented;
  double volume;
};

// Euler characteristic, components, closedness (every directed edge has its reverse exactly once)
// and the enclosed volume (positive when triangles face outward).
Topology topology(const TriangleSurface& s) {
  std::map<std::pair<std::int64_t, std::int64_t>, int> directed;
  double volume = 0;
  for (const auto& t : s.triangles) {
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
    const auto &a = s.points[t[0]], &b = s.points[t[1]], &c = s.points[t[2]];
    volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  bool ok = true;
  for (const auto& [e, n] : directed)
    if (n != 1 || directed.count({e.second, e.first}) != 1 || directed.at({e.second, e.first}) != 1) ok = false;
  std::vector<std::int64_t> parent(s.points.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<std::int64_t(std::int64_t)> root = [&](std::int64_t v) { return parent[v] == v ? v : parent[v] = root(parent[v]); };
  for (const auto& [e, n] : directed) parent[root(e.first)] = root(e.second);
  std::set<std::int64_t> roots;
  for (const auto& t : s.triangles) roots.insert(root(t[0]));
  return {long(s.points.size()), long(directed.size() / 2), long(s.triangles.size()), long(roots.size()), ok, volume};
}

std::vector<float> sample(const VoxelGeometry& g, const std::function<double(double, double, double)>& f) {
  std::vector<float> v(g.size[0] * g.size[1] * g.size[2]);
  for (std::size_t k = 0; k < g.size[2]; ++k)
    for (std::size_t j = 0; j < g.size[1]; ++j)
      for (std::size_t i = 0; i < g.size[0]; ++i)
        v[i + g.size[0] * (j + g.size[1] * k)] =
            float(f(g.origin[0] + i * g.spacing[0], g.origin[1] + j * g.spacing[1], g.origin[2] + k * g.spacing[2]));
  return v;
}

}  // namespace

TEST(MarchingTetrahedra, SphereIsClosedGenusZeroAndAccurate) {
  VoxelGeometry g;
  g.size = {40, 36, 30};
  g.spacing = {0.5, 0.55, 0.7};  // anisotropic voxels
  g.origin = {-10, -10, -10};
  const double r = 6.0;
  const auto f = sample(g, [&](double x, double y, double z) { return r - std::sqrt(x * x + y * y + z * z); });
  const auto s = marching_tetrahedra(f.data(), g, 0.0);
  const auto t = topology(s);
  EXPECT_TRUE(t.closed_and_oriented);
  EXPECT_EQ(t.vertices - t.edges + t.faces, 2);
  EXPECT_EQ(t.components, 1);
  EXPECT_NEAR(t.volume, 4.0 / 3.0 * M_PI * r * r * r, 0.01 * 4.0 / 3.0 * M_PI * r * r * r);
  double sum = 0;
  for (const auto& p : s.points) sum += std::pow(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - r, 2);
  EXPECT_LT(std::sqrt(sum / double(s.points.size())), 0.05 * 0.5);  // well under a voxel
  for (const auto& tri : s.triangles) EXPECT_TRUE(tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2]);
}

TEST(MarchingTetrahedra, TorusHasGenusOneAndTwoBallsTwoComponents) {
  VoxelGeometry g;
  g.size = {50, 50, 24};
  g.spacing = {0.5, 0.5, 0.5};
  g.origin = {-12.5, -12.5, -6};
  const auto torus = sample(g, [](double x, double y, double z) {
    const double q = std::sqrt(x * x + y * y) - 7.0;
    return 2.5 - std::sqrt(q * q + z * z);
  });
  const auto t = topology(marching_tetrahedra(torus.data(), g, 0.0));
  EXPECT_TRUE(t.closed_and_oriented);
  EXPECT_EQ(t.vertices - t.edges + t.faces, 0);
  const auto balls = sample(g, [](double x, double y, double z) {
    return std::max(3.0 - std::sqrt((x - 5) * (x - 5) + y * y + z * z), 3.0 - std::sqrt((x + 5) * (x + 5) + y * y + z * z));
  });
  const auto b = topology(marching_tetrahedra(balls.data(), g, 0.0));
  EXPECT_EQ(b.components, 2);
  EXPECT_EQ(b.vertices - b.edges + b.faces, 4);
}

TEST(MarchingTetrahedra, MaskTouchingTheBorderIsClosedAndLeftHandedFramesStayOutward) {
  VoxelGeometry g;
  g.size = {6, 5, 4};
  g.direction = {-1, 0, 0, 0, -1, 0, 0, 0, 1};  // LPS-style flip of two axes: still right-handed
  std::vector<std::uint8_t> mask(6 * 5 * 4, 1);   // everything inside: the surface is the box
  auto t = topology(marching_tetrahedra(mask.data(), g, 0.5));
  EXPECT_TRUE(t.closed_and_oriented);
  EXPECT_EQ(t.vertices - t.edges + t.faces, 2);
  EXPECT_GT(t.volume, 0);
  g.direction = {-1, 0, 0, 0, 1, 0, 0, 0, 1};  // left-handed
  t = topology(marching_tetrahedra(mask.data(), g, 0.5));
  EXPECT_TRUE(t.closed_and_oriented);
  EXPECT_GT(t.volume, 0);
}

TEST(MarchingTetrahedra, BadInputs) {
  VoxelGeometry g;
  g.size = {3, 3, 3};
  std::vector<float> v(27, 0.0f);
  v[13] = std::nanf("");
  EXPECT_THROW(marching_tetrahedra(v.data(), g, 0.5), InputError);
  v[13] = 1;
  g.spacing = {1, 0, 1};
  EXPECT_THROW(marching_tetrahedra(v.data(), g, 0.5), InputError);
  g.spacing = {1, 1, 1};
  g.direction = {2, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_THROW(marching_tetrahedra(v.data(), g, 0.5), InputError);
  g.direction = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_EQ(marching_tetrahedra(v.data(), g, 5.0).triangles.size(), 0u);  // nothing above the iso-value
}
