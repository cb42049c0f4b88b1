// elliptic_2d(): the set-up in order, then the accelerated fixed-point iteration (see state.hpp
// for the parts).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "internal/anderson.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic.hpp"
#include "structured/elliptic/linear_solve.hpp"
#include "structured/elliptic/state.hpp"

namespace meshloom::structured {

EllipticResult elliptic_2d(const Grid2& initial, const EllipticOptions& o) {
  using namespace internal::elliptic2d;
  Problem pb = load(initial, o);
  check_wall_ranges(pb, o);
  find_wall_points(pb, o);
  hold_first_line(pb, o);
  add_sliding_sides(pb, o);
  number_unknowns(pb, o);
  set_interior_control(pb, o);
  wall_gains(pb);

  Solver& S = pb.S;
  const std::size_t ni = S.ni, nj = S.nj, n = pb.points.size(), nw = pb.nw;
  const auto& points = pb.points;
  const auto& stencils = pb.stencils;
  // The fixed-point state: unknown x, y; P0 kp and Q0 kq per wall point (displacement units, so
  // that the accelerated least squares weighs them like the grid); sliding arc lengths.
  const std::size_t ns = pb.sliders.size();
  const Eigen::Index m2 = Eigen::Index(2 * n + 2 * nw + ns);
  const Eigen::Index wall_at = Eigen::Index(2 * n), slide_at = Eigen::Index(2 * n + 2 * nw);
  Eigen::VectorXd u(m2), f(m2);
  for (std::size_t k = 0; k < n; ++k) {
    u(Eigen::Index(k)) = S.x[points[k]];
    u(Eigen::Index(k + n)) = S.y[points[k]];
  }
  u.segment(wall_at, Eigen::Index(2 * nw)).setZero();
  for (std::size_t k = 0; k < ns; ++k) u(slide_at + Eigen::Index(k)) = pb.lines[pb.sliders[k].line].s[pb.sliders[k].seg];

  std::vector<Solver::Row> rows(n);
  Eigen::MatrixXd defect(n, 2);
  WallCorrections walls(pb, wall_at);
  auto set_state = [&](const Eigen::VectorXd& v) {
    for (std::size_t k = 0; k < n; ++k) {
      S.x[points[k]] = v(Eigen::Index(k));
      S.y[points[k]] = v(Eigen::Index(k + n));
    }
    walls.apply(pb, v);
    place_sliders(pb, v, slide_at);
    S.sync_copies();
  };
  // The wall corrections stop moving once the first line is within `settled` of its targets (the
  // issue's limits are 0.5 degrees and 1 %): from there on the grid equations, with P and Q fixed,
  // converge at the speed of the plain solve instead of that of the coupled control loop.
  const double settled = 1e-4;
  bool frozen = nw == 0;
  double grid_res = 0, control_res = 0;
  // Rows and defects of the grid equations, and the control and sliding parts of the fixed-point
  // map, at the current state: returns the relative residual of all.
  auto evaluate = [&] {
    grid_res = control_res = 0;
    for (std::size_t k = 0; k < n; ++k) {
      rows[k] = S.row(stencils[k]);
      const double rx = S.apply(rows[k], stencils[k], S.x), ry = S.apply(rows[k], stencils[k], S.y);
      defect(long(k), 0) = rx;
      defect(long(k), 1) = ry;
      grid_res = std::max(grid_res, std::hypot(rx, ry) / rows[k].scale);
    }
    control_res = walls.map(pb, frozen, f);
    const double worst = std::max(grid_res, frozen ? 0.0 : control_res);
    return slide_map(pb, u, f, slide_at, worst);
  };
  LinearSystem system(pb, rows, o.linear_solver);
  // The fixed-point map's grid part from a correction (x in column 0, y in column 1).
  auto take_correction = [&](const Eigen::MatrixXd& step) {
    for (std::size_t k = 0; k < n; ++k) {
      f(Eigen::Index(k)) = -step(Eigen::Index(k), 0);
      f(Eigen::Index(k + n)) = -step(Eigen::Index(k), 1);
    }
  };

  EllipticResult result;
  set_state(u);
  double res = evaluate();
  result.initial_residual = res;
  Progress progress(o.progress, "elliptic solve", std::size_t(o.max_iterations));
  // Anderson acceleration of the fixed-point map u -> u + f(u) (f: the Picard correction
  // A^{-1}(-r) and the control updates) over the last few steps: Picard alone contracts by only
  // ~0.75 per step here (the coefficients lag the grid).
  meshloom::internal::AndersonMixer anderson(6);
  bool refactor = true;
  double best = res;
  int it = 0, best_it = 0;
  for (; it < o.max_iterations && !(res < o.tolerance); ++it) {
    if (refactor) {
      system.refresh();
      refactor = false;
    }
    Eigen::MatrixXd step;
    system.solve(defect, step);
    take_correction(step);
    Eigen::VectorXd next_u = walls.limited(u, anderson.next(u, f));
    set_state(next_u);
    std::size_t fi, fj;
    double omega = 1;
    if (S.folded(pb.sign, fi, fj)) {
      // Accelerated or full steps that fold a cell are replaced by damped plain steps; if the
      // multigrid correction still folds after a few halvings, the LU's exact one takes over.
      anderson.forget();
      const int halvings_before_lu = 6, halvings = 20;
      for (int tries = 0;; ++tries) {
        if (system.multigrid() && tries == halvings_before_lu) {
          set_state(u);
          evaluate();
          system.fall_back_to_lu();
          Eigen::MatrixXd exact;
          system.solve(defect, exact);
          take_correction(exact);
          omega = 1;
        }
        next_u = walls.limited(u, u + omega * f);
        set_state(next_u);
        if (!S.folded(pb.sign, fi, fj)) break;
        if (tries == halvings_before_lu + halvings) {
          std::ostringstream msg;
          msg << "elliptic_2d folded cell (" << fi << ", " << fj << ") at iteration " << it + 1
              << ": start from a better initial grid or smooth the control functions less";
          throw MeshingError(msg.str());
        }
        omega *= 0.5;
      }
    }
    walls.remember_step(u, next_u);
    u = next_u;
    double next = evaluate();
    if (!std::isfinite(next)) throw MeshingError("elliptic_2d diverged at iteration " + std::to_string(it + 1));
    // A fresh factorization (and history) when the old one lets the residual jump or stall;
    // the accelerated residual is not monotone, so small rises are normal.
    if (next < best) {
      best = next;
      best_it = it;
    }
    const bool freeze = !frozen && control_res < settled;
    if (freeze) {
      frozen = true;
      best = next = evaluate();  // without the control part
    }
    if (freeze || !(next < 5 * res) || it - best_it > 12 || omega < 1) {
      best_it = it;
      refactor = true;
      anderson.forget();
    }
    res = next;
    progress.update(std::size_t(it + 1));
  }
  progress.finish();
  result.iterations = it;
  result.factorizations = system.factorizations();
  result.multigrid = system.multigrid();
  result.krylov_iterations = system.krylov_iterations();
  result.residual = res;
  result.converged = res < o.tolerance;
  wall_figures(pb, result);
  result.grid = Grid2(ni, nj, 2);
  for (std::size_t q = 0; q < ni * nj; ++q) {
    result.grid.xyz[2 * q] = S.x[q];
    result.grid.xyz[2 * q + 1] = S.y[q];
  }
  return result;
}

}  // namespace meshloom::structured
