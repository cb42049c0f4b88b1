#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "meshloom/errors.hpp"
#include "meshloom/structured/domain_vertex.hpp"
#include "meshloom/structured/stretching.hpp"

using namespace meshloom;
using namespace meshloom::structured;

TEST(DomainVertex, WeightsArePartitionOfUnityAndInterpolate) {
  for (std::size_t nodes : {4u, 8u}) {
    const auto w = domain_vertex_weights_2d(nodes, 0.3, 0.8);
    EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-14);
    const auto corner = domain_vertex_weights_2d(nodes, 1.0, 1.0);
    EXPECT_NEAR(corner[2], 1.0, 1e-14);
  }
  for (std::size_t nodes : {8u, 20u}) {
    const auto w = domain_vertex_weights_3d(nodes, 0.3, 0.8, 0.1);
    EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-14);
    const auto corner = domain_vertex_weights_3d(nodes, 1.0, 0.0, 1.0);
    EXPECT_NEAR(corner[5], 1.0, 1e-14);
  }
  const auto mid = domain_vertex_weights_3d(20, 0.5, 0.0, 0.0);  // mid-edge 01 is node 8
  EXPECT_NEAR(mid[8], 1.0, 1e-14);
  const auto vert = domain_vertex_weights_3d(20, 1.0, 1.0, 0.5);  // vertical edge 26 is node 18
  EXPECT_NEAR(vert[18], 1.0, 1e-14);
}

TEST(DomainVertex, EightNodeQuadReproducesAParabolicEdge) {
  Points v(8, 2);
  v.xyz = {0, 0, 2, 0, 2, 1, 0, 1, 1, -0.25, 2, 0.5, 1, 1, 0, 0.5};
  const auto g = domain_vertex_2d(v, uniform(5), uniform(3));
  // Bottom edge: y = -x (2 - x) / 4 through the three bottom nodes.
  for (std::size_t i = 0; i < 5; ++i) {
    const double x = g.at(i, 0)[0];
    EXPECT_NEAR(g.at(i, 0)[1], -x * (2 - x) / 4, 1e-14);
  }
  EXPECT_THROW(domain_vertex_2d(Points(5, 2), uniform(3), uniform(3)), InputError);
}
