#pragma once
// Anderson acceleration (type II) of a fixed-point iteration u <- g(u) = u + f(u): the next iterate
// mixes the plain images g of the last few steps so that the mixed correction f is smallest in
// the least-squares sense. The elliptic solvers use it because Picard iteration with lagged
// coefficients contracts slowly.
#include <vector>

#include <Eigen/Dense>

namespace meshloom::internal {

class AndersonMixer {
 public:
  explicit AndersonMixer(int depth) : depth_(depth) {}

  // The accelerated iterate after the correction f taken at u.
  Eigen::VectorXd next(const Eigen::VectorXd& u, const Eigen::VectorXd& f) {
    const Eigen::VectorXd g = u + f;
    if (has_previous_) {
      dF_.push_back(f - f_prev_);
      dG_.push_back(g - g_prev_);
      if (int(dF_.size()) > depth_) {
        dF_.erase(dF_.begin());
        dG_.erase(dG_.begin());
      }
    }
    f_prev_ = f;
    g_prev_ = g;
    has_previous_ = true;
    Eigen::VectorXd mixed = g;
    if (!dF_.empty()) {
      Eigen::MatrixXd F(f.size(), Eigen::Index(dF_.size()));
      for (std::size_t c = 0; c < dF_.size(); ++c) F.col(Eigen::Index(c)) = dF_[c];
      const Eigen::VectorXd gamma = (F.transpose() * F).ldlt().solve(F.transpose() * f);
      for (std::size_t c = 0; c < dG_.size(); ++c) mixed -= gamma(Eigen::Index(c)) * dG_[c];
    }
    return mixed;
  }

  // Drop the history (after a rejected step or a new linearization); the last step still counts
  // as the previous one.
  void forget() {
    dF_.clear();
    dG_.clear();
  }

 private:
  int depth_;
  bool has_previous_ = false;
  Eigen::VectorXd f_prev_, g_prev_;
  std::vector<Eigen::VectorXd> dF_, dG_;
};

}  // namespace meshloom::internal
