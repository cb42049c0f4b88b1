#pragma once
// Internal to elliptic_2d: the linear solves of the outer iterations (see state.hpp for the parts).
#include <Eigen/Dense>
#include <Eigen/OrderingMethods>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <vector>

#include "structured/elliptic/line_multigrid.hpp"
#include "structured/elliptic/state.hpp"

namespace meshloom::structured::internal::elliptic2d {

// The frozen-coefficient operator of the current rows (known neighbours are not unknowns: the
// defect form x += A^{-1} (-r) needs only the unknown columns) and its solvers: BiCGSTAB
// preconditioned by multigrid on the index grid of the unknowns, or the sparse LU in
// nested-dissection order (see EllipticOptions::linear_solver).
class LinearSystem {
 public:
  LinearSystem(const Problem& pb, const std::vector<Solver::Row>& rows, LinearSolver solver);
  // The operator of the current rows: a new multigrid hierarchy (the LU instead where a smoother
  // line or coarse level is singular) or LU factorization.
  void refresh();
  // x and y corrections (columns 0 and 1 of `step`) for the defects of the current rows.
  void solve(const Eigen::MatrixXd& defect, Eigen::MatrixXd& step);
  // The direct solver for the rest of the run.
  void fall_back_to_lu();

  bool multigrid() const { return use_multigrid_; }
  int factorizations() const { return factorizations_; }
  int krylov_iterations() const { return krylov_; }

 private:
  using SpMat = Eigen::SparseMatrix<double>;
  template <class Matrix>
  void assemble(Matrix& matrix);
  void factorize();
  void multigrid_setup();

  const Problem& pb_;
  const std::vector<Solver::Row>& rows_;
  std::size_t n_;
  SpMat A_;
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::SparseLU<SpMat, Eigen::NaturalOrdering<int>> lu_;
  // The LU works on the unknowns in nested-dissection order (see nested_dissection.hpp).
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> dissection_;
  SpMat A_ordered_;
  bool analyzed_ = false;
  bool use_multigrid_;
  RowMatrix A_rows_;
  LineMultigrid mg_;
  IndexGrid index_;
  int factorizations_ = 0, krylov_ = 0;
};

}  // namespace meshloom::structured::internal::elliptic2d
