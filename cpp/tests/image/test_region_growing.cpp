#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "meshloom/errors.hpp"
#include "meshloom/image/marching_tetrahedra.hpp"
#include "meshloom/image/region_growing.hpp"

using namespace meshloom;
using namespace meshloom::image;

namespace {

struct Grid {
  VoxelGeometry g;
  std::vector<float> v;
  Grid(std::size_t nx, std::size_t ny, std::size_t nz) : v(nx * ny * nz, 0.0f) { g.size = {nx, ny, nz}; }
  float& at(std::size_t i, std::size_t j, std::size_t k) { return v[i + g.size[0] * (j + g.size[1] * k)]; }
  void box(std::array<std::size_t, 3> lo, std::array<std::size_t, 3> hi, float value = 100.0f) {
    for (std::size_t k = lo[2]; k < hi[2]; ++k)
      for (std::size_t j = lo[1]; j < hi[1]; ++j)
        for (std::size_t i = lo[0]; i < hi[0]; ++i) at(i, j, k) = value;
  }
};

int find(std::vector<int>& p, int x) {
  while (p[x] != x) x = p[x] = p[p[x]];
  return x;
}

// 6-connected components of a 0/1 mask.
int face_components(const std::vector<std::uint8_t>& m, const VoxelIndex& n) {
  std::vector<int> p(m.size());
  std::iota(p.begin(), p.end(), 0);
  const std::size_t step[3] = {1, n[0], n[0] * n[1]};
  for (std::size_t k = 0; k < n[2]; ++k)
    for (std::size_t j = 0; j < n[1]; ++j)
      for (std::size_t i = 0; i < n[0]; ++i) {
        const std::size_t q = i + n[0] * (j + n[1] * k), ijk[3] = {i, j, k};
        if (!m[q]) continue;
        for (int a = 0; a < 3; ++a)
          if (ijk[a] + 1 < n[a] && m[q + step[a]]) p[find(p, int(q))] = find(p, int(q + step[a]));
      }
  int c = 0;
  for (std::size_t q = 0; q < m.size(); ++q) c += m[q] && find(p, int(q)) == int(q);
  return c;
}

// Components of a 0/1 mask joined along the edges of the Freudenthal split: faces, the face
// diagonals +(1,1,0), +(1,0,1), +(0,1,1) and the main diagonal +(1,1,1).
int split_components(const std::vector<std::uint8_t>& m, const VoxelIndex& n) {
  std::vector<int> p(m.size());
  std::iota(p.begin(), p.end(), 0);
  const int links[7][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  for (std::size_t k = 0; k < n[2]; ++k)
    for (std::size_t j = 0; j < n[1]; ++j)
      for (std::size_t i = 0; i < n[0]; ++i) {
        const std::size_t q = i + n[0] * (j + n[1] * k);
        if (!m[q]) continue;
        for (const auto& d : links) {
          if (i + d[0] >= n[0] || j + d[1] >= n[1] || k + d[2] >= n[2]) continue;
          const std::size_t r = i + d[0] + n[0] * (j + d[1] + n[1] * (k + d[2]));
          if (m[r]) p[find(p, int(q))] = find(p, int(r));
        }
      }
  int c = 0;
  for (std::size_t q = 0; q < m.size(); ++q) c += m[q] && find(p, int(q)) == int(q);
  return c;
}

// Components of the Marching Tetrahedra surface of the mask (triangles sharing a vertex).
int surface_components(const std::vector<std::uint8_t>& m, const VoxelIndex& n) {
  VoxelGeometry g;
  g.size = n;
  const TriangleSurface s = marching_tetrahedra(m.data(), g, 0.5);
  std::vector<int> p(s.points.size());
  std::iota(p.begin(), p.end(), 0);
  for (const auto& t : s.triangles) {
    p[find(p, int(t[0]))] = find(p, int(t[1]));
    p[find(p, int(t[1]))] = find(p, int(t[2]));
  }
  int c = 0;
  for (std::size_t q = 0; q < p.size(); ++q) c += find(p, int(q)) == int(q);
  return c;
}

int count(const std::vector<std::uint8_t>& m) { return int(std::accumulate(m.begin(), m.end(), 0)); }

}  // namespace

TEST(RegionGrowing, GrowsOnlyTheSeedsFaceComponent) {
  Grid v(20, 16, 12);
  v.box({2, 2, 2}, {8, 7, 6});
  v.box({12, 2, 2}, {18, 10, 9}, 50.0f);
  const auto m = connected_threshold(v.v.data(), v.g, {{3, 3, 3}}, 40.0, 200.0);
  EXPECT_EQ(count(m), 6 * 5 * 4);
  EXPECT_EQ(m[3 + 20 * (3 + 16 * 3)], 1);
  EXPECT_EQ(m[13 + 20 * (3 + 16 * 3)], 0);
  // A seed in each box grows both; a range that excludes the second box's value refuses its seed.
  const auto both = connected_threshold(v.v.data(), v.g, {{3, 3, 3}, {13, 3, 3}}, 40.0, 200.0);
  EXPECT_EQ(count(both), 6 * 5 * 4 + 6 * 8 * 7);
  EXPECT_THROW(connected_threshold(v.v.data(), v.g, {{13, 3, 3}}, 60.0, 200.0), InputError);
}

TEST(RegionGrowing, EdgeAndCornerContactsDoNotJoin) {
  // Two cubes that touch along an edge (face diagonal) and a third that touches the second by a
  // corner (main diagonal); one seed grows through faces only.
  Grid v(20, 20, 20);
  v.box({2, 2, 2}, {6, 6, 6});
  v.box({6, 6, 2}, {10, 10, 6});
  v.box({10, 10, 6}, {14, 14, 10});
  EXPECT_EQ(count(connected_threshold(v.v.data(), v.g, {{3, 3, 3}}, 50.0, 150.0)), 64);
  // With a seed in each, the post-check cuts the contacts so that the surface splits as the mask does.
  const auto m = connected_threshold(v.v.data(), v.g, {{3, 3, 3}, {8, 8, 3}, {12, 12, 8}}, 50.0, 150.0);
  EXPECT_EQ(face_components(m, v.g.size), 3);
  EXPECT_EQ(surface_components(m, v.g.size), 3);
  EXPECT_GE(count(m), 3 * 64 - 5);  // only the voxels at the contacts (4 along the edge, 1 corner)
  std::vector<std::uint8_t> raw(v.v.size());
  for (std::size_t q = 0; q < raw.size(); ++q) raw[q] = v.v[q] > 50;
  EXPECT_EQ(surface_components(raw, v.g.size), 1);  // what Marching Tetrahedra would have joined
}

TEST(RegionGrowing, OverloadsAgree) {
  Grid v(12, 10, 9);
  std::mt19937 rng(4);
  for (auto& x : v.v) x = float(rng() % 200);
  std::vector<double> d(v.v.begin(), v.v.end());
  std::vector<std::uint8_t> u(v.v.begin(), v.v.end());
  const float seed = v.at(5, 5, 5);
  const auto a = connected_threshold(v.v.data(), v.g, {{5, 5, 5}}, seed - 60, seed + 60);
  EXPECT_EQ(a, connected_threshold(d.data(), v.g, {{5, 5, 5}}, seed - 60, seed + 60));
  EXPECT_EQ(a, connected_threshold(u.data(), v.g, {{5, 5, 5}}, seed - 60, seed + 60));
  EXPECT_EQ(face_components(a, v.g.size), 1);
  EXPECT_EQ(split_components(a, v.g.size), 1);
  for (std::size_t q = 0; q < a.size(); ++q)
    if (a[q]) EXPECT_LE(std::abs(v.v[q] - seed), 60.0f);
}

TEST(RegionGrowing, PostCheckOnRandomMasks) {
  for (unsigned trial = 0; trial < 5; ++trial) {
    const VoxelIndex n = {14, 13, 12};
    std::vector<std::uint8_t> m(n[0] * n[1] * n[2]);
    std::mt19937 rng(trial);
    for (auto& x : m) x = rng() % 100 < 25;
    std::vector<std::uint8_t> before = m;
    const std::size_t changed = remove_diagonal_contacts(m, n);
    std::size_t diff = 0;
    for (std::size_t q = 0; q < m.size(); ++q) {
      diff += m[q] != before[q];
      EXPECT_LE(m[q], before[q]);  // without voxels to keep, the post-check only removes
    }
    EXPECT_EQ(diff, changed);
    EXPECT_GT(changed, 0u);
    // Random masks have cavities, which add surface components; the object's own connectivity under
    // the links of the tetrahedral split is what must match its face connectivity.
    EXPECT_EQ(split_components(m, n), face_components(m, n)) << "trial " << trial;
    EXPECT_LT(split_components(before, n), face_components(before, n));
  }
}

TEST(RegionGrowing, PostCheckFillsBetweenKeptVoxels) {
  const VoxelIndex n = {4, 4, 4};
  std::vector<std::uint8_t> m(64, 0);
  m[1 + 4 * (1 + 4 * 1)] = 1;
  m[2 + 4 * (2 + 4 * 2)] = 1;  // corner contact
  std::vector<std::uint8_t> cut = m;
  EXPECT_EQ(remove_diagonal_contacts(cut, n), 1u);
  EXPECT_EQ(count(cut), 1);
  EXPECT_EQ(remove_diagonal_contacts(m, n, {{1, 1, 1}, {2, 2, 2}}), 2u);
  EXPECT_EQ(count(m), 4);
  EXPECT_EQ(face_components(m, n), 1);
  EXPECT_EQ(surface_components(m, n), 1);
  std::vector<std::uint8_t> wrong(10);
  EXPECT_THROW(remove_diagonal_contacts(wrong, n), InputError);
  EXPECT_THROW(remove_diagonal_contacts(m, n, {{4, 0, 0}}), InputError);
  EXPECT_THROW(remove_diagonal_contacts(m, {0, 4, 4}), InputError);
}

TEST(RegionGrowing, BadInput) {
  Grid v(8, 8, 8);
  v.box({2, 2, 2}, {6, 6, 6});
  auto grow = [&](std::vector<VoxelIndex> seeds, double lo, double hi) {
    return connected_threshold(v.v.data(), v.g, seeds, lo, hi);
  };
  EXPECT_THROW(grow({{8, 0, 0}}, 50, 150), InputError);          // seed outside
  EXPECT_THROW(grow({{0, 0, 0}}, 50, 150), InputError);          // seed below the threshold: empty
  EXPECT_THROW(grow({{3, 3, 3}}, -10, 150), InputError);         // the whole volume
  EXPECT_THROW(grow({}, 50, 150), InputError);                   // no seed
  EXPECT_THROW(grow({{3, 3, 3}}, 150, 50), InputError);          // lower > upper
  EXPECT_THROW(grow({{3, 3, 3}}, std::nan(""), 50), InputError);
  try {
    grow({{9, 1, 2}}, 50, 150);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("8 x 8 x 8"), std::string::npos) << e.what();
  }
  v.at(1, 1, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(grow({{3, 3, 3}}, 50, 150), InputError);
  VoxelGeometry empty;
  empty.size = {0, 8, 8};
  EXPECT_THROW(connected_threshold(v.v.data(), empty, {{0, 0, 0}}, 0, 1), InputError);
}

TEST(RegionGrowing, ProgressAndCancel) {
  Grid v(30, 30, 30);
  v.box({1, 1, 1}, {29, 29, 29});
  int calls = 0;
  double last = 0;
  connected_threshold(v.v.data(), v.g, {{5, 5, 5}}, 50, 150, [&](double f, const std::string&) {
    ++calls, last = f;
    return true;
  });
  EXPECT_GT(calls, 10);
  EXPECT_DOUBLE_EQ(last, 1.0);
  EXPECT_THROW(connected_threshold(v.v.data(), v.g, {{5, 5, 5}}, 50, 150,
                                   [](double, const std::string&) { return false; }),
               Cancelled);
}
