// elliptic_2d's linear solves (see state.hpp for the parts).
#include "structured/elliptic/linear_solve.hpp"

#include <utility>
#include <vector>

#include "meshloom/errors.hpp"
#include "structured/elliptic/nested_dissection.hpp"

namespace meshloom::structured::internal::elliptic2d {

LinearSystem::LinearSystem(const Problem& pb, const std::vector<Solver::Row>& rows, LinearSolver solver)
    : pb_(pb), rows_(rows), n_(pb.points.size()), A_{Eigen::Index(n_), Eigen::Index(n_)},
      dissection_{Eigen::Index(n_)}, use_multigrid_(solver == LinearSolver::Multigrid) {
  const Solver& S = pb.S;
  const std::size_t ni = S.ni, nj = S.nj, wake = S.wake, n = n_;
  const auto& points = pb.points;
  {
    std::vector<std::pair<long, long>> position(n);
    std::vector<char> cut_open(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = points[k] / nj, j = points[k] % nj;
      position[k] = {long(i), long(j)};
      cut_open[k] = ((wake > 0 || pb.translated) && j == 0) || (S.periodic && i == 0);
    }
    const std::vector<long> order = internal::nested_dissection(position, cut_open);
    for (std::size_t p = 0; p < n; ++p) dissection_.indices()(Eigen::Index(order[p])) = int(p);
  }
  // Multigrid on the index grid of the unknowns (a periodic grid's period is ni - 1 columns).
  index_.ni = S.periodic ? ni - 1 : ni;
  index_.nj = nj;
  index_.periodic = S.periodic;
  index_.unknown.assign(index_.ni * nj, -1);  // masters only: a translated copy is not a second point of a line
  for (std::size_t k = 0; k < n; ++k) index_.unknown[points[k]] = long(k);
  if (wake > 0) {
    index_.partner.assign(index_.ni, -1);
    for (std::size_t i = 1; i + 1 < wake; ++i)
      if (S.unknown[S.at(i, 0)] >= 0) index_.partner[i] = long(ni - 1 - i);
  }
}

template <class Matrix>
void LinearSystem::assemble(Matrix& matrix) {
  const Solver& S = pb_.S;
  const std::size_t n = n_;
  triplets_.clear();
  triplets_.reserve(9 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& st = pb_.stencils[k];
    const Solver::Row& r = rows_[k];
    auto add = [&](std::size_t q, double v) {
      if (S.unknown[q] >= 0) triplets_.emplace_back(long(k), S.unknown[q], v);
    };
    add(st.c, -1);
    add(st.e, r.e);
    add(st.w, r.w);
    add(st.n, r.n);
    add(st.s, r.s);
    add(st.ne, r.cross);
    add(st.sw, r.cross);
    add(st.nw, -r.cross);
    add(st.se, -r.cross);
  }
  matrix.resize(Eigen::Index(n), Eigen::Index(n));
  matrix.setFromTriplets(triplets_.begin(), triplets_.end());
}

void LinearSystem::factorize() {
  assemble(A_);
  A_ordered_ = A_.twistedBy(dissection_);
  if (!analyzed_) {
    // Diagonal pivots unless one is ten times smaller than its column's largest entry: the
    // rows are scaled to a unit diagonal, and pivoting away from it would spoil the ordering.
    lu_.setPivotThreshold(0.1);
    lu_.analyzePattern(A_ordered_);
    analyzed_ = true;
  }
  lu_.factorize(A_ordered_);
  if (lu_.info() != Eigen::Success) throw MeshingError("elliptic_2d: the linearized grid equations are singular");
}

// The hierarchy holds the full operator, P and Q terms included: built without them, it
// preconditions five times worse where strong control (|P| up to ~200 near a C-grid's
// outflow) dominates. The operator keeps its natural units (see line_multigrid.hpp).
void LinearSystem::multigrid_setup() {
  assemble(A_rows_);
  mg_.setup(A_rows_, index_);
}

void LinearSystem::refresh() {
  if (use_multigrid_) {
    try {
      multigrid_setup();
    } catch (const MeshingError&) {  // a singular smoother line or coarse level: the LU instead
      use_multigrid_ = false;
      factorize();
    }
  } else {
    factorize();
  }
  ++factorizations_;
}

void LinearSystem::fall_back_to_lu() {
  use_multigrid_ = false;
  factorize();
  ++factorizations_;
}

// x and y corrections of the frozen operator: multigrid-preconditioned BiCGSTAB to 1e-2 of
// the defect (the outer iteration lags the coefficients by more than that anyway: tighter
// solves cost twice the Krylov iterations for the same number of outer ones), or the LU.
void LinearSystem::solve(const Eigen::MatrixXd& defect, Eigen::MatrixXd& step) {
  const std::size_t n = n_;
  if (use_multigrid_) {
    step.resize(Eigen::Index(n), 2);
    bool ok = true;
    for (int c = 0; c < 2 && ok; ++c) {
      Eigen::VectorXd sol = Eigen::VectorXd::Zero(Eigen::Index(n));
      int its = 0;
      const Eigen::VectorXd b = defect.col(c);
      const double rel = internal::bicgstab(A_rows_, mg_, b, sol, 1e-2, 30, its);
      krylov_ += its;
      ok = rel <= 1e-2;
      step.col(c) = sol;
    }
    if (ok) return;
    fall_back_to_lu();
  }
  step = dissection_.transpose() * lu_.solve(dissection_ * defect);
}

}  // namespace meshloom::structured::internal::elliptic2d
