// The segment table, the branch-point angles and the reconstruction (meshloom/centerline/reconstruct.hpp)
// on trees with exact geometry: tubes, frusta, an arc, Y bifurcations, a trifurcation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "centerline/blockwise_contour.hpp"
#include "centerline/tube_primitives.hpp"
#include "meshloom/centerline/reconstruct.hpp"
#include "meshloom/errors.hpp"

using namespace meshloom;
using namespace meshloom::centerline;

namespace {

constexpr double kPi = 3.14159265358979323846;

Point along(const Point& from, const Point& dir, double s) {
  return {from[0] + s * dir[0], from[1] + s * dir[1], from[2] + s * dir[2]};
}

// Appends a branch of `count` pieces from `from` along unit `dir` for `length`, radius r0 to r1
// (linear); it starts at point `start` (a branch point, or -1 for a new first point).
std::int64_t add_straight(CenterlineTree& t, std::int64_t start, const Point& from, const Point& dir, double length,
                          std::size_t count, double r0, double r1, std::int64_t parent) {
  std::vector<std::int64_t> run;
  if (start < 0) {
    run.push_back(std::int64_t(t.points.size()));
    t.points.push_back(from);
    t.radius.push_back(r0);
  } else {
    run.push_back(start);
  }
  for (std::size_t k = 1; k <= count; ++k) {
    const double s = double(k) / double(count);
    run.push_back(std::int64_t(t.points.size()));
    t.points.push_back(along(from, dir, s * length));
    t.radius.push_back(r0 + s * (r1 - r0));
  }
  t.branches.push_back(run);
  t.parent.push_back(parent);
  return run.back();
}

CenterlineTree tube(double length, double r, std::size_t pieces, double r_end = -1) {
  CenterlineTree t;
  add_straight(t, -1, {0, 0, 0}, {1, 0, 0}, length, pieces, r, r_end < 0 ? r : r_end, -1);
  return t;
}

Point unit_in_plane(double degrees) { return {std::cos(degrees * kPi / 180), std::sin(degrees * kPi / 180), 0}; }

// A planar symmetric Y: parent along +x to the origin, daughters at +-angle/2 from x.
CenterlineTree y_tree(double angle, double arm = 20, std::size_t pieces = 20, double r = 1, double rd = 1) {
  CenterlineTree t;
  const auto bp = add_straight(t, -1, {-arm, 0, 0}, {1, 0, 0}, arm, pieces, r, r, -1);
  add_straight(t, bp, {0, 0, 0}, unit_in_plane(angle / 2), arm, pieces, r, rd, 0);
  add_straight(t, bp, {0, 0, 0}, unit_in_plane(-angle / 2), arm, pieces, r, rd, 0);
  return t;
}

struct Checks {
  bool closed = false;    // every edge in exactly two triangles
  bool oriented = false;  // every directed edge once, and its reverse once
  long euler = 0;
  long components = 0;
  double volume = 0;
};

Checks check(const TriangleSurface& s) {
  Checks c;
  std::vector<std::pair<std::int64_t, std::int64_t>> directed;
  for (const auto& t : s.triangles)
    for (int e = 0; e < 3; ++e) directed.emplace_back(t[std::size_t(e)], t[std::size_t((e + 1) % 3)]);
  std::sort(directed.begin(), directed.end());
  c.oriented = std::adjacent_find(directed.begin(), directed.end()) == directed.end();
  for (const auto& [a, b] : directed)
    c.oriented &= std::binary_search(directed.begin(), directed.end(), std::make_pair(b, a));
  std::vector<std::pair<std::int64_t, std::int64_t>> undirected;
  for (const auto& [a, b] : directed) undirected.emplace_back(std::min(a, b), std::max(a, b));
  std::sort(undirected.begin(), undirected.end());
  c.closed = undirected.size() % 2 == 0;
  for (std::size_t e = 0; c.closed && e < undirected.size(); e += 2)
    c.closed = undirected[e] == undirected[e + 1] && (e + 2 == undirected.size() || undirected[e + 2] != undirected[e]);
  std::vector<std::int64_t> label(s.points.size());
  std::iota(label.begin(), label.end(), 0);
  auto find = [&](std::int64_t v) {
    while (label[std::size_t(v)] != v) v = label[std::size_t(v)] = label[std::size_t(label[std::size_t(v)])];
    return v;
  };
  for (const auto& [a, b] : undirected) label[std::size_t(find(a))] = find(b);
  std::vector<bool> used(s.points.size(), false);
  for (const auto& t : s.triangles)
    for (auto v : t) used[std::size_t(v)] = true;
  long vertices = 0;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) ++vertices, c.components += find(std::int64_t(v)) == std::int64_t(v);
  c.euler = vertices - long(undirected.size() / 2) + long(s.triangles.size());
  for (const auto& t : s.triangles) {
    const auto &a = s.points[std::size_t(t[0])], &b = s.points[std::size_t(t[1])], &d = s.points[std::size_t(t[2])];
    c.volume += (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
                 a[2] * (b[0] * d[1] - b[1] * d[0])) / 6;
  }
  return c;
}

void expect_closed_genus_zero(const Reconstruction& r) {
  const auto c = check(r.surface);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.oriented);
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.euler, 2);  // one closed component of genus 0
  EXPECT_GT(c.volume, 0);  // outward
  EXPECT_NEAR(c.volume, r.volume, 1e-9 * r.volume);
}

template <class F>
void expect_input_error(F&& f, const std::string& words) {
  try {
    f();
    FAIL() << "no InputError for: " << words;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(SegmentTable, AStraightTubeIsExact) {
  const double L = 12.5, r = 1.5;
  const auto rows = segment_table(tube(L, r, 7));
  ASSERT_EQ(rows.size(), 1u);
  const auto& s = rows[0];
  EXPECT_EQ(s.branch, 0);
  EXPECT_EQ(s.parent, -1);
  EXPECT_EQ(s.first_point, 0);
  EXPECT_EQ(s.last_point, 7);
  EXPECT_EQ(s.points, 8u);
  EXPECT_NEAR(s.length, L, 1e-12);
  EXPECT_NEAR(s.chord, L, 1e-12);
  EXPECT_NEAR(s.tortuosity, 1.0, 1e-12);
  EXPECT_NEAR(s.mean_radius, r, 1e-12);
  EXPECT_EQ(s.min_radius, r);
  EXPECT_EQ(s.max_radius, r);
  EXPECT_NEAR(s.volume, kPi * r * r * L, 1e-10);
  EXPECT_NEAR(s.lateral_area, 2 * kPi * r * L, 1e-10);
}

TEST(SegmentTable, AFrustumHasTheFrustumFormulasAndKeepsThemWhenSplit) {
  const double h = 8, r1 = 3, r2 = 1;
  const double volume = kPi * h * (r1 * r1 + r1 * r2 + r2 * r2) / 3;
  const double lateral = kPi * (r1 + r2) * std::sqrt(h * h + (r1 - r2) * (r1 - r2));
  for (std::size_t pieces : {1u, 2u, 5u}) {  // a linear taper split into pieces is the same frustum
    const auto s = segment_table(tube(h, r1, pieces, r2))[0];
    EXPECT_NEAR(s.volume, volume, 1e-10 * volume) << pieces;
    EXPECT_NEAR(s.lateral_area, lateral, 1e-10 * lateral) << pieces;
    EXPECT_NEAR(s.mean_radius, (r1 + r2) / 2, 1e-12);
    EXPECT_EQ(s.min_radius, r2);
    EXPECT_EQ(s.max_radius, r1);
  }
}

TEST(SegmentTable, AQuarterArcHasItsTortuosityWithinTheDiscretization) {
  const double R = 10;
  for (std::size_t n : {8u, 32u, 128u}) {
    CenterlineTree t;
    std::vector<std::int64_t> run;
    for (std::size_t k = 0; k <= n; ++k) {
      const double a = kPi / 2 * double(k) / double(n);
      run.push_back(std::int64_t(k));
      t.points.push_back({R * std::cos(a), R * std::sin(a), 0});
      t.radius.push_back(1);
    }
    t.branches = {run};
    t.parent = {-1};
    const auto s = segment_table(t)[0];
    const double exact = (kPi / 2) / std::sqrt(2.0);
    const double chord_error = exact * std::pow(kPi / (4 * double(n)), 2) / 6;  // 1 - sin(x)/x ~ x^2 / 6
    EXPECT_LT(s.tortuosity, exact);  // a chord polygon is shorter than its arc
    EXPECT_NEAR(s.tortuosity, exact, 1.01 * chord_error) << n;
    EXPECT_NEAR(s.chord, R * std::sqrt(2.0), 1e-12);
  }
}

TEST(SegmentTable, AYListsEveryBranchWithItsParent) {
  const auto rows = segment_table(y_tree(60, 10, 5, 2, 1));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].parent, 0);
  EXPECT_EQ(rows[2].parent, 0);
  EXPECT_EQ(rows[1].first_point, rows[0].last_point);
  EXPECT_NEAR(rows[1].length, 10, 1e-12);
  EXPECT_NEAR(rows[1].mean_radius, 1.5, 1e-12);
  EXPECT_NEAR(rows[0].volume, kPi * 4 * 10, 1e-9);
}

TEST(SegmentTable, ABranchOfLengthZeroHasInfiniteTortuosity) {
  CenterlineTree t;
  t.points = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  t.radius = {1, 2, 4};
  t.branches = {{0, 1}, {1, 2}};
  t.parent = {-1, 0};
  const auto s = segment_table(t)[1];
  EXPECT_EQ(s.length, 0);
  EXPECT_TRUE(std::isinf(s.tortuosity));
  EXPECT_NEAR(s.mean_radius, 3, 1e-12);
  EXPECT_EQ(s.volume, 0);
}

TEST(BranchPointAngles, ASymmetricYHasItsConstructionAngles) {
  for (double angle : {30.0, 60.0, 90.0, 120.0}) {
    const auto bps = branch_point_angles(y_tree(angle));
    ASSERT_EQ(bps.size(), 1u);
    const auto& b = bps[0];
    EXPECT_EQ(b.point, 20);
    EXPECT_EQ(b.parent.branch, 0);
    EXPECT_NEAR(b.parent.direction[0], 1, 1e-12);  // arriving along +x
    ASSERT_EQ(b.daughters.size(), 2u);
    ASSERT_EQ(b.daughter_angles.size(), 1u);
    EXPECT_NEAR(b.daughter_angles[0].angle, angle, 1e-6);
    EXPECT_NEAR(b.parent_angles[0], angle / 2, 1e-6);
    EXPECT_NEAR(b.parent_angles[1], angle / 2, 1e-6);
    EXPECT_NEAR(b.fit_from, 1, 1e-12);  // the defaults: 1 to 3 radii of 1 mm
    EXPECT_NEAR(b.fit_to, 3, 1e-12);
    EXPECT_FALSE(b.daughters[0].shortened);
    EXPECT_NEAR(b.daughters[0].direction[1], std::sin(angle / 2 * kPi / 180), 1e-9);  // leaving the branch point
    EXPECT_NEAR(b.radius, 1, 1e-12);
  }
}

TEST(BranchPointAngles, TheFitLeavesOutABendInsideTheJunction) {
  // Daughters that bend toward the branch point over their first 0.8 mm: a fit from 1 radius on
  // sees only the straight part, a fit from 0 sees the bend too.
  CenterlineTree t;
  const auto bp = add_straight(t, -1, {-10, 0, 0}, {1, 0, 0}, 10, 10, 1, 1, -1);
  for (double side : {1.0, -1.0}) {
    const Point kink{0.8, 0.2 * side, 0}, dir = unit_in_plane(30 * side);
    t.points.push_back(kink);
    t.radius.push_back(1);
    const std::int64_t k = std::int64_t(t.points.size() - 1);
    add_straight(t, k, kink, dir, 10, 10, 1, 1, 0);
    t.branches.back().insert(t.branches.back().begin(), bp);
  }
  const auto straight = branch_point_angles(t)[0];
  EXPECT_NEAR(straight.daughter_angles[0].angle, 60, 1e-6);
  const auto with_bend = branch_point_angles(t, {0.0, 3.0})[0];
  EXPECT_GT(std::abs(with_bend.daughter_angles[0].angle - 60), 0.5);
}

TEST(BranchPointAngles, ATrifurcationHasAllThreePairs) {
  CenterlineTree t;
  const auto bp = add_straight(t, -1, {0, 0, -10}, {0, 0, 1}, 10, 10, 1.2, 1.2, -1);
  const double tilt = 40 * kPi / 180;
  std::vector<Point> dirs;
  for (int m = 0; m < 3; ++m) {
    const double phi = 2 * kPi * m / 3 + 0.3 * m * m;  // uneven around the axis
    dirs.push_back({std::sin(tilt) * std::cos(phi), std::sin(tilt) * std::sin(phi), std::cos(tilt)});
    add_straight(t, bp, {0, 0, 0}, dirs.back(), 8, 4, 1.2, 0.8, 0);
  }
  const auto bps = branch_point_angles(t);
  ASSERT_EQ(bps.size(), 1u);
  const auto& b = bps[0];
  ASSERT_EQ(b.daughter_angles.size(), 3u);
  std::size_t pair = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(b.parent_angles[i], 40, 1e-6);
    for (std::size_t j = i + 1; j < 3; ++j, ++pair) {
      const auto& [first, second, angle] = b.daughter_angles[pair];
      EXPECT_EQ(first, i);
      EXPECT_EQ(second, j);
      const double c = dirs[i][0] * dirs[j][0] + dirs[i][1] * dirs[j][1] + dirs[i][2] * dirs[j][2];
      EXPECT_NEAR(angle, std::acos(c) * 180 / kPi, 1e-6);
    }
  }
  EXPECT_NEAR(b.daughters[0].radius, 1.2 - 0.4 * (2.4 / 8), 1e-9);  // mean radius over 1.2 to 3.6 mm
}

TEST(BranchPointAngles, ABranchShorterThanTheFitIsFittedOverTheSameShareOfItsLength) {
  CenterlineTree t = y_tree(90);
  t.branches[1].resize(3);  // the first daughter: 2 mm long, shorter than 3 radii (its other points unused)
  const auto b = branch_point_angles(t)[0];
  EXPECT_TRUE(b.daughters[0].shortened);
  EXPECT_NEAR(b.daughters[0].fit_end, 2, 1e-12);
  EXPECT_NEAR(b.daughters[0].fit_begin, 2.0 / 3, 1e-12);
  EXPECT_FALSE(b.daughters[1].shortened);
  EXPECT_NEAR(b.daughter_angles[0].angle, 90, 1e-6);
  // A daughter of length 0 has no direction: NaN angles, not an error.
  CenterlineTree z = y_tree(90);
  z.points.push_back(z.points[20]);
  z.radius.push_back(1);
  z.branches.push_back({20, std::int64_t(z.points.size() - 1)});
  z.parent.push_back(0);
  const auto c = branch_point_angles(z)[0];
  ASSERT_EQ(c.daughters.size(), 3u);
  EXPECT_TRUE(c.daughters[2].shortened);
  EXPECT_TRUE(std::isnan(c.parent_angles[2]));
  EXPECT_EQ(c.daughter_angles.size(), 3u);
  EXPECT_TRUE(std::isnan(c.daughter_angles[2].angle));
  EXPECT_NEAR(c.daughter_angles[0].angle, 90, 1e-6);
}

TEST(BranchPointAngles, ATreeWithoutBranchPointsHasNone) {
  EXPECT_TRUE(branch_point_angles(tube(5, 1, 3)).empty());
}

TEST(TubePrimitives, TheFrustumDistanceIsExactAtKnownPoints) {
  detail::TubePrimitive f;
  f.kind = detail::TubePrimitive::Kind::Frustum;
  f.a = {0, 0, 0}, f.b = {4, 0, 0}, f.ra = 2, f.rb = 1, f.axis = {1, 0, 0}, f.length = 4;
  EXPECT_NEAR(detail::signed_distance(f, {7, 0, 0}), 3, 1e-12);          // beyond the small cap
  EXPECT_NEAR(detail::signed_distance(f, {-0.5, 1, 0}), 0.5, 1e-12);     // before the big cap
  EXPECT_NEAR(detail::signed_distance(f, {2, 0, 0}), -1.5 * 4 / std::sqrt(17.0), 1e-12);  // to the side, inside
  EXPECT_NEAR(detail::signed_distance(f, {0.1, 0, 0}), -0.1, 1e-12);     // nearest the cap, inside
  EXPECT_NEAR(detail::signed_distance(f, {-3, 0, 5}), std::sqrt(18.0), 1e-12);  // nearest the big rim: (-3, 3) away
  const double side = detail::signed_distance(f, {2, 0, 3});             // outside the lateral face
  EXPECT_NEAR(side, (3 - 1.5) * 4 / std::sqrt(17.0), 1e-12);
  f.clips.push_back({{3, 0, 0}, {1, 0, 0}});
  EXPECT_NEAR(detail::signed_distance(f, {3.5, 0, 0}), 0.5, 1e-12);      // cut off by the plane
  const auto box = detail::bounding_box(f);
  EXPECT_EQ(box[0][0], 0);
  EXPECT_EQ(box[1][0], 4);
  EXPECT_EQ(box[0][1], -2);
  EXPECT_EQ(box[1][2], 2);
}

TEST(TubePrimitives, FlatEndsCutTheBallsThatReachPastThem) {
  // Points 0.25 mm apart on a tube of radius 1: the balls of the 3 points nearest each end reach
  // past it and are cut there; the ones from 1 mm in are not.
  const auto prims = detail::tube_primitives(tube(5, 1, 20), EndShape::Flat);
  std::size_t balls = 0, cut = 0;
  for (const auto& p : prims)
    if (p.kind == detail::TubePrimitive::Kind::Ball) ++balls, cut += !p.clips.empty();
  EXPECT_EQ(balls, 19u);  // the inner points only
  EXPECT_EQ(cut, 6u);
  const auto round = detail::tube_primitives(tube(5, 1, 20), EndShape::Round);
  EXPECT_EQ(round.size(), 21u + 20u);
}

TEST(BlockwiseContour, StitchedBlocksGiveTheSurfaceOfOnePass) {
  // A ball sampled on a lattice contoured in blocks of 7 cells and in one block: the same surface.
  detail::Lattice lattice;
  lattice.spacing = 0.37;
  lattice.origin = {-5, -5.5, -6};
  lattice.size = {30, 33, 35};
  const std::vector<detail::LatticeBox> boxes{{{0, 0, 0}, {29, 32, 34}}};
  auto fill = [&](const detail::LatticeBox& block, const std::vector<std::size_t>&, float* values) {
    std::size_t n = 0;
    for (std::int64_t k = block.lo[2]; k <= block.hi[2]; ++k)
      for (std::int64_t j = block.lo[1]; j <= block.hi[1]; ++j)
        for (std::int64_t i = block.lo[0]; i <= block.hi[0]; ++i) {
          const double x = lattice.origin[0] + 0.37 * i - 0.3, y = lattice.origin[1] + 0.37 * j,
                       z = lattice.origin[2] + 0.37 * k;
          values[n++] = float(4 - std::sqrt(x * x + y * y + z * z));
        }
  };
  const auto whole = detail::contour_blockwise(lattice, boxes, -1, fill, 100, {});
  const auto blocks = detail::contour_blockwise(lattice, boxes, -1, fill, 7, {});
  EXPECT_EQ(whole.blocks, 1u);
  EXPECT_GT(blocks.blocks, 20u);
  EXPECT_EQ(blocks.surface.points.size(), whole.surface.points.size());
  EXPECT_EQ(blocks.surface.triangles.size(), whole.surface.triangles.size());
  const auto a = check(whole.surface), b = check(blocks.surface);
  EXPECT_TRUE(b.closed && b.oriented);
  EXPECT_EQ(b.euler, 2);
  EXPECT_NEAR(b.volume, a.volume, 1e-9 * a.volume);
  EXPECT_NEAR(a.volume, 4 * kPi * 64 / 3, 0.02 * 4 * kPi * 64 / 3);
}

TEST(Reconstruct, AStraightTubeIsClosedGenusZeroWithItsVolume) {
  const double L = 10, r = 1;
  const auto flat = reconstruct_tree(tube(L, r, 40));
  expect_closed_genus_zero(flat);
  EXPECT_NEAR(flat.resolution, 0.25, 1e-15);  // the default: the smallest radius / 4
  const double cylinder = kPi * r * r * L;
  EXPECT_NEAR(flat.volume, cylinder, 0.02 * cylinder);  // measured: 1.5 % small (chords of the section)
  EXPECT_NEAR(flat.area, 2 * kPi * r * L + 2 * kPi * r * r, 0.02 * (2 * kPi * r * (L + r)));
  ReconstructOptions round;
  round.ends = EndShape::Round;
  const auto capped = reconstruct_tree(tube(L, r, 40), round);
  expect_closed_genus_zero(capped);
  const double with_caps = cylinder + 4 * kPi * r * r * r / 3;
  EXPECT_NEAR(capped.volume, with_caps, 0.02 * with_caps);
  // Finer lattices come closer (the error falls about as the square of the spacing).
  ReconstructOptions fine;
  fine.resolution = r / 8;
  const auto finer = reconstruct_tree(tube(L, r, 40), fine);
  EXPECT_LT(std::abs(finer.volume - cylinder), 0.5 * std::abs(flat.volume - cylinder));
  EXPECT_NEAR(finer.volume, cylinder, 0.005 * cylinder);
}

TEST(Reconstruct, ALongTaperedTubeSpansBlocksAndStaysClosed) {
  // 40 mm at 0.2 mm: 200 cells along x, four blocks, stitched.
  ReconstructOptions o;
  o.resolution = 0.2;
  const auto rec = reconstruct_tree(tube(40, 1.5, 13, 0.8), o);
  EXPECT_GE(rec.blocks, 4u);
  expect_closed_genus_zero(rec);
  const double frustum = kPi * 40 * (1.5 * 1.5 + 1.5 * 0.8 + 0.8 * 0.8) / 3;
  EXPECT_NEAR(rec.volume, frustum, 0.01 * frustum);
}

TEST(Reconstruct, AYIsOneClosedSurfaceWithTheUnionsVolume) {
  // Each arm one frustum, so the union is three frusta and the ball at the branch point: its volume
  // by Monte Carlo, from the shapes themselves.
  CenterlineTree t;
  t.points = {{-12, 0, 0}, {0, 0, 0}, {10 * std::cos(0.5), 10 * std::sin(0.5), 0},
              {9 * std::cos(0.7), -9 * std::sin(0.7), 1}};
  t.radius = {2, 1.8, 1.2, 1.0};
  t.branches = {{0, 1}, {1, 2}, {1, 3}};
  t.parent = {-1, 0, 0};
  const auto rec = reconstruct_tree(t);
  expect_closed_genus_zero(rec);
  auto inside = [&](const Point& x) {
    if (std::hypot(x[0], x[1], x[2]) <= 1.8) return true;
    for (const auto& run : t.branches) {
      const Point &a = t.points[std::size_t(run[0])], &b = t.points[std::size_t(run[1])];
      const Point d{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const double L = std::hypot(d[0], d[1], d[2]);
      const Point w{x[0] - a[0], x[1] - a[1], x[2] - a[2]};
      const double u = (w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) / L;
      if (u < 0 || u > L) continue;
      const double v2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - u * u;
      const double r0 = t.radius[std::size_t(run[0])], r1 = t.radius[std::size_t(run[1])];
      const double rad = r0 + (r1 - r0) * u / L;
      if (v2 <= rad * rad) return true;
    }
    return false;
  };
  std::mt19937_64 random(15);
  std::uniform_real_distribution<double> X(-12.5, 10.5), Y(-9, 7), Z(-2.5, 3.5);
  const std::size_t n = 400000;
  std::size_t hits = 0;
  for (std::size_t s = 0; s < n; ++s) hits += inside({X(random), Y(random), Z(random)});
  const double box = 23.0 * 16.0 * 6.0, union_volume = box * double(hits) / double(n);
  EXPECT_NEAR(rec.volume, union_volume, 0.03 * union_volume);
  // The segment table's frusta overlap at the branch point: their sum is larger than the union
  // minus the ball's part outside them, and close to it.
  double frusta = 0;
  for (const auto& s : segment_table(t)) frusta += s.volume;
  EXPECT_NEAR(frusta, union_volume, 0.1 * union_volume);
}

TEST(Reconstruct, ADenseTreeWithATrifurcationIsOneClosedSurface) {
  CenterlineTree t;
  const auto bp = add_straight(t, -1, {0, 0, -10}, {0, 0, 1}, 10, 30, 1.4, 1.2, -1);
  for (int m = 0; m < 3; ++m) {
    const double phi = 2 * kPi * m / 3, tilt = 0.7;
    const Point dir{std::sin(tilt) * std::cos(phi), std::sin(tilt) * std::sin(phi), std::cos(tilt)};
    add_straight(t, bp, {0, 0, 0}, dir, 8, 25, 1.2, 0.7, 0);
  }
  const auto rec = reconstruct_tree(t);
  expect_closed_genus_zero(rec);
  double frusta = 0;
  for (const auto& s : segment_table(t)) frusta += s.volume;
  EXPECT_LT(rec.volume, frusta);  // the frusta overlap near the branch point
  EXPECT_GT(rec.volume, 0.85 * frusta);
}

TEST(Reconstruct, TheSameTreeGivesTheSameSurface) {
  const auto t = y_tree(70, 10, 15, 1.2, 0.9);
  const auto a = reconstruct_tree(t), b = reconstruct_tree(t);
  EXPECT_EQ(a.surface.points, b.surface.points);
  EXPECT_EQ(a.surface.triangles, b.surface.triangles);
}

TEST(Reconstruct, TheProgressCallbackCanStopIt) {
  ReconstructOptions o;
  o.resolution = 0.1;
  EXPECT_THROW(reconstruct_tree(tube(40, 1, 10), o, [](double, const std::string&) { return false; }), Cancelled);
}

TEST(Reconstruct, BadTreesAndOptionsAreInputErrors) {
  CenterlineTree point;  // a tree of length 0: nothing inside flat ends, its ball with round ends
  point.points = {{1, 2, 3}, {1, 2, 3}};
  point.radius = {1, 1};
  point.branches = {{0, 1}};
  point.parent = {-1};
  expect_input_error([&] { reconstruct_tree(point); }, "length 0");
  ReconstructOptions round;
  round.ends = EndShape::Round;
  EXPECT_NEAR(reconstruct_tree(point, round).volume, 4 * kPi / 3, 0.04 * 4 * kPi / 3);  // 3 % small: chords both ways
  auto bad = tube(5, 1, 3);
  bad.radius[1] = -1;
  expect_input_error([&] { segment_table(bad); }, "positive");
  expect_input_error([&] { branch_point_angles(bad); }, "positive");
  expect_input_error([&] { reconstruct_tree(bad); }, "positive");
  const auto t = y_tree(60);
  expect_input_error([&] { branch_point_angles(t, {-1, 3}); }, "fit_from");
  expect_input_error([&] { branch_point_angles(t, {NAN, 3}); }, "fit_from");
  expect_input_error([&] { branch_point_angles(t, {2, 2}); }, "fit_to");
  expect_input_error([&] { branch_point_angles(t, {1, INFINITY}); }, "fit_to");
  ReconstructOptions o;
  o.resolution = -0.1;
  expect_input_error([&] { reconstruct_tree(t, o); }, "resolution");
  o.resolution = NAN;
  expect_input_error([&] { reconstruct_tree(t, o); }, "resolution");
  o.resolution = 1.5;
  expect_input_error([&] { reconstruct_tree(t, o); }, "coarser than the smallest radius");
  o = {};
  o.max_evaluations = 0;
  expect_input_error([&] { reconstruct_tree(t, o); }, "max_evaluations");
  o.max_evaluations = 1e4;
  expect_input_error([&] { reconstruct_tree(t, o); }, "coarser resolution");
  expect_input_error([&] { reconstruct_tree(tube(1e8, 1, 1)); }, "more than 2^26");  // 4e8 cells along x
  o = {};
  o.ends = EndShape(7);
  expect_input_error([&] { reconstruct_tree(t, o); }, "end shape");
}
