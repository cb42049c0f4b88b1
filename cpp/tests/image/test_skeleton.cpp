#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "meshloom/errors.hpp"
#include "meshloom/image/skeleton.hpp"
#include "meshloom/image/topology.hpp"
#include "support/mask_shapes.hpp"

using namespace meshloom;
using namespace meshloom::image;
using meshloom::test::Mask;

namespace {

constexpr std::uint32_t bit(int di, int dj, int dk) { return 1u << ((di + 1) + 3 * (dj + 1) + 9 * (dk + 1)); }

// A 5 x 5 x 5 mask holding a neighbourhood in its centre 3 x 3 x 3 block (centre set or not).
Mask embed(std::uint32_t bits, bool centre) {
  Mask m(5, 5, 5);
  for (int n = 0; n < 27; ++n)
    if ((bits >> n) & 1) m.at(std::size_t(1 + n % 3), std::size_t(1 + (n / 3) % 3), std::size_t(1 + n / 9)) = 1;
  m.at(2, 2, 2) = centre ? 1 : 0;
  return m;
}

}  // namespace

TEST(Skeleton, SimplePointsOfKnownNeighbourhoods) {
  EXPECT_FALSE(is_simple_point(0));                   // isolated: deleting it removes a component
  EXPECT_TRUE(is_simple_point(bit(1, 0, 0)));         // a curve end
  EXPECT_FALSE(is_simple_point(bit(-1, 0, 0) | bit(1, 0, 0)));  // inside a curve: would cut it
  EXPECT_FALSE(is_simple_point(0x7FFFFFFu));          // interior: would open a cavity
  std::uint32_t sheet = 0;                            // inside a one-voxel sheet: would punch a hole
  for (int di = -1; di <= 1; ++di)
    for (int dj = -1; dj <= 1; ++dj) sheet |= bit(di, dj, 0);
  EXPECT_FALSE(is_simple_point(sheet));
  EXPECT_TRUE(is_simple_point(sheet & ~(bit(1, -1, 0) | bit(1, 0, 0) | bit(1, 1, 0))));  // the sheet's edge
  EXPECT_TRUE(is_simple_point(bit(1, 0, 0) | bit(0, 1, 0) | bit(1, 1, 0)));  // a corner of a filled square
  EXPECT_FALSE(is_simple_point(bit(1, 0, 0) | bit(0, 1, 0)));  // an L's corner: the square is open
  EXPECT_TRUE(is_simple_point(bit(1, 0, 0) | bit(1, 1, 1)));  // still a curve end: corners do not connect
}

TEST(Skeleton, DeletingASimplePointKeepsTheTopology) {
  std::mt19937 rng(7);
  int simple = 0, changed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::uint32_t bits = 0;
    const int density = 30 + int(rng() % 60);
    for (int n = 0; n < 27; ++n)
      if (int(rng() % 100) < density) bits |= 1u << n;
    bits &= ~(1u << 13);
    const auto with = mask_topology(embed(bits, true).v, {5, 5, 5});
    const auto without = mask_topology(embed(bits, false).v, {5, 5, 5});
    const bool same = with.components == without.components && with.loops == without.loops &&
                      with.cavities == without.cavities;
    if (is_simple_point(bits)) {
      ++simple;
      EXPECT_TRUE(same) << "neighbourhood " << bits;
    }
    changed += !same;
  }
  EXPECT_GT(simple, 100);
  EXPECT_GT(changed, 100);
}

TEST(Skeleton, TubeThinsToItsAxis) {
  Mask tube(40, 15, 15);
  for (std::size_t k = 0; k < 15; ++k)
    for (std::size_t j = 0; j < 15; ++j)
      for (std::size_t i = 3; i < 37; ++i)
        if ((double(j) - 7.2) * (double(j) - 7.2) + (double(k) - 6.9) * (double(k) - 6.9) <= 16.0) tube.at(i, j, k) = 1;
  const auto s = skeletonize(tube.v, tube.n);
  const auto t = mask_topology(s, tube.n);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.loops, 0u);
  std::size_t count = 0;
  for (std::size_t q = 0; q < s.size(); ++q) {
    if (!s[q]) continue;
    ++count;
    EXPECT_TRUE(tube.v[q]);
    const double j = double((q / 40) % 15), k = double(q / (40 * 15));
    EXPECT_LE(std::hypot(j - 7.2, k - 6.9), 1.5);
  }
  EXPECT_GE(count, 25u);  // most of the tube's length
  EXPECT_LE(count, 50u);  // and about one voxel per step
}

TEST(Skeleton, KeepsTheLoopsOfRingsAndFrames) {
  Mask torus(34, 34, 14);
  torus.torus(16.5, 16.3, 6.6, 11.0, 4.1);
  const auto s = skeletonize(torus.v, torus.n);
  const auto t = mask_topology(s, torus.n);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.loops, 1u);
  EXPECT_LT(t.voxels, torus.count() / 10);
  for (std::size_t q = 0; q < s.size(); ++q) {
    if (!s[q]) continue;
    const double i = double(q % 34) - 16.5, j = double((q / 34) % 34) - 16.3, k = double(q / (34 * 34)) - 6.6;
    EXPECT_LE(std::hypot(std::hypot(i, j) - 11.0, k), 2.0);  // near the centre circle
  }
  Mask frames(24, 12, 6);
  frames.box({1, 1, 1}, {11, 11, 4}).box({4, 4, 0}, {8, 8, 6}, 0);
  frames.box({12, 1, 1}, {22, 11, 4}).box({15, 4, 0}, {19, 8, 6}, 0).box({10, 5, 2}, {13, 7, 3});
  EXPECT_EQ(mask_topology(skeletonize(frames.v, frames.n), frames.n).loops, 2u);
  Mask solid(10, 10, 10);
  solid.box({1, 1, 1}, {9, 9, 9});
  const auto one = mask_topology(skeletonize(solid.v, solid.n), solid.n);
  EXPECT_EQ(one.components, 1u);
  EXPECT_EQ(one.loops + one.cavities, 0u);
}

TEST(Skeleton, EmptyAndBadInput) {
  Mask empty(4, 5, 6);
  EXPECT_EQ(skeletonize(empty.v, empty.n), empty.v);
  EXPECT_THROW(skeletonize(empty.v, {4, 5, 7}), InputError);
  EXPECT_THROW(skeletonize({}, {0, 1, 1}), InputError);
}

TEST(Skeleton, ReportsProgressAndStops) {
  Mask solid(30, 30, 30);
  solid.box({2, 2, 2}, {28, 28, 28});
  double last = 0;
  skeletonize(solid.v, solid.n, [&](double f, const std::string&) { last = f; return true; });
  EXPECT_EQ(last, 1.0);
  EXPECT_THROW(skeletonize(solid.v, solid.n, [](double, const std::string&) { return false; }), Cancelled);
}
