// elliptic_3d's linear solves (see state.hpp for the parts).
#include "structured/elliptic_3d/linear_solve.hpp"

#include <exception>
#include <thread>
#include <utility>
#include <vector>

namespace meshloom::structured::internal::elliptic3d {

LinearSystem::LinearSystem(const Problem& pb, const std::vector<Solver::Row>& rows)
    : pb_(pb), rows_(rows), n_(pb.points.size()),
      two_threads_(std::thread::hardware_concurrency() > 1 && n_ >= 4096) {
  for (auto& s : step_) s = Eigen::VectorXd::Zero(Eigen::Index(n_));
}

void LinearSystem::build() {
  const Solver& S = pb_.S;
  const std::size_t n = n_;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(19 * n);
  for (std::size_t u = 0; u < n; ++u) {
    const auto& st = pb_.stencils[u];
    triplets.emplace_back(long(u), long(u), -1.0);
    Solver::for_each_weight(rows_[u], [&](double w, int off) {
      const long c = S.unknown[st[std::size_t(off)]];
      if (c >= 0) triplets.emplace_back(long(u), c, w);
    });
  }
  internal::BoxMultigrid::Matrix A{long(n), long(n)};
  A.setFromTriplets(triplets.begin(), triplets.end());
  mg_.setup(std::move(A), pb_.box_m, S.periodic);
}

void LinearSystem::solve(const Eigen::MatrixXd& defect, const std::function<void()>& tick, int counts[3]) {
  // z on a second thread when there is one: the three solves are independent, so the result does
  // not depend on it. Only this thread reports progress.
  auto solve = [&](int x, const std::function<void()>& on_tick) {
    step_[std::size_t(x)].setZero();
    counts[x] = mg_.bicgstab(-defect.col(x), step_[std::size_t(x)], 1e-3, 100, on_tick);
  };
  if (two_threads_) {
    std::exception_ptr error;
    std::thread worker([&] {
      try {
        solve(2, {});
      } catch (...) {
        error = std::current_exception();
      }
    });
    try {
      solve(0, tick);
      solve(1, tick);
    } catch (...) {
      worker.join();
      throw;
    }
    worker.join();
    if (error) std::rethrow_exception(error);
  } else {
    for (int x = 0; x < 3; ++x) solve(x, tick);
  }
}

}  // namespace meshloom::structured::internal::elliptic3d
