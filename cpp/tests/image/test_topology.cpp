#include <gtest/gtest.h>

#include <map>
#include <set>
#include <utility>

#include "meshloom/errors.hpp"
#include "meshloom/image/marching_tetrahedra.hpp"
#include "meshloom/image/topology.hpp"
#include "support/mask_shapes.hpp"

using namespace meshloom;
using namespace meshloom::image;
using meshloom::test::Mask;

namespace {

// Euler characteristic V - E + F of the Marching Tetrahedra surface of a mask.
long long surface_euler(const Mask& m) {
  VoxelGeometry g;
  g.size = m.n;
  const TriangleSurface s = marching_tetrahedra(m.v.data(), g, 0.5);
  std::set<std::pair<std::size_t, std::size_t>> edges;
  for (const auto& t : s.triangles)
    for (int e = 0; e < 3; ++e) {
      std::size_t a = std::size_t(t[e]), b = std::size_t(t[(e + 1) % 3]);
      edges.emplace(std::min(a, b), std::max(a, b));
    }
  return (long long)s.points.size() - (long long)edges.size() + (long long)s.triangles.size();
}

}  // namespace

TEST(MaskTopology, CountsComponentsLoopsAndCavities) {
  Mask solid(12, 12, 12);
  solid.box({2, 2, 2}, {9, 8, 7});
  auto t = mask_topology(solid.v, solid.n);
  EXPECT_EQ(t.voxels, 7u * 6 * 5);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.loops, 0u);
  EXPECT_EQ(t.cavities, 0u);

  Mask frame(12, 12, 6);  // a square ring: one loop
  frame.box({2, 2, 1}, {10, 10, 4}).box({4, 4, 0}, {8, 8, 6}, 0);
  t = mask_topology(frame.v, frame.n);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.loops, 1u);

  Mask hollow(12, 12, 12);  // a shell: one cavity, no loop
  hollow.box({2, 2, 2}, {10, 10, 10}).box({4, 4, 4}, {8, 8, 8}, 0);
  t = mask_topology(hollow.v, hollow.n);
  EXPECT_EQ(t.cavities, 1u);
  EXPECT_EQ(t.loops, 0u);

  Mask two(16, 8, 8);
  two.box({0, 0, 0}, {4, 4, 4}).box({8, 2, 2}, {16, 8, 8});  // touching the volume's border too
  EXPECT_EQ(mask_topology(two.v, two.n).components, 2u);

  Mask square(6, 6, 6);  // a 2 x 2 square of voxels is a filled square, not a loop
  square.box({2, 2, 2}, {4, 4, 3});
  EXPECT_EQ(mask_topology(square.v, square.n).loops, 0u);

  Mask empty(4, 4, 4);
  EXPECT_EQ(mask_topology(empty.v, empty.n).voxels, 0u);
}

TEST(MaskTopology, MatchesTheMarchingTetrahedraSurface) {
  // The surface of a mask has Euler characteristic 2 (components + cavities - loops).
  Mask torus(30, 30, 12), frames(24, 12, 6), hollow(12, 12, 12);
  torus.torus(14.5, 14.2, 5.6, 9.0, 3.2);
  frames.box({1, 1, 1}, {11, 11, 4}).box({4, 4, 0}, {8, 8, 6}, 0);
  frames.box({12, 1, 1}, {22, 11, 4}).box({15, 4, 0}, {19, 8, 6}, 0).box({10, 5, 2}, {13, 7, 3});
  hollow.box({2, 2, 2}, {10, 10, 10}).box({4, 4, 4}, {8, 8, 8}, 0);
  for (const Mask* m : {&torus, &frames, &hollow}) {
    const auto t = mask_topology(m->v, m->n);
    EXPECT_EQ(surface_euler(*m), 2 * ((long long)t.components + (long long)t.cavities - (long long)t.loops));
    EXPECT_EQ(t.euler, (long long)t.components - (long long)t.loops + (long long)t.cavities);
  }
  EXPECT_EQ(mask_topology(torus.v, torus.n).loops, 1u);
  EXPECT_EQ(mask_topology(frames.v, frames.n).loops, 2u);
}

TEST(MaskTopology, FillsCavitiesAndKeepsSeedComponents) {
  Mask hollow(12, 12, 12);
  hollow.box({2, 2, 2}, {10, 10, 10}).box({4, 4, 4}, {8, 8, 8}, 0);
  hollow.at(5, 5, 5) = 1;  // an island inside the cavity: the cavity around it is filled too
  EXPECT_EQ(fill_cavities(hollow.v, hollow.n), 4u * 4 * 4 - 1);
  EXPECT_EQ(hollow.count(), 8u * 8 * 8);
  EXPECT_EQ(mask_topology(hollow.v, hollow.n).cavities, 0u);
  Mask frame(12, 12, 6);  // a tunnel is open to the outside: nothing to fill
  frame.box({2, 2, 1}, {10, 10, 4}).box({4, 4, 0}, {8, 8, 6}, 0);
  EXPECT_EQ(fill_cavities(frame.v, frame.n), 0u);

  Mask two(16, 8, 8);
  two.box({0, 0, 0}, {4, 4, 4}).box({8, 2, 2}, {16, 8, 8});
  two.at(4, 3, 3) = 1;  // touches the first box by a face: same component
  two.at(5, 4, 4) = 1;  // touches that voxel by an edge only: its own component
  EXPECT_EQ(keep_seed_components(two.v, two.n, {{1, 1, 1}}), 8u * 6 * 6 + 1);
  EXPECT_EQ(two.count(), 4u * 4 * 4 + 1);
  EXPECT_THROW(keep_seed_components(two.v, two.n, {{16, 0, 0}}), InputError);
}

TEST(MaskTopology, BadInput) {
  std::vector<std::uint8_t> m(10, 0);
  EXPECT_THROW(mask_topology(m, {2, 2, 2}), InputError);
  EXPECT_THROW(mask_topology(m, {0, 2, 2}), InputError);
  EXPECT_THROW(fill_cavities(m, {3, 3, 3}), InputError);
}
