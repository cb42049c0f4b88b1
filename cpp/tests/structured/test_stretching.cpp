#include <gtest/gtest.h>

#include <cmath>

#include "meshloom/errors.hpp"
#include "meshloom/structured/stretching.hpp"

using namespace meshloom;
using namespace meshloom::structured;

TEST(Stretching, ExponentialMatchesEquation331) {
  const double L = 2.0, s = -5.0;
  const std::size_t N = 10;
  const auto d = exponential(L, N, s);
  ASSERT_EQ(d.size(), N + 1);
  for (std::size_t i = 0; i <= N; ++i)
    EXPECT_NEAR(d[i], L * (1 - std::exp(s * double(i) / N)) / (1 - std::exp(s)), 1e-14);
  // Negative s: spacings shrink toward i = N.
  EXPECT_GT(d[1] - d[0], d[N] - d[N - 1]);
  const auto flat = exponential(1.0, 4, 0.0);
  EXPECT_NEAR(flat[1], 0.25, 1e-15);
}

TEST(Stretching, GeometricMeetsFirstSpacing) {
  const auto s = geometric(41, 1e-3, 2.0);
  EXPECT_NEAR((s[1] - s[0]) * 2.0, 1e-3, 1e-12);
  const double r = geometric_ratio(41, 1e-3, 2.0);
  for (std::size_t i = 2; i < s.size(); ++i) EXPECT_NEAR((s[i] - s[i - 1]) / (s[i - 1] - s[i - 2]), r, 1e-9);
  EXPECT_THROW(geometric(10, 2.5, 2.0), InputError);
  EXPECT_THROW(geometric(10, -1, 2.0), InputError);
}

TEST(Stretching, TanhMeetsSpacingsExactly) {
  const auto a = tanh_one_sided(60, 1e-4, 1.0);
  EXPECT_NEAR(a[1], 1e-4, 1e-12);
  const auto coarse = tanh_one_sided(10, 0.3, 1.0);  // first cell larger than uniform
  EXPECT_NEAR(coarse[1], 0.3, 1e-10);
  const auto b = tanh_two_sided(80, 1e-3, 5e-3, 2.0);
  EXPECT_NEAR((b[1] - b[0]) * 2.0, 1e-3, 1e-9);
  EXPECT_NEAR((b[79] - b[78]) * 2.0, 5e-3, 1e-9);
  for (std::size_t i = 1; i < b.size(); ++i) EXPECT_GT(b[i], b[i - 1]);
}

TEST(Stretching, InfeasibleCombinationsAreNamed) {
  try {
    tanh_two_sided(20, 0.6, 0.5, 1.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("first_spacing"), std::string::npos);
  }
  EXPECT_THROW(validate_distribution({0.0, 0.5, 0.4, 1.0}, "d"), InputError);
  EXPECT_THROW(validate_distribution({0.0, 0.5, 0.9}, "d"), InputError);
}

TEST(Stretching, RampedTanhGrowsFromTheFirstSpacingByAtMostTheRatio) {
  const double first = 1e-5, growth = 1.2, blend = 3e-3, last = 1.5e-3, length = 1.0;
  const std::size_t n = 126;
  const auto s = ramped_tanh(n, first, growth, blend, last, length);
  ASSERT_EQ(s.size(), n);
  const std::size_t m = ramp_cells(first, growth, blend);
  EXPECT_EQ(m, 32u);  // 1.2^31 = 285 < 300 <= 1.2^32
  std::vector<double> h(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = (s[i + 1] - s[i]) * length;
  EXPECT_NEAR(h[0], first, 1e-12 * first);
  EXPECT_NEAR(h[m], blend, 1e-6 * blend);  // the tanh's first spacing
  EXPECT_NEAR(h.back(), last, 1e-6 * last);
  const double r = std::pow(blend / first, 1.0 / double(m));
  EXPECT_LE(r, growth);
  for (std::size_t i = 1; i <= m; ++i) EXPECT_NEAR(h[i] / h[i - 1], r, 1e-6) << i;
  for (std::size_t i = 1; i < h.size(); ++i) {
    EXPECT_GT(h[i], 0);
    EXPECT_LE(std::max(h[i] / h[i - 1], h[i - 1] / h[i]), growth * (1 + 1e-9)) << i;
  }
  // An exact power stays at that many cells.
  EXPECT_EQ(ramp_cells(1.0, 2.0, 8.0), 3u);
  // No ramp when the first spacing is already at the blend spacing: the tanh itself.
  EXPECT_EQ(ramped_tanh(40, 0.02, 1.2, 0.01, 0.01, 1.0), tanh_two_sided(40, 0.02, 0.01, 1.0));
}

TEST(Stretching, RampedTanhRejectsBadRatiosAndRampsThatDoNotFit) {
  for (double g : {1.0, 0.9, -1.2, std::nan(""), double(INFINITY)})
    EXPECT_THROW(ramped_tanh(100, 1e-5, g, 1e-2, 1e-2, 1.0), InputError) << g;
  EXPECT_THROW(ramped_tanh(100, 1e-5, 1.2, 0.0, 1e-2, 1.0), InputError);
  try {  // 38 ramp cells leave 2 of 40 points
    ramped_tanh(40, 1e-5, 1.2, 1e-2, 1e-2, 1.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("takes 38 cells"), std::string::npos) << e.what();
  }
}
