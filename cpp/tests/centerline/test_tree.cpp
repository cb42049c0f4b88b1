#include <gtest/gtest.h>

#include <cmath>

#include "meshloom/centerline/tree.hpp"
#include "meshloom/errors.hpp"

using namespace meshloom;
using namespace meshloom::centerline;

namespace {

// A Y: root 0-1-2, daughters 2-3-4 and 2-5-6, radii falling along the branches.
CenterlineTree y_tree() {
  CenterlineTree t;
  for (int i = 0; i < 7; ++i) t.points.push_back({double(i), i > 2 ? (i % 2 ? 1.0 : 2.0) * (i > 4 ? -1 : 1) : 0.0, 0});
  t.radius = {2.0, 1.9, 1.8, 1.4, 1.3, 1.2, 1.1};
  t.branches = {{0, 1, 2}, {2, 3, 4}, {2, 5, 6}};
  t.parent = {-1, 0, 0};
  return t;
}

}  // namespace

TEST(CenterlineTree, AValidYHasOneBranchPointAndThreeEnds) {
  const auto t = y_tree();
  EXPECT_NO_THROW(validate(t));
  const auto bps = branch_points(t);
  ASSERT_EQ(bps.size(), 1u);
  EXPECT_EQ(bps[0].point, 2);
  EXPECT_EQ(bps[0].parent, 0);
  EXPECT_EQ(bps[0].daughters, (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(end_points(t), (std::vector<std::int64_t>{0, 4, 6}));
}

TEST(CenterlineTree, ATrifurcationAndASingleBranchAreTrees) {
  auto t = y_tree();
  t.points.push_back({3, 0, 1});
  t.points.push_back({4, 0, 2});
  t.radius.push_back(1.0);
  t.radius.push_back(0.9);
  t.branches.push_back({2, 7, 8});
  t.parent.push_back(0);
  EXPECT_NO_THROW(validate(t));
  EXPECT_EQ(branch_points(t)[0].daughters.size(), 3u);
  CenterlineTree line;
  line.points = {{0, 0, 0}, {1, 0, 0}};
  line.radius = {1, 1};
  line.branches = {{0, 1}};
  line.parent = {-1};
  EXPECT_NO_THROW(validate(line));
  EXPECT_TRUE(branch_points(line).empty());
  EXPECT_EQ(end_points(line), (std::vector<std::int64_t>{0, 1}));
}

TEST(CenterlineTree, MalformedTreesAreInputErrorsNamingTheProblem) {
  auto expect = [](CenterlineTree t, const std::string& words) {
    try {
      validate(t);
      FAIL() << "no error for: " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  auto t = y_tree();
  t.radius.pop_back();
  expect(t, "radii");
  t = y_tree();
  t.radius[3] = 0;
  expect(t, "positive");
  t = y_tree();
  t.points[1][2] = std::nan("");
  expect(t, "point 1");
  t = y_tree();
  t.branches[1] = {2};
  expect(t, "fewer than 2");
  t = y_tree();
  t.branches[1] = {2, 3, 9};
  expect(t, "outside");
  t = y_tree();
  t.branches[2] = {3, 5, 6};
  expect(t, "does not start at the last point");
  t = y_tree();
  t.parent = {-1, -1, 0};
  expect(t, "2 root branches");
  t = y_tree();
  t.parent = {2, 0, 1};
  t.branches = {{6, 0, 1, 2}, {2, 3, 4}, {4, 5, 6}};
  expect(t, "root branches");
  t = y_tree();
  t.branches[2] = {2, 3, 6};
  expect(t, "belongs to 2 branches");
  t = y_tree();
  t.branches[1] = {2, 3, 3, 4};
  expect(t, "repeats point 3");
}
