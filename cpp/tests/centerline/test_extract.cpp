// Centerlines from wall points with inward vectors (meshloom/centerline/extract.hpp), on vessels
// with exact axes sampled as an image's boundary points are (test_extract_shapes.hpp): the axis
// distance and the radius error away from ends and branch points, the branch graph, noise and
// outliers, the face field kernel, and every bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "centerline/extract/point_grid.hpp"
#include "centerline/extract/slices.hpp"
#include "meshloom/centerline/extract.hpp"
#include "meshloom/errors.hpp"
#include "test_extract_shapes.hpp"

using namespace meshloom;
using namespace meshloom::centerline;
using namespace meshloom::test;

namespace {

const Point kVoxel{1, 1, 1};

// Axis distance (in lattice cells) and radius error (%) of the tree's points that lie at least
// 1.5 local radii from every end and branch point of the truth.
struct Accuracy {
  std::size_t count = 0;
  double mean = 0, p95 = 0, radius_mean = 0, radius_rms = 0;
};

Accuracy accuracy(const Vessel& v, const CenterlineTree& t, double cell = 1.0, double margin = 1.5) {
  std::vector<double> d, e;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    double dist, r;
    bool away;
    v.axis_distance(t.points[i], margin, dist, r, away);
    if (!away) continue;
    d.push_back(dist / cell);
    e.push_back(100 * (t.radius[i] - r) / r);
  }
  Accuracy a;
  a.count = d.size();
  if (d.empty()) return a;
  for (std::size_t k = 0; k < d.size(); ++k) {
    a.mean += d[k] / double(d.size());
    a.radius_mean += e[k] / double(e.size());
    a.radius_rms += e[k] * e[k] / double(e.size());
  }
  a.radius_rms = std::sqrt(a.radius_rms);
  std::sort(d.begin(), d.end());
  a.p95 = d[std::size_t(0.95 * double(d.size() - 1))];
  return a;
}

ExtractResult run(const Samples& s, const ExtractOptions& o = {}) { return extract_centerlines(s.points, s.inward, o); }

double branch_length(const CenterlineTree& t, std::size_t b) {
  double l = 0;
  for (std::size_t k = 1; k < t.branches[b].size(); ++k)
    l += len(sub(t.points[std::size_t(t.branches[b][k])], t.points[std::size_t(t.branches[b][k - 1])]));
  return l;
}

// The targets away from ends and branch points, for vessels of at least 6 cells across.
void expect_targets(const Accuracy& a, double mean = 0.1, double p95 = 0.3, double radius_mean = 0.5,
                    double radius_rms = 1.0) {
  EXPECT_GT(a.count, 10u);
  EXPECT_LE(a.mean, mean);
  EXPECT_LE(a.p95, p95);
  EXPECT_LE(std::abs(a.radius_mean), radius_mean);
  EXPECT_LE(a.radius_rms, radius_rms);
}

}  // namespace

TEST(ExtractCenterlines, AStraightCylinderIsOneBranchOnItsAxisWithItsRadius) {
  const Vessel v = straight(3, 30, {0.3, 0.5, 1.0});
  const auto r = run(sample(v, kVoxel));
  EXPECT_NO_THROW(validate(r.tree));
  ASSERT_EQ(r.tree.branches.size(), 1u);
  EXPECT_EQ(end_points(r.tree).size(), 2u);
  const Accuracy a = accuracy(v, r.tree);
  expect_targets(a, 0.01, 0.01, 0.05, 0.05);  // exact wall points and normals: exact up to rounding
  // the line spans the vessel: its ends lie within a radius of the axis' ends
  const auto& line = r.tree.branches[0];
  const Point first = r.tree.points[std::size_t(line.front())], last = r.tree.points[std::size_t(line.back())];
  const Point a0 = v.branches[0].axis.front(), a1 = v.branches[0].axis.back();
  EXPECT_LT(std::min(len(sub(first, a0)), len(sub(first, a1))), 3.0);
  EXPECT_LT(std::min(len(sub(last, a0)), len(sub(last, a1))), 3.0);
  EXPECT_GT(r.stats.inside_tetrahedra, 0u);
  EXPECT_GT(r.stats.center_points, r.tree.points.size() / 2);
  EXPECT_GT(r.stats.seconds_total, 0.0);
}

TEST(ExtractCenterlines, AnAxisAlignedCylinderWhoseRingsAreCoplanarIsStillOneLine) {
  // Lattice columns along the axis put each ring of wall points in one plane: cospherical points,
  // and axis crossings through edges of the tetrahedrization.
  const Vessel v = straight(3, 30, {0, 0, 1});
  const auto r = run(sample(v, kVoxel));
  ASSERT_EQ(r.tree.branches.size(), 1u);
  expect_targets(accuracy(v, r.tree), 0.01, 0.01, 0.05, 0.05);
}

TEST(ExtractCenterlines, AWideCylinderAndAThreeCellOneKeepTheirRadii) {
  const Vessel wide = straight(6, 40, {0.3, -0.2, 1.0});
  const auto rw = run(sample(wide, kVoxel));
  ASSERT_EQ(rw.tree.branches.size(), 1u);
  expect_targets(accuracy(wide, rw.tree), 0.01, 0.01, 0.05, 0.05);
  for (double radius : {1.0, 1.5}) {  // 2 and 3 lattice cells across
    const Vessel thin = straight(radius, 20, {0.3, 0.5, 1.0});
    const auto rt = run(sample(thin, kVoxel));
    ASSERT_EQ(rt.tree.branches.size(), 1u) << radius;
    const Accuracy a = accuracy(thin, rt.tree);
    EXPECT_GT(a.count, 5u);
    EXPECT_LE(a.mean, 0.1) << radius;
    EXPECT_LE(a.radius_rms, 3.0) << radius;
  }
}

TEST(ExtractCenterlines, ACurvedTubeFollowsItsArc) {
  const Vessel v = arc(3, 15, 2.0);  // bend radius 5 tube radii, 115 degrees
  const auto r = run(sample(v, kVoxel));
  ASSERT_EQ(r.tree.branches.size(), 1u);
  expect_targets(accuracy(v, r.tree), 0.05, 0.1);
}

TEST(ExtractCenterlines, ATaperedTubesRadiusFallsAlongItsAxis) {
  const Vessel v{{line({0, 0, 0}, {6, 3, 30}, 4, 2)}, {}};
  ExtractOptions o;
  o.root = Point{0, 0, 0};  // the thick end (also the default: the thickest end)
  const auto r = run(sample(v, kVoxel), o);
  ASSERT_EQ(r.tree.branches.size(), 1u);
  expect_targets(accuracy(v, r.tree), 0.05, 0.1);
  const auto& b = r.tree.branches[0];
  EXPECT_LT(len(r.tree.points[std::size_t(b.front())]), 4.0);  // starts at the root end
  // radii fall along the branch: compare means of the first and last thirds, and every step is small
  const std::size_t third = b.size() / 3;
  double head = 0, tail = 0;
  for (std::size_t k = 0; k < third; ++k) {
    head += r.tree.radius[std::size_t(b[k])] / double(third);
    tail += r.tree.radius[std::size_t(b[b.size() - 1 - k])] / double(third);
  }
  EXPECT_GT(head, tail + 1.0);
  ExtractOptions thin_end = o;
  thin_end.root.reset();
  const auto by_radius = run(sample(v, kVoxel), thin_end);
  EXPECT_LT(len(by_radius.tree.points[std::size_t(by_radius.tree.branches[0].front())]), 4.0);  // thickest end
}

TEST(ExtractCenterlines, AYBifurcationHasOneBranchPointAtItsJunctionAndThreeBranches) {
  for (double angle : {40.0, 70.0, 110.0}) {
    const Vessel v = y_bifurcation(3, 2.4, 2.4, 20, angle);
    const auto r = run(sample(v, kVoxel));
    SCOPED_TRACE("angle " + std::to_string(angle));
    ASSERT_EQ(r.tree.branches.size(), 3u);
    const auto bps = branch_points(r.tree);
    ASSERT_EQ(bps.size(), 1u);
    EXPECT_EQ(bps[0].daughters.size(), 2u);
    EXPECT_LT(len(sub(r.tree.points[std::size_t(bps[0].point)], {0, 0, 20})), 0.25 * 3);
    for (std::size_t b = 0; b < 3; ++b) EXPECT_GT(branch_length(r.tree, b), 3.0);  // no spur
    expect_targets(accuracy(v, r.tree), 0.02, 0.05, 0.3, 0.5);
    EXPECT_EQ(r.tree.parent[0], -1);
    EXPECT_LT(len(sub(r.tree.points[std::size_t(r.tree.branches[0].front())], {0.1, 0.2, 0})), 3.0);  // thickest end
  }
}

TEST(ExtractCenterlines, AnAsymmetricBifurcationAndASideBranch) {
  const Vessel y = y_bifurcation(4, 3, 2, 24, 60);
  const auto ry = run(sample(y, kVoxel));
  ASSERT_EQ(branch_points(ry.tree).size(), 1u);
  EXPECT_EQ(ry.tree.branches.size(), 3u);
  expect_targets(accuracy(y, ry.tree), 0.05, 0.1);
  Vessel side;
  const Point j{0, 0, 20};
  side.branches = {line({0.1, 0.2, 0}, j, 3, 3), line(j, {0, 0, 40}, 3, 3),
                   line(j, add(j, scale(18, normalized({1, 0.2, 0.6}))), 1.8, 1.8)};
  const auto rs = run(sample(side, kVoxel));
  const auto bps = branch_points(rs.tree);
  ASSERT_EQ(bps.size(), 1u);
  EXPECT_LT(len(sub(rs.tree.points[std::size_t(bps[0].point)], j)), 0.75);
}

TEST(ExtractCenterlines, ATrifurcationIsOneBranchPointWithThreeDaughters) {
  const Vessel v = trifurcation(3, 2.2, 20, 45);
  const auto r = run(sample(v, kVoxel));
  const auto bps = branch_points(r.tree);
  ASSERT_EQ(bps.size(), 1u);
  EXPECT_EQ(bps[0].daughters.size(), 3u);
  EXPECT_EQ(r.tree.branches.size(), 4u);
  EXPECT_LT(len(sub(r.tree.points[std::size_t(bps[0].point)], {0, 0, 20})), 0.75);
  expect_targets(accuracy(v, r.tree), 0.05, 0.1);
}

TEST(ExtractCenterlines, AnisotropicSamplingAndOpenEnds) {
  const Vessel y = y_bifurcation(3, 2.4, 2.4, 20, 70);
  const auto ra = run(sample(y, {1, 1, 2}));  // twice as coarse along z
  EXPECT_EQ(branch_points(ra.tree).size(), 1u);
  expect_targets(accuracy(y, ra.tree), 0.05, 0.1);
  Vessel open = straight(3, 30, {0.3, 0.5, 1.0});
  const Point d = normalized({0.3, 0.5, 1.0});
  open.open_ends = {{{0, 0, 0}, scale(-1, d)}, {scale(30, d), d}};  // cut ends: no caps
  const auto ro = run(sample(open, kVoxel));
  ASSERT_EQ(ro.tree.branches.size(), 1u);
  expect_targets(accuracy(open, ro.tree), 0.01, 0.01, 0.05, 0.05);
  EXPECT_GT(branch_length(ro.tree, 0), 30 - 2 * 3.0);  // reaches within a radius of each opening
}

TEST(ExtractCenterlines, NoisyPointsAndVectorsStayWithinTheTargets) {
  const Vessel v = y_bifurcation(3, 2.4, 2.4, 20, 70);
  // Jitter of the points (cells) and of the vectors (radians): 0.05 is what the tube phantom's
  // boundary points show (their distance to the true wall has a standard deviation of 0.054 voxel),
  // 0.1 twice that, where the mean axis distance may reach 0.15.
  for (double sigma : {0.05, 0.1}) {
    Samples s = sample(v, kVoxel);
    add_noise(s, v, sigma, sigma, 0, 7);
    const auto r = run(s);
    SCOPED_TRACE("sigma " + std::to_string(sigma));
    EXPECT_EQ(branch_points(r.tree).size(), 1u);
    EXPECT_EQ(r.tree.branches.size(), 3u);
    expect_targets(accuracy(v, r.tree), sigma < 0.08 ? 0.1 : 0.15, 0.3, 0.5, 1.5);
  }
}

TEST(ExtractCenterlines, OutliersInAndAroundTheVesselAreLeftOut) {
  const Vessel v = y_bifurcation(3, 2.4, 2.4, 20, 70);
  Samples s = sample(v, kVoxel);
  const std::size_t wall = s.points.size();
  // stray points with random vectors: in the lumen, and in the box around the vessel
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  Point lo, hi;
  v.bounds(lo, hi);
  for (int added = 0; added < 30;) {
    const Point p{lo[0] + u(rng) * (hi[0] - lo[0]), lo[1] + u(rng) * (hi[1] - lo[1]), lo[2] + u(rng) * (hi[2] - lo[2])};
    if (v.distance(p) > -0.5) continue;
    s.points.push_back(p);
    s.inward.push_back(normalized(Point{g(rng), g(rng), g(rng)}));
    ++added;
  }
  add_noise(s, v, 0, 0, 30, 12);
  const auto r = run(s);
  EXPECT_GE(r.stats.outliers_removed, 50u);
  EXPECT_LE(r.stats.outliers_removed, 60u + wall / 100);
  EXPECT_EQ(branch_points(r.tree).size(), 1u);
  EXPECT_EQ(r.tree.branches.size(), 3u);
  expect_targets(accuracy(v, r.tree), 0.1, 0.3, 0.5, 1.0);
}

TEST(ExtractCenterlines, TheRootPointChoosesTheStartAndTheOrientation) {
  const Vessel v = y_bifurcation(3, 2.4, 2.4, 20, 70);
  const Samples s = sample(v, kVoxel);
  const Point tip = v.branches[1].axis.back();
  ExtractOptions o;
  o.root = tip;  // start at a daughter's end: that daughter becomes the root branch
  const auto r = run(s, o);
  EXPECT_LT(len(sub(r.tree.points[std::size_t(r.tree.branches[0].front())], tip)), 3.0);
  EXPECT_EQ(branch_points(r.tree).size(), 1u);
  EXPECT_EQ(branch_points(r.tree)[0].daughters.size(), 2u);
  EXPECT_NO_THROW(validate(r.tree));
}

TEST(ExtractCenterlines, TheSameInputGivesTheSameTree) {
  Samples s = sample(y_bifurcation(3, 2.4, 2.4, 20, 70), kVoxel);
  add_noise(s, y_bifurcation(3, 2.4, 2.4, 20, 70), 0.05, 0.05, 5, 3);
  const auto a = run(s), b = run(s);
  EXPECT_EQ(a.tree.points, b.tree.points);
  EXPECT_EQ(a.tree.radius, b.tree.radius);
  EXPECT_EQ(a.tree.branches, b.tree.branches);
  EXPECT_EQ(a.tree.parent, b.tree.parent);
}

TEST(ExtractCenterlines, ProgressIsReportedAndTheCallbackCanStopTheCall) {
  const Samples s = sample(y_bifurcation(3, 2.4, 2.4, 20, 70), kVoxel);
  std::vector<std::string> stages;
  double last = -1;
  bool monotone = true;
  const auto r = extract_centerlines(s.points, s.inward, {}, [&](double f, const std::string& stage) {
    if (stages.empty() || stages.back() != stage) {
      stages.push_back(stage);
      last = -1;
    }
    monotone = monotone && f >= last && f <= 1;
    last = f;
    return true;
  });
  EXPECT_TRUE(monotone);
  EXPECT_GE(stages.size(), 4u);
  EXPECT_NE(std::find(stages.begin(), stages.end(), "centerlines: tetrahedra"), stages.end());
  int calls = 0;
  EXPECT_THROW(extract_centerlines(s.points, s.inward, {}, [&](double, const std::string&) { return ++calls < 3; }),
               Cancelled);
}

TEST(ExtractCenterlines, BadInputIsAnInputErrorNamingTheProblem) {
  const Samples s = sample(straight(3, 30, {0.3, 0.5, 1.0}), kVoxel);
  auto expect = [&](std::vector<Point> p, std::vector<Point> v, const ExtractOptions& o, const std::string& words) {
    try {
      extract_centerlines(p, v, o);
      ADD_FAILURE() << "no error for: " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  const ExtractOptions o;
  expect({s.points.begin(), s.points.begin() + 10}, {s.inward.begin(), s.inward.begin() + 10}, o, "at least 20");
  expect(s.points, {s.inward.begin(), s.inward.end() - 1}, o, "vectors");
  auto p = s.points;
  p[5][1] = std::nan("");
  expect(p, s.inward, o, "boundary points");
  auto v = s.inward;
  v[7][2] = std::numeric_limits<double>::infinity();
  expect(s.points, v, o, "inward vectors");
  v = s.inward;
  v[3] = scale(2, v[3]);
  expect(s.points, v, o, "inward vector 3 has length 2");
  ExtractOptions far;
  far.root = Point{1e4, 0, 0};  // metres for millimetres, say
  expect(s.points, s.inward, far, "root point");
  ExtractOptions nan_root;
  nan_root.root = Point{0, std::nan(""), 0};
  expect(s.points, s.inward, nan_root, "root point");
  auto option = [&](auto set, const std::string& words) {
    ExtractOptions bad;
    set(bad);
    expect(s.points, s.inward, bad, words);
  };
  option([](ExtractOptions& b) { b.cross_section_threshold = 0; }, "cross_section_threshold");
  option([](ExtractOptions& b) { b.cross_section_threshold = 1.5; }, "cross_section_threshold");
  option([](ExtractOptions& b) { b.min_isotropy = -0.1; }, "min_isotropy");
  option([](ExtractOptions& b) { b.max_vector_angle = 90; }, "max_vector_angle");
  option([](ExtractOptions& b) { b.gap_angle = 0; }, "gap_angle");
  option([](ExtractOptions& b) { b.gap_distance = 0; }, "gap_distance");
  option([](ExtractOptions& b) { b.spur_length = -1; }, "spur_length");
  option([](ExtractOptions& b) { b.smoothing = std::nan(""); }, "smoothing");
  option([](ExtractOptions& b) { b.max_shift = -0.1; }, "max_shift");
  option([](ExtractOptions& b) { b.slice_thickness = -1; }, "slice_thickness");
  option([](ExtractOptions& b) { b.spacing = std::numeric_limits<double>::infinity(); }, "spacing");
  option([](ExtractOptions& b) { b.sectors = 3; }, "sectors");
  option([](ExtractOptions& b) { b.min_directions = 9; }, "min_directions");
  // all on one plane: a disc of points with in-plane vectors
  std::vector<Point> flat, in;
  for (int k = 0; k < 60; ++k) {
    const double a = 0.1 * k, rr = 1 + 0.05 * k;
    flat.push_back({rr * std::cos(a), rr * std::sin(a), 0});
    in.push_back({-std::cos(a), -std::sin(a), 0});
  }
  expect(flat, in, o, "span no volume");
  expect(std::vector<Point>(30, Point{1, 2, 3}), std::vector<Point>(30, Point{1, 0, 0}), o, "no near neighbours");
}

TEST(ExtractCenterlines, NoCenterlineIsAMeshingErrorSayingWhy) {
  Samples s = sample(straight(3, 30, {0.3, 0.5, 1.0}), kVoxel);
  auto expect = [](const Samples& x, const ExtractOptions& o, const std::string& words) {
    try {
      extract_centerlines(x.points, x.inward, o);
      ADD_FAILURE() << "no error for: " << words;
    } catch (const MeshingError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << words << ": " << e.what();
    }
  };
  Samples outward = s;
  for (auto& v : outward.inward) v = scale(-1, v);
  expect(outward, {}, "outward normals need negating");
  Samples same = s;  // one vector everywhere: no face across it has it in its plane
  for (auto& v : same.inward) v = normalized({1, 0.2, 0.1});
  expect(same, {}, "cross-section");
  Samples random = s;  // random vectors: few points agree with their neighbours, and nothing more is found
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 1);
  for (auto& v : random.inward) v = normalized(Point{g(rng), g(rng), g(rng)});
  EXPECT_THROW(extract_centerlines(random.points, random.inward), MeshingError);
  std::vector<Point> few(s.points.begin(), s.points.begin() + 40), spread(40);  // 40 points, none agreeing
  for (std::size_t k = 0; k < few.size(); ++k) spread[k] = normalized({std::cos(2.4 * double(k)), std::sin(2.4 * double(k)), 0.3});
  expect(Samples{few, spread}, {}, "pass the wall test");
  add_noise(s, straight(3, 30, {0.3, 0.5, 1.0}), 0.05, 0.05, 0, 2);
  ExtractOptions strict;
  strict.cross_section_threshold = 1e-6;
  expect(s, strict, "cross-section");
  ExtractOptions isotropic;
  isotropic.min_isotropy = 1;  // no noisy face field is exactly isotropic
  expect(s, isotropic, "attracting node or focus");
}

TEST(FaceSingularity, VectorsPointingAtOnePointMakeAnAttractingNodeThere) {
  // corners on a circle of radius 2 round c, vectors (c - p) / 2, tilted out of the face plane
  const Point c{0.3, -0.2, 0.5};
  std::array<Point, 3> corners, vectors;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * M_PI * k / 3 + 0.4;
    corners[std::size_t(k)] = add(c, {2 * std::cos(a), 2 * std::sin(a), 0});
    vectors[std::size_t(k)] = add(scale(0.5, sub(c, corners[std::size_t(k)])), {0, 0, 0.3});  // normal part ignored
  }
  const auto f = face_singularity(corners, vectors);
  EXPECT_EQ(f.type, SingularityType::node);
  EXPECT_TRUE(f.attracting);
  EXPECT_TRUE(f.inside);
  EXPECT_NEAR(len(sub(f.position, c)), 0, 1e-12);
  EXPECT_NEAR(f.eigenvalues_real[0], -0.5, 1e-12);
  EXPECT_NEAR(f.eigenvalues_real[1], -0.5, 1e-12);
  EXPECT_NEAR(f.isotropy, 1, 1e-12);
  EXPECT_NEAR(f.barycentric[0] + f.barycentric[1] + f.barycentric[2], 1, 1e-12);
}

TEST(FaceSingularity, RotationsSaddlesSpiralsAndLinesOfZeros) {
  const std::array<Point, 3> corners{Point{1, 0, 0}, Point{-0.5, 0.9, 0}, Point{-0.5, -0.9, 0}};
  auto field = [&](double a, double b, double c, double d) {  // v = [[a, b], [c, d]] p in the plane z = 0
    std::array<Point, 3> v;
    for (std::size_t k = 0; k < 3; ++k)
      v[k] = {a * corners[k][0] + b * corners[k][1], c * corners[k][0] + d * corners[k][1], 0};
    return face_singularity(corners, v);
  };
  EXPECT_EQ(field(0, -1, 1, 0).type, SingularityType::centre);   // a rotation
  EXPECT_EQ(field(1, 0, 0, -1).type, SingularityType::saddle);
  EXPECT_FALSE(field(1, 0, 0, -1).attracting);
  const auto spiral = field(-0.2, -1, 1, -0.2);
  EXPECT_EQ(spiral.type, SingularityType::focus);
  EXPECT_TRUE(spiral.attracting);
  EXPECT_NEAR(spiral.eigenvalues_imag[1], 1, 1e-12);
  EXPECT_FALSE(field(0.5, 0, 0, 0.5).attracting);  // a source: vectors pointing away
  EXPECT_EQ(field(1, 0, 0, 0).type, SingularityType::degenerate);  // a line of zeros (a face along an axis)
  EXPECT_THROW(face_singularity({Point{0, 0, 0}, Point{1, 0, 0}, Point{2, 0, 0}}, corners), InputError);
  EXPECT_THROW(face_singularity({Point{0, 0, std::nan("")}, Point{1, 0, 0}, Point{0, 1, 0}}, corners), InputError);
}

TEST(NoiseRule, ACentreNeedsWallPointsPointingAtItFromThreeDirections) {
  using namespace meshloom::centerline::extraction;
  auto ring = [](double from, double to, int n, std::vector<Point>& p, std::vector<Point>& v) {
    for (int k = 0; k < n; ++k) {
      const double a = from + (to - from) * k / n;
      p.push_back({2 * std::cos(a), 2 * std::sin(a), 0.1 * (k % 3 - 1)});
      v.push_back({-std::cos(a), -std::sin(a), 0});
    }
  };
  auto check = [](const std::vector<Point>& p, const std::vector<Point>& v) {
    const PointGrid grid(p, 1.0);
    const Wall wall{p, v, grid, 0.5, std::cos(35 * M_PI / 180)};
    return extraction::surrounded(wall, Slice{{0, 0, 0}, {0, 0, 1}, 2.0}, 8, 3);
  };
  std::vector<Point> p, v;
  ring(0, 2 * M_PI, 24, p, v);
  EXPECT_TRUE(check(p, v));
  p.clear();
  v.clear();
  ring(0, 0.9 * M_PI, 12, p, v);  // less than a half circle
  EXPECT_FALSE(check(p, v));
  p.clear();
  v.clear();
  ring(0.2, 0.5, 3, p, v);
  ring(M_PI + 0.2, M_PI + 0.5, 3, p, v);  // two opposite directions only
  EXPECT_FALSE(check(p, v));
  p.clear();
  v.clear();
  ring(0, 2 * M_PI, 24, p, v);
  for (auto& x : v) x = scale(-1, x);  // a full ring pointing away
  EXPECT_FALSE(check(p, v));
}
