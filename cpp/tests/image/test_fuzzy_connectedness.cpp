#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "meshloom/errors.hpp"
#include "meshloom/image/fuzzy_connectedness.hpp"

using namespace meshloom;
using namespace meshloom::image;

namespace {

// Two bright bars along i (value 1, background 0) joined by a dim bridge of value `bridge`.
struct Bars {
  VoxelGeometry g;
  std::vector<float> values;
  std::size_t at(std::size_t i, std::size_t j, std::size_t k) const { return i + g.size[0] * (j + g.size[1] * k); }
};

Bars bars(float bridge) {
  Bars b;
  b.g.size = {20, 12, 5};
  b.values.assign(20 * 12 * 5, 0.0f);
  for (std::size_t i = 2; i < 18; ++i) b.values[b.at(i, 3, 2)] = b.values[b.at(i, 8, 2)] = 1.0f;
  for (std::size_t j = 4; j < 8; ++j) b.values[b.at(10, j, 2)] = bridge;
  return b;
}

}  // namespace

TEST(FuzzyConnectedness, AffinityIsOneOnTheObjectAndFallsWithStepsAndDistanceFromTheMean) {
  const FuzzyAffinity a{1.0, 0.2, 0.3};
  EXPECT_DOUBLE_EQ(fuzzy_affinity(1.0, 1.0, a), 1.0);
  EXPECT_DOUBLE_EQ(fuzzy_affinity(0.7, 0.9, a), fuzzy_affinity(0.9, 0.7, a));  // symmetric
  EXPECT_LT(fuzzy_affinity(0.8, 0.8, a), 1.0);
  EXPECT_LT(fuzzy_affinity(0.6, 1.0, a), fuzzy_affinity(0.8, 0.8, a));  // same pair mean, a step
  EXPECT_NEAR(fuzzy_affinity(0.8, 0.8, a), std::exp(-0.5), 1e-12);      // one sigma off the mean
  EXPECT_THROW(fuzzy_affinity(1.0, 1.0, {1.0, 0.0, 0.3}), InputError);
  EXPECT_THROW(fuzzy_affinity(1.0, 1.0, {1.0, 0.2, -1.0}), InputError);
  EXPECT_THROW(fuzzy_affinity(std::nan(""), 1.0, a), InputError);
}

TEST(FuzzyConnectedness, StrengthIsTheWeakestLinkOfTheBestPath) {
  const FuzzyAffinity a{1.0, 0.25, 1.0};
  for (float bridge : {0.9f, 0.5f}) {
    const Bars b = bars(bridge);
    const auto s = fuzzy_connectedness(b.values.data(), b.g, {{2, 3, 2}}, a);
    ASSERT_EQ(s.size(), b.values.size());
    EXPECT_FLOAT_EQ(s[b.at(2, 3, 2)], 1.0f);  // the seed
    EXPECT_FLOAT_EQ(s[b.at(17, 3, 2)], 1.0f);  // a uniform object path is perfectly connected
    // The other bar is reached over the bridge: its weakest affinity is between the bar and the bridge.
    const float through = float(std::min(fuzzy_affinity(1.0, bridge, a), fuzzy_affinity(bridge, bridge, a)));
    EXPECT_NEAR(s[b.at(17, 8, 2)], through, 1e-6) << bridge;
    for (float v : s) EXPECT_TRUE(v >= 0 && v <= 1);
  }
  // With a floor above the bridge's strength the other bar is never visited.
  const Bars b = bars(0.5f);
  const auto s = fuzzy_connectedness(b.values.data(), b.g, {{2, 3, 2}}, a, 0.5);
  EXPECT_EQ(s[b.at(17, 8, 2)], 0.0f);
  EXPECT_FLOAT_EQ(s[b.at(17, 3, 2)], 1.0f);
  for (float v : s) EXPECT_TRUE(v == 0 || v >= 0.5f);
}

TEST(FuzzyConnectedness, TypesAgreeAndBadInputIsAnInputError) {
  const Bars b = bars(0.9f);
  std::vector<double> d(b.values.begin(), b.values.end());
  const FuzzyAffinity a{1.0, 0.25, 1.0};
  EXPECT_EQ(fuzzy_connectedness(d.data(), b.g, {{2, 3, 2}}, a), fuzzy_connectedness(b.values.data(), b.g, {{2, 3, 2}}, a));
  std::vector<std::uint8_t> u(b.values.size());
  for (std::size_t q = 0; q < u.size(); ++q) u[q] = std::uint8_t(200 * b.values[q]);
  EXPECT_FLOAT_EQ(fuzzy_connectedness(u.data(), b.g, {{2, 3, 2}}, {200.0, 50.0, 200.0})[b.at(17, 3, 2)], 1.0f);
  EXPECT_THROW(fuzzy_connectedness(b.values.data(), b.g, {}, a), InputError);
  EXPECT_THROW(fuzzy_connectedness(b.values.data(), b.g, {{20, 3, 2}}, a), InputError);
  EXPECT_THROW(fuzzy_connectedness(b.values.data(), b.g, {{2, 3, 2}}, a, 1.5), InputError);
  EXPECT_THROW(fuzzy_connectedness(b.values.data(), b.g, {{2, 3, 2}}, {1.0, 0.0, 1.0}), InputError);
  std::vector<float> bad = b.values;
  bad[7] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(fuzzy_connectedness(bad.data(), b.g, {{2, 3, 2}}, a), InputError);
  VoxelGeometry empty;
  EXPECT_THROW(fuzzy_connectedness(b.values.data(), empty, {{0, 0, 0}}, a), InputError);
}
