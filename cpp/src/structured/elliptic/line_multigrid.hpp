#pragma once
// Geometric multigrid for the linear systems of a structured 2-D grid (internal to the library):
// the unknowns live on an (i, j) index grid, the operator is any sparse matrix coupling index
// neighbours (9-point stencils, periodic i, cut couplings). Coarse levels take every other index
// (the last one too) with bilinear interpolation in index space and Galerkin operators P^T A P;
// the smoother is alternating line Gauss-Seidel (whole j-lines, then whole i-lines, each one
// tridiagonal solve), which stays effective for the cell aspect ratios of 1e4 and more found near
// walls, where plain point smoothers stall. The V-cycle preconditions BiCGSTAB (the operator is
// not symmetric), so the cost per solve grows like N times the few Krylov iterations needed.
//
// The operator must be in its natural units (constants or smooth functions of the index near its
// null space): bilinear interpolation cannot represent a near-null vector that jumps, such as the
// inverse local spacing that a diagonal rescaling by the spacing would bring in.
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <cstddef>
#include <vector>

namespace meshloom::structured::internal {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// Unknown numbers on an index grid: unknown[i * nj + j] is the row of point (i, j), or -1. For a
// periodic grid, ni is the period (columns 0..ni-1, column ni wraps to 0).
struct IndexGrid {
  std::size_t ni = 0, nj = 0;
  bool periodic = false;
  std::vector<long> unknown;
  // Per column, the column across a C-grid's wake cut whose point j = 1 neighbours this column's
  // j = 0 point (-1 if none; empty: no cut). The two columns are smoothed as one line through
  // the cut, where the strong wall-normal coupling crosses from one to the other (on coarse levels
  // the partner is the coarse column nearest the fine partner: one fine column off when ni is even).
  std::vector<long> partner;
};

class LineMultigrid {
 public:
  // Builds the hierarchy for A (rows and columns numbered as in `grid`).
  void setup(const RowMatrix& A, const IndexGrid& grid);
  // z ~ A^{-1} r by one V-cycle from z = 0.
  void vcycle(const Eigen::VectorXd& r, Eigen::VectorXd& z) const;
  std::size_t levels() const { return levels_.size(); }

 private:
  // One line of the smoother: its unknowns, its tridiagonal block factored once (Thomas
  // multipliers and pivots), and the couplings of its rows to unknowns off the line.
  struct Line {
    std::vector<long> unknowns;
    std::vector<double> multiplier, pivot, upper;
    std::vector<std::size_t> off_start;  // row l's off-line couplings: [off_start[l], off_start[l + 1])
    std::vector<long> off_column;
    std::vector<double> off_value;
  };
  struct Level {
    IndexGrid grid;
    RowMatrix A;
    RowMatrix P;              // from the next coarser level to this one
    std::vector<Line> lines;  // along j, then along i
  };
  static std::vector<Line> factor_lines(const RowMatrix& A, const IndexGrid& grid);
  void smooth(const Level& level, const Eigen::VectorXd& r, Eigen::VectorXd& z, bool reverse) const;
  void cycle(std::size_t l, const Eigen::VectorXd& r, Eigen::VectorXd& z) const;
  std::vector<Level> levels_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> coarse_;
};

// BiCGSTAB for A x = b preconditioned by the V-cycle, from the given x, until the residual is
// `rtol` of |b| or `max_iterations` pass; returns the relative residual reached.
double bicgstab(const RowMatrix& A, const LineMultigrid& mg, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                double rtol, int max_iterations, int& iterations);

}  // namespace meshloom::structured::internal
