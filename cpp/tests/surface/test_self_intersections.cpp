// Self-intersections by exact predicates: closed and apart surfaces have none, overlapping ones cross
// (one triangle of each), folds, corners inside corners and edges through triangles are found.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "meshloom/errors.hpp"
#include "meshloom/surface/self_intersections.hpp"

using namespace meshloom::surface;
using Points = std::vector<std::array<double, 3>>;
using Triangles = std::vector<std::array<std::int64_t, 3>>;

namespace {
// An octahedron: closed, 2-manifold, no self-intersection; every pair shares a vertex or an edge
// or is apart.
void octahedron(Points& p, Triangles& t, double shift = 0) {
  const auto base = std::int64_t(p.size());
  const Points v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (auto q : v) p.push_back({q[0] + shift, q[1], q[2]});
  const Triangles f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (auto g : f) t.push_back({g[0] + base, g[1] + base, g[2] + base});
}
}  // namespace

TEST(SelfIntersections, AClosedSurfaceHasNone) {
  Points p;
  Triangles t;
  octahedron(p, t);
  EXPECT_TRUE(self_intersections(p, t).empty());
}

TEST(SelfIntersections, TwoOverlappingSurfacesCrossAndApartTheyDoNot) {
  Points p;
  Triangles t;
  octahedron(p, t);
  octahedron(p, t, 1.0);  // through the first one
  const auto pairs = self_intersections(p, t);
  EXPECT_FALSE(pairs.empty());
  for (const auto& pair : pairs) {
    EXPECT_LT(pair[0], 8);  // one triangle of each
    EXPECT_GE(pair[1], 8);
  }
  Points q;
  Triangles u;
  octahedron(q, u);
  octahedron(q, u, 2.5);
  EXPECT_TRUE(self_intersections(q, u).empty());
}

TEST(SelfIntersections, AFoldOverASharedEdgeAndACornerInsideACornerAreFound) {
  // Two triangles on one edge, the second folded back onto the first: they overlap.
  const Points p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.3, 0}};
  EXPECT_EQ(self_intersections(p, {{0, 1, 2}, {1, 0, 3}}).size(), 1u);
  // Unfolded (the second on the other side of the edge), flat: no overlap.
  const Points flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, -0.3, 0}};
  EXPECT_TRUE(self_intersections(flat, {{0, 1, 2}, {1, 0, 3}}).empty());
  // Sharing one vertex, in one plane, one triangle's edge pointing into the other's corner.
  const Points corner = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.1, 0.1, 0}, {0.2, 0.05, 0}};
  EXPECT_EQ(self_intersections(corner, {{0, 1, 2}, {0, 3, 4}}).size(), 1u);
  // Sharing one vertex, the far edge of one through the other.
  const Points through = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}};
  EXPECT_EQ(self_intersections(through, {{0, 1, 2}, {0, 3, 4}}).size(), 1u);
  // Sharing one vertex and nothing else.
  const Points fan = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {-1, -1, 1}, {-1, -2, 1}};
  EXPECT_TRUE(self_intersections(fan, {{0, 1, 2}, {0, 3, 4}}).empty());
  // The same triangle twice.
  EXPECT_EQ(self_intersections(p, {{0, 1, 2}, {2, 0, 1}}).size(), 1u);
}

TEST(SelfIntersections, CoincidentVerticesAreOneVertex) {
  // The two sides of a crack: an edge's vertices repeated at the same places. They touch there,
  // unfolded; folded back onto each other they overlap.
  const Points p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0.5, -0.3, 0}, {0.5, 0.3, 0}};
  EXPECT_TRUE(self_intersections(p, {{0, 1, 2}, {4, 3, 5}}).empty());
  EXPECT_EQ(self_intersections(p, {{0, 1, 2}, {4, 3, 6}}).size(), 1u);
}

TEST(SelfIntersections, DegenerateTrianglesAreLeftToTheirOwnCheck) {
  const Points p = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  EXPECT_TRUE(self_intersections(p, {{0, 1, 2}, {0, 1, 3}}).empty());
}

TEST(SelfIntersections, BadInputIsAnInputError) {
  Points p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(self_intersections(p, {{0, 1, 3}}), meshloom::InputError);
  EXPECT_THROW(self_intersections(p, {{0, -1, 2}}), meshloom::InputError);
  p[1][2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(self_intersections(p, {{0, 1, 2}}), meshloom::InputError);
}
