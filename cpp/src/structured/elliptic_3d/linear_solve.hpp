#pragma once
// Internal to elliptic_3d: the linear solves of the outer iterations (see state.hpp for the parts).
#include <Eigen/Dense>
#include <array>
#include <functional>
#include <vector>

#include "structured/elliptic_3d/box_multigrid.hpp"
#include "structured/elliptic_3d/state.hpp"

namespace meshloom::structured::internal::elliptic3d {

// The frozen-coefficient operator of the current rows on the box of unknowns and its solver:
// BiCGSTAB preconditioned by a box multigrid V-cycle, one solve each for x, y and z.
class LinearSystem {
 public:
  LinearSystem(const Problem& pb, const std::vector<Solver::Row>& rows);
  // The operator of the current rows and its multigrid hierarchy.
  void build();
  // Inexact solves (the outer iteration corrects what the inner one leaves) for the defects of
  // the current rows: counts[x] iterations for component x, or -1 where the iteration broke down.
  // `tick` is called from this thread only.
  void solve(const Eigen::MatrixXd& defect, const std::function<void()>& tick, int counts[3]);
  // The correction of component x from the last solve.
  const Eigen::VectorXd& step(int x) const { return step_[std::size_t(x)]; }

 private:
  const Problem& pb_;
  const std::vector<Solver::Row>& rows_;
  std::size_t n_;
  BoxMultigrid mg_;
  bool two_threads_;
  std::array<Eigen::VectorXd, 3> step_;
};

}  // namespace meshloom::structured::internal::elliptic3d
