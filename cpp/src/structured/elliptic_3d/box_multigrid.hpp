#pragma once
// Linear solves on a box of unknowns (a structured grid's interior, periodic directions wrapped):
// BiCGSTAB preconditioned with one geometric multigrid V-cycle. The coarse grids take every second
// unknown of each direction that still has enough of them (directions too short stop coarsening
// on their own, i.e. semi-coarsening), the prolongation is tensor-product linear interpolation and
// the coarse operators are Galerkin products R A P with R = P^T, so no coarse grid geometry is
// needed and the frozen coefficients of any 3-D stencil carry over. Symmetric Gauss-Seidel smooths;
// the coarsest level is factorized (sparse LU).
// Unknowns are numbered ((a * m1) + b) * m2 + c for box index (a, b, c) in m0 x m1 x m2.
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "meshloom/errors.hpp"

namespace meshloom::structured::internal {

class BoxMultigrid {
public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  using Vector = Eigen::VectorXd;

  void setup(Matrix A, std::array<std::size_t, 3> dims, std::array<bool, 3> periodic) {
    levels_.clear();
    levels_.push_back({std::move(A), Matrix(), Matrix(), Vector(), dims});
    for (;;) {
      Level& fine = levels_.back();
      fine.diagonal = fine.A.diagonal();
      for (Eigen::Index r = 0; r < fine.diagonal.size(); ++r)
        if (!(std::abs(fine.diagonal(r)) > 0)) throw MeshingError("multigrid: zero diagonal in the grid equations");
      const std::size_t size = dims[0] * dims[1] * dims[2];
      std::array<std::vector<long>, 3> map;  // per direction: fine index -> coarse index or -1
      std::array<std::size_t, 3> coarse_dims{};
      bool coarsened = false;
      for (int d = 0; d < 3; ++d) {
        const std::size_t m = dims[std::size_t(d)];
        map[std::size_t(d)].assign(m, -1);
        const bool coarsen = periodic[std::size_t(d)] ? m >= 4 : m >= 3;
        // Non-periodic: box index u is grid index u + 1 (plus the held layers off a held wall), so
        // odd u are the even grid points, the block's standard coarse grid (the odd ones after an
        // odd number of held layers: as good a coarse grid of the box).
        const std::size_t first = coarsen && !periodic[std::size_t(d)] ? 1 : 0, step = coarsen ? 2 : 1;
        std::size_t count = 0;
        for (std::size_t u = first; u < m; u += step) map[std::size_t(d)][u] = long(count++);
        coarse_dims[std::size_t(d)] = count;
        coarsened = coarsened || coarsen;
      }
      if (size <= 3000 || !coarsened || levels_.size() >= 12) break;
      // 1-D linear interpolation weights, then their tensor product.
      std::array<std::vector<std::vector<std::pair<long, double>>>, 3> weights;
      for (int d = 0; d < 3; ++d) {
        const auto& mp = map[std::size_t(d)];
        const long m = long(mp.size());
        auto& w = weights[std::size_t(d)];
        w.resize(std::size_t(m));
        for (long u = 0; u < m; ++u) {
          if (mp[std::size_t(u)] >= 0) {
            w[std::size_t(u)].push_back({mp[std::size_t(u)], 1.0});
            continue;
          }
          for (long v : {u - 1, u + 1}) {
            if (periodic[std::size_t(d)]) v = (v + m) % m;
            if (v >= 0 && v < m && mp[std::size_t(v)] >= 0) w[std::size_t(u)].push_back({mp[std::size_t(v)], 0.5});
          }
        }
      }
      std::vector<Eigen::Triplet<double>> triplets;
      triplets.reserve(size * 8);
      for (std::size_t a = 0; a < dims[0]; ++a)
        for (std::size_t b = 0; b < dims[1]; ++b)
          for (std::size_t c = 0; c < dims[2]; ++c) {
            const long row = long((a * dims[1] + b) * dims[2] + c);
            for (const auto& [ca, wa] : weights[0][a])
              for (const auto& [cb, wb] : weights[1][b])
                for (const auto& [cc, wc] : weights[2][c])
                  triplets.emplace_back(row, long((std::size_t(ca) * coarse_dims[1] + std::size_t(cb)) * coarse_dims[2] +
                                                  std::size_t(cc)),
                                        wa * wb * wc);
          }
      const long coarse_size = long(coarse_dims[0] * coarse_dims[1] * coarse_dims[2]);
      Matrix P{long(size), coarse_size};
      P.setFromTriplets(triplets.begin(), triplets.end());
      Matrix R = P.transpose();
      Matrix AP = fine.A * P;
      Matrix coarse = R * AP;
      fine.P = std::move(P);
      fine.R = std::move(R);  // stored row-major: restricting through P^T on the fly is slow
      dims = coarse_dims;
      levels_.push_back({std::move(coarse), Matrix(), Matrix(), Vector(), dims});
    }
    lu_.compute(Eigen::SparseMatrix<double>(levels_.back().A));
    if (lu_.info() != Eigen::Success) throw MeshingError("multigrid: the coarsest grid equations are singular");
  }

  std::size_t levels() const { return levels_.size(); }

  // Solves A x = b to `tolerance` relative to |b| (x is the starting guess); `tick` is called
  // once per iteration (progress, cancellation). Returns the iteration count, or -1 (x zeroed)
  // when the iteration broke down with non-finite values.
  int bicgstab(const Vector& b, Vector& x, double tolerance, int max_iterations,
               const std::function<void()>& tick) const {
    const Matrix& A = levels_.front().A;
    const double bnorm = b.norm();
    if (bnorm == 0) {
      x.setZero();
      return 0;
    }
    Vector r = b - A * x, r0 = r, p = Vector::Zero(b.size()), v = p, y(b.size()), z(b.size()), s, t;
    double rho = 1, alpha = 1, omega = 1;
    int it = 0;
    while (it < max_iterations && r.norm() > tolerance * bnorm) {
      ++it;
      if (tick) tick();
      const double rho1 = r0.dot(r);
      if (rho1 == 0) {  // breakdown: restart from the current residual
        r0 = r;
        p.setZero();
        v.setZero();
        rho = alpha = omega = 1;
        continue;
      }
      p = r + (rho1 / rho) * (alpha / omega) * (p - omega * v);
      vcycle(0, p, y);
      v = A * y;
      alpha = rho1 / r0.dot(v);
      s = r - alpha * v;
      if (s.norm() <= tolerance * bnorm) {
        x += alpha * y;
        break;
      }
      vcycle(0, s, z);
      t = A * z;
      const double tt = t.dot(t);
      omega = tt > 0 ? t.dot(s) / tt : 0;
      x += alpha * y + omega * z;
      r = s - omega * t;
      rho = rho1;
      // A breakdown (r0.v = 0) or an overflow leaves non-finite values: stop rather than hand
      // them to the caller, whose outer iteration then sees an unconverged, finite step.
      if (!std::isfinite(alpha) || !std::isfinite(omega) || !std::isfinite(r.squaredNorm())) {
        x.setZero();
        return -1;
      }
    }
    return it;
  }

private:
  struct Level {
    Matrix A, P, R;  // P: prolongation from the next coarser level, R = P^T
    Vector diagonal;
    std::array<std::size_t, 3> dims;
  };
  std::vector<Level> levels_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;

  // One Gauss-Seidel sweep, forward or backward.
  static void sweep(const Level& L, const Vector& b, Vector& x, bool forward) {
    const Eigen::Index n = L.A.rows();
    for (Eigen::Index q = 0; q < n; ++q) {
      const Eigen::Index r = forward ? q : n - 1 - q;
      double sum = b(r);
      for (Matrix::InnerIterator e(L.A, r); e; ++e) sum -= e.value() * x(e.col());
      x(r) += sum / L.diagonal(r);
    }
  }
  // x = V-cycle applied to b from a zero guess: forward sweep, coarse correction, backward
  // sweep, so the cycle is a fixed linear operator (what BiCGSTAB needs of a preconditioner).
  void vcycle(std::size_t level, const Vector& b, Vector& x) const {
    const Level& L = levels_[level];
    if (level + 1 == levels_.size()) {
      x = lu_.solve(b);
      return;
    }
    x.setZero(b.size());
    sweep(L, b, x, true);
    const Vector coarse_b = L.R * (b - L.A * x);
    Vector coarse_x;
    vcycle(level + 1, coarse_b, coarse_x);
    x += L.P * coarse_x;
    sweep(L, b, x, false);
  }
};

}  // namespace meshloom::structured::internal
