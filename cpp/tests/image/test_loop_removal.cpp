#include <gtest/gtest.h>

#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/image/loop_removal.hpp"
#include "meshloom/image/topology.hpp"
#include "support/mask_shapes.hpp"

using namespace meshloom;
using namespace meshloom::image;
using meshloom::test::Mask;

namespace {

// A U of two 4 x 4 bars along i (j = 3..6 and j = 13..16) joined at i < 6: a tree. Thin bridges
// (one voxel square) between the bars at the given i make loops.
Mask ladder(std::initializer_list<std::size_t> bridges) {
  Mask m(48, 20, 10);
  m.box({2, 3, 3}, {44, 7, 7}).box({2, 13, 3}, {44, 17, 7}).box({2, 7, 3}, {6, 13, 7});
  for (std::size_t i : bridges) m.box({i, 7, 5}, {i + 1, 13, 6});
  return m;
}

VoxelGeometry geometry(const Mask& m, std::array<double, 3> spacing = {0.4, 0.4, 0.5}) {
  VoxelGeometry g;
  g.size = m.n;
  g.spacing = spacing;
  return g;
}

}  // namespace

TEST(LoopRemoval, CutsEachBridgeWhereItIsThinnest) {
  const Mask m = ladder({22, 36});
  ASSERT_EQ(mask_topology(m.v, m.n).loops, 2u);
  const auto r = remove_loops(m.v, geometry(m), {{40, 4, 4}});
  EXPECT_EQ(r.before.loops, 2u);
  EXPECT_EQ(r.after.loops, 0u);
  EXPECT_EQ(r.after.components, 1u);
  EXPECT_EQ(r.after.cavities, 0u);
  ASSERT_EQ(r.loops.size(), 2u);
  for (const auto& c : r.loops) {
    EXPECT_FALSE(c.kept);
    EXPECT_TRUE(c.cut_voxel[0] == 22 || c.cut_voxel[0] == 36) << c.cut_voxel[0];
    EXPECT_GE(c.cut_voxel[1], 7u);
    EXPECT_LT(c.cut_voxel[1], 13u);
    EXPECT_LE(c.cut_voxels, 2u);                    // a bridge is one voxel thick
    EXPECT_NEAR(c.cut_area_mm2, 0.4 * 0.5, 0.25);   // one voxel face across the bridge
    EXPECT_GT(c.ostium_distance_mm, 0.0);
    EXPECT_GT(c.length_mm, 2 * 6 * 0.4);
  }
  EXPECT_NE(r.loops[0].cut_voxel[0], r.loops[1].cut_voxel[0]);
  // Only bridge voxels were removed: the bars are intact.
  std::size_t removed = 0;
  for (std::size_t q = 0; q < m.v.size(); ++q) {
    EXPECT_LE(r.mask[q], m.v[q]);
    removed += m.v[q] - r.mask[q];
  }
  EXPECT_LE(removed, 2u * 6);
  const Mask tree = ladder({});
  for (std::size_t q = 0; q < m.v.size(); ++q)
    if (tree.v[q]) {
      EXPECT_EQ(r.mask[q], 1);
    }
}

TEST(LoopRemoval, TreeIsUnchanged) {
  const Mask m = ladder({});
  const auto r = remove_loops(m.v, geometry(m), {{40, 4, 4}});
  EXPECT_EQ(r.mask, m.v);
  EXPECT_TRUE(r.loops.empty());
  EXPECT_EQ(r.rounds, 0u);
  EXPECT_TRUE(r.skeleton.empty());
  LoopRemovalOptions with_skeleton;
  with_skeleton.skeleton = true;
  const auto s = remove_loops(m.v, geometry(m), {{40, 4, 4}}, with_skeleton);
  EXPECT_EQ(s.mask, m.v);
  EXPECT_EQ(mask_topology(s.skeleton, m.n).components, 1u);
}

TEST(LoopRemoval, RingIsCutOppositeTheSeedOrKept) {
  Mask ring(40, 40, 14);
  ring.torus(19.5, 19.3, 6.6, 13.0, 3.6);
  const VoxelIndex seed{33, 19, 7};  // on the ring at angle 0
  ASSERT_EQ(ring.at(seed[0], seed[1], seed[2]), 1);
  const auto cut = remove_loops(ring.v, geometry(ring, {0.5, 0.5, 0.5}), {seed});
  ASSERT_EQ(cut.loops.size(), 1u);
  EXPECT_EQ(cut.after.loops, 0u);
  EXPECT_EQ(cut.after.components, 1u);
  // Every cross-section of a ring is alike, so the cut goes farthest along it: opposite the seed.
  const auto& v = cut.loops[0].cut_voxel;
  EXPECT_LT(double(v[0]), 19.5 - 9.0);
  EXPECT_NEAR(cut.loops[0].ostium_distance_mm, M_PI * 13.0 * 0.5, 0.35 * M_PI * 13.0 * 0.5);
  EXPECT_NEAR(cut.loops[0].cut_area_mm2, M_PI * 3.6 * 3.6 * 0.25, 0.4 * M_PI * 3.6 * 3.6 * 0.25);

  LoopRemovalOptions keep_all;
  keep_all.keep_all_rings = true;
  const auto kept = remove_loops(ring.v, geometry(ring), {seed}, keep_all);
  EXPECT_EQ(kept.mask, ring.v);
  ASSERT_EQ(kept.loops.size(), 1u);
  EXPECT_TRUE(kept.loops[0].kept);
  EXPECT_EQ(kept.after.loops, 1u);

  LoopRemovalOptions keep_one;
  keep_one.keep_rings = {{6, 19, 7}};
  const auto one = remove_loops(ring.v, geometry(ring), {seed}, keep_one);
  EXPECT_EQ(one.mask, ring.v);
  EXPECT_EQ(one.after.loops, 1u);
}

TEST(LoopRemoval, CleansUpOtherComponentsAndCavities) {
  Mask m = ladder({});
  m.box({20, 0, 0}, {24, 2, 2});  // a detached blob
  const auto r = remove_loops(m.v, geometry(m), {{40, 4, 4}});
  EXPECT_EQ(r.detached_voxels, 4u * 2 * 2);
  EXPECT_EQ(r.after.components, 1u);
  Mask shell(16, 16, 16);  // a hollow box: its cavity is filled
  shell.box({2, 2, 2}, {12, 12, 12}).box({5, 5, 5}, {8, 8, 8}, 0);
  const auto filled = remove_loops(shell.v, geometry(shell), {{2, 2, 2}});
  EXPECT_EQ(filled.cavities_filled, 27u);
  EXPECT_EQ(filled.after.cavities, 0u);
}

TEST(LoopRemoval, BadInput) {
  const Mask m = ladder({22});
  const auto g = geometry(m);
  Mask empty(8, 8, 8);
  EXPECT_THROW(remove_loops(empty.v, geometry(empty), {{1, 1, 1}}), InputError);
  EXPECT_THROW(remove_loops(m.v, g, {{48, 4, 4}}), InputError);   // outside the volume
  EXPECT_THROW(remove_loops(m.v, g, {{0, 0, 0}}), InputError);    // a background voxel
  EXPECT_THROW(remove_loops(m.v, g, {}), InputError);
  Mask two = m;
  two.at(40, 4, 4) = 2;
  EXPECT_THROW(remove_loops(two.v, g, {{40, 4, 4}}), InputError);  // not binary
  auto bad = g;
  bad.spacing[1] = 0;
  EXPECT_THROW(remove_loops(m.v, bad, {{40, 4, 4}}), InputError);
  LoopRemovalOptions far;
  far.keep_rings = {{100, 0, 0}};
  EXPECT_THROW(remove_loops(m.v, g, {{40, 4, 4}}, far), InputError);
  EXPECT_THROW(remove_loops(m.v, g, {{40, 4, 4}}, {}, [](double, const std::string&) { return false; }), Cancelled);
}
