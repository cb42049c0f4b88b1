#include "structured/elliptic/line_multigrid.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "meshloom/errors.hpp"

namespace meshloom::structured::internal {
namespace {

// Coarse indices: every other one and the last (a periodic direction wraps instead), and for each
// fine index its coarse neighbours with bilinear weights.
struct Coarsening {
  std::vector<std::size_t> coarse;                              // fine index of each coarse one
  std::vector<std::vector<std::pair<std::size_t, double>>> weights;  // per fine index
};
Coarsening coarsen(std::size_t n, bool periodic) {
  Coarsening c;
  std::vector<long> of(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (i % 2 == 0 || (!periodic && i + 1 == n)) {
      of[i] = long(c.coarse.size());
      c.coarse.push_back(i);
    }
  c.weights.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (of[i] >= 0) {
      c.weights[i] = {{std::size_t(of[i]), 1.0}};
      continue;
    }
    const std::size_t next = periodic ? (i + 1) % n : i + 1;  // odd i: both neighbours are coarse
    c.weights[i] = {{std::size_t(of[i - 1]), 0.5}, {std::size_t(of[next]), 0.5}};
  }
  return c;
}

std::vector<std::vector<long>> lines_of(const IndexGrid& g) {
  std::vector<std::vector<long>> lines;
  std::vector<long> run;
  auto flush = [&] {
    if (!run.empty()) lines.push_back(run);
    run.clear();
  };
  auto partner = [&](std::size_t i) { return g.partner.empty() ? -1L : g.partner[i]; };
  // j-lines; a column with a partner across a wake cut starts with the partner column walked
  // back to its j = 1, so that the strong normal coupling through the cut lies inside the line.
  std::vector<long> owner(g.ni, -1);  // of a partner column: the column whose line takes it
  for (std::size_t i = 0; i < g.ni; ++i)
    if (partner(i) >= 0 && owner[i] < 0 && owner[std::size_t(partner(i))] < 0) owner[std::size_t(partner(i))] = long(i);
  for (std::size_t i = 0; i < g.ni; ++i, flush()) {
    if (owner[i] >= 0) continue;
    if (partner(i) >= 0 && owner[std::size_t(partner(i))] == long(i))
      for (std::size_t j = g.nj; j-- > 1;) {
        const long k = g.unknown[std::size_t(partner(i)) * g.nj + j];
        if (k >= 0)
          run.push_back(k);
        else
          flush();
      }
    for (std::size_t j = 0; j < g.nj; ++j) {
      const long k = g.unknown[i * g.nj + j];
      if (k >= 0)
        run.push_back(k);
      else
        flush();
    }
  }
  for (std::size_t j = 0; j < g.nj; ++j, flush())
    for (std::size_t i = 0; i < g.ni; ++i) {
      const long k = g.unknown[i * g.nj + j];
      if (k >= 0)
        run.push_back(k);
      else
        flush();
    }
  return lines;
}

}  // namespace

std::vector<LineMultigrid::Line> LineMultigrid::factor_lines(const RowMatrix& A, const IndexGrid& grid) {
  std::vector<Line> lines;
  for (auto& unknowns : lines_of(grid)) {
    Line line;
    const std::size_t m = unknowns.size();
    line.multiplier.assign(m, 0.0);
    line.pivot.assign(m, 0.0);
    line.upper.assign(m, 0.0);
    line.off_start.assign(m + 1, 0);
    std::vector<double> lower(m, 0.0);
    for (std::size_t l = 0; l < m; ++l) {
      const long k = unknowns[l];
      for (RowMatrix::InnerIterator it(A, k); it; ++it) {
        const long col = long(it.col());
        if (col == k)
          line.pivot[l] += it.value();
        else if (l > 0 && col == unknowns[l - 1])
          lower[l] += it.value();
        else if (l + 1 < m && col == unknowns[l + 1])
          line.upper[l] += it.value();
        else {
          line.off_column.push_back(col);
          line.off_value.push_back(it.value());
        }
      }
      line.off_start[l + 1] = line.off_column.size();
    }
    for (std::size_t l = 1; l < m; ++l) {  // Thomas elimination, once
      line.multiplier[l] = lower[l] / line.pivot[l - 1];
      line.pivot[l] -= line.multiplier[l] * line.upper[l - 1];
    }
    for (std::size_t l = 0; l < m; ++l)
      if (!(std::abs(line.pivot[l]) > 0)) throw MeshingError("multigrid: a line of the smoother is singular");
    line.unknowns = std::move(unknowns);
    lines.push_back(std::move(line));
  }
  return lines;
}

void LineMultigrid::setup(const RowMatrix& A, const IndexGrid& grid) {
  levels_.clear();
  levels_.push_back({grid, A, {}, factor_lines(A, grid)});
  // Coarsen while a direct solve would cost more than a few smoothing sweeps.
  const long direct_size = 3000;
  while (levels_.back().A.rows() > direct_size && levels_.back().grid.ni >= 5 && levels_.back().grid.nj >= 5) {
    Level& fine = levels_.back();
    const IndexGrid& g = fine.grid;
    const Coarsening ci = coarsen(g.ni, g.periodic), cj = coarsen(g.nj, false);
    IndexGrid c;
    c.ni = ci.coarse.size();
    c.nj = cj.coarse.size();
    c.periodic = g.periodic;
    c.unknown.assign(c.ni * c.nj, -1);
    if (!g.partner.empty()) {  // a coarse column's partner: the coarse column nearest the fine partner
      c.partner.assign(c.ni, -1);
      for (std::size_t I = 0; I < c.ni; ++I) {
        const long p = g.partner[ci.coarse[I]];
        if (p < 0) continue;
        const auto near = std::min_element(ci.coarse.begin(), ci.coarse.end(), [&](std::size_t a, std::size_t b) {
          return std::abs(long(a) - p) < std::abs(long(b) - p);
        });
        c.partner[I] = long(near - ci.coarse.begin());
      }
    }
    long count = 0;
    for (std::size_t I = 0; I < c.ni; ++I)
      for (std::size_t J = 0; J < c.nj; ++J)
        if (g.unknown[ci.coarse[I] * g.nj + cj.coarse[J]] >= 0) c.unknown[I * c.nj + J] = count++;
    if (count == 0) break;
    std::vector<Eigen::Triplet<double>> t;
    for (std::size_t i = 0; i < g.ni; ++i)
      for (std::size_t j = 0; j < g.nj; ++j) {
        const long k = g.unknown[i * g.nj + j];
        if (k < 0) continue;
        for (const auto& [I, wi] : ci.weights[i])
          for (const auto& [J, wj] : cj.weights[j]) {
            const long K = c.unknown[I * c.nj + J];
            if (K >= 0) t.emplace_back(k, K, wi * wj);
          }
      }
    fine.P.resize(fine.A.rows(), count);
    fine.P.setFromTriplets(t.begin(), t.end());
    const RowMatrix Pt = fine.P.transpose();
    RowMatrix Ac = Pt * (fine.A * fine.P);
    std::vector<Line> lines = factor_lines(Ac, c);
    levels_.push_back({std::move(c), std::move(Ac), {}, std::move(lines)});
  }
  Eigen::SparseMatrix<double> last = levels_.back().A;
  coarse_.compute(last);
  if (coarse_.info() != Eigen::Success) throw MeshingError("multigrid: the coarsest grid operator is singular");
}

void LineMultigrid::smooth(const Level& level, const Eigen::VectorXd& r, Eigen::VectorXd& z, bool reverse) const {
  std::vector<double> rhs;
  const std::size_t count = level.lines.size();
  for (std::size_t n = 0; n < count; ++n) {
    const Line& line = level.lines[reverse ? count - 1 - n : n];
    const std::size_t m = line.unknowns.size();
    rhs.resize(m);
    for (std::size_t l = 0; l < m; ++l) {
      double v = r[line.unknowns[l]];
      for (std::size_t e = line.off_start[l]; e < line.off_start[l + 1]; ++e) v -= line.off_value[e] * z[line.off_column[e]];
      rhs[l] = l > 0 ? v - line.multiplier[l] * rhs[l - 1] : v;
    }
    double next = rhs[m - 1] / line.pivot[m - 1];
    z[line.unknowns[m - 1]] = next;
    for (std::size_t l = m - 1; l-- > 0;) {
      next = (rhs[l] - line.upper[l] * next) / line.pivot[l];
      z[line.unknowns[l]] = next;
    }
  }
}

void LineMultigrid::cycle(std::size_t l, const Eigen::VectorXd& r, Eigen::VectorXd& z) const {
  const Level& level = levels_[l];
  if (l + 1 == levels_.size()) {
    z = coarse_.solve(r);
    return;
  }
  z.setZero(r.size());
  smooth(level, r, z, false);
  const Eigen::VectorXd rc = level.P.transpose() * (r - level.A * z);
  Eigen::VectorXd zc;
  cycle(l + 1, rc, zc);
  z += level.P * zc;
  smooth(level, r, z, true);
}

void LineMultigrid::vcycle(const Eigen::VectorXd& r, Eigen::VectorXd& z) const { cycle(0, r, z); }

double bicgstab(const RowMatrix& A, const LineMultigrid& mg, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                double rtol, int max_iterations, int& iterations) {
  const double bn = b.norm();
  iterations = 0;
  if (bn == 0) {
    x.setZero(b.size());
    return 0;
  }
  Eigen::VectorXd r = b - A * x, r0 = r, p = Eigen::VectorXd::Zero(b.size()), v = p, y, s, z, t;
  double rho = 1, alpha = 1, omega = 1, rn = r.norm();
  while (rn > rtol * bn && iterations < max_iterations) {
    ++iterations;
    const double rho_next = r0.dot(r);
    if (rho_next == 0 || omega == 0) break;
    p = r + (rho_next / rho) * (alpha / omega) * (p - omega * v);
    mg.vcycle(p, y);
    v = A * y;
    alpha = rho_next / r0.dot(v);
    s = r - alpha * v;
    if (s.norm() <= rtol * bn) {
      x += alpha * y;
      rn = s.norm();
      break;
    }
    mg.vcycle(s, z);
    t = A * z;
    omega = t.dot(s) / t.dot(t);
    x += alpha * y + omega * z;
    r = s - omega * t;
    rho = rho_next;
    rn = r.norm();
    if (!std::isfinite(rn)) break;
  }
  return rn / bn;
}

}  // namespace meshloom::structured::internal
