// elliptic_3d(): the set-up in order, then the accelerated fixed-point iteration (see state.hpp
// for the parts).
#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "internal/anderson.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic_3d.hpp"
#include "structured/elliptic_3d/linear_solve.hpp"
#include "structured/elliptic_3d/state.hpp"

namespace meshloom::structured {

Elliptic3dResult elliptic_3d(const Grid3& initial, const Elliptic3dOptions& o) {
  using namespace internal::elliptic3d;
  Problem pb = load(initial, o);
  set_interior_control(pb, o);
  find_wall_points(pb, o);
  add_sliding_faces(pb, o);
  add_sliding_edges(pb, o);
  wall_responses(pb, o);

  Solver& S = pb.S;
  const std::size_t N = pb.N, n = pb.points.size(), nw = pb.wall.size();
  const std::size_t ns = pb.sliders.size(), ne = pb.edge_sliders.size();
  const auto& points = pb.points;
  const auto& stencils = pb.stencils;
  std::vector<Solver::Row> rows(n);
  Eigen::MatrixXd defect(Eigen::Index(n), 3);
  // The corrections stop moving once every first point is within `settled` of its height of its
  // target (the targets are 0.5 degrees and 1 %) and the grid equations hold to `settled` too (a
  // first point on target in a grid still far from its solution moves off it again): from there
  // on the grid equations, with the controls fixed, converge at the speed of the plain solve.
  // The grid's slow modes can still carry the first points off target after that: frozen points
  // that drift ten times further release the corrections again (a few times at most).
  const double settled = 1e-4, drifted = 10 * settled;
  const int releases = 4;
  int released = 0;
  bool frozen = nw == 0;
  double control_res = 0, grid_res = 0, slide_res = 0;
  // Per slider its move to the foot of the perpendicular from its interior neighbour, in state
  // units, set by residual() at the current grid.
  Eigen::VectorXd slide_step = Eigen::VectorXd::Zero(Eigen::Index(2 * ns + ne));
  auto grid_residual = [&] {
    double worst = 0;
    for (std::size_t u = 0; u < n; ++u) {
      rows[u] = S.row(stencils[u], S.ctl[points[u]]);
      const Vec3 r = S.apply(rows[u], stencils[u]);
      for (int x = 0; x < 3; ++x) defect(Eigen::Index(u), x) = r[std::size_t(x)];
      worst = std::max(worst, std::sqrt(dot(r, r)) / rows[u].scale);
    }
    return worst;
  };
  auto residual = [&] {
    const double grid = grid_res = grid_residual();
    control_res = 0;
    for (const auto& p : pb.wall) {
      const Vec3 e = miss(pb, p);
      control_res = std::max(control_res, std::sqrt(dot(e, e)) / p.height);
    }
    slide_res = slide_residual(pb, slide_step);
    return std::max(frozen ? grid : std::max(grid, control_res), slide_res);
  };
  LinearSystem system(pb, rows);

  Elliptic3dResult result;
  double res = residual();
  result.initial_residual = res;
  // Progress: the fraction of the residual's way (in decades) to the tolerance. Long linear
  // solves also call the callback every few inner iterations, so Ctrl-C is never far away.
  Progress progress(o.progress, "elliptic 3-D solve", 1000);
  const double decades = std::max(1e-9, std::log10(res / o.tolerance));
  double fraction = 0;
  auto report = [&](double now) {
    fraction = std::clamp(std::log10(result.initial_residual / std::max(now, 1e-300)) / decades, fraction, 0.999);
    progress.update(std::size_t(1000 * fraction));
  };
  int ticks = 0;
  auto tick = [&] {
    if (o.progress && ++ticks % 4 == 0 && !o.progress(fraction, "elliptic 3-D solve")) throw Cancelled();
  };

  // Anderson acceleration of the fixed-point map u -> u + A^{-1}(-r(u)), as in 2-D.
  // The state: the unknown points, then per wall point K times its corrections (displacement
  // units, so that the accelerated least squares weighs them like the grid), then per sliding
  // point its face coordinates times the face spacings (displacement units too).
  const Eigen::Index m3 = Eigen::Index(3 * n + 3 * nw + 2 * ns + ne), wall_at = Eigen::Index(3 * n);
  const Eigen::Index slide_at = Eigen::Index(3 * n + 3 * nw);
  Eigen::VectorXd u(m3), f(m3);
  meshloom::internal::AndersonMixer anderson(6);
  for (std::size_t k = 0; k < n; ++k)
    for (int x = 0; x < 3; ++x) u(Eigen::Index(k + std::size_t(x) * n)) = S.p[points[k]][std::size_t(x)];
  u.segment(wall_at, Eigen::Index(3 * nw)).setZero();
  slider_state(pb, u, slide_at);
  auto set_grid = [&](Eigen::VectorXd& v) {
    for (std::size_t k = 0; k < n; ++k)
      for (int x = 0; x < 3; ++x) S.p[points[k]][std::size_t(x)] = v(Eigen::Index(k + std::size_t(x) * n));
    place_sliders(pb, v, slide_at);
    S.sync_copies();
    apply_corrections(pb, v, wall_at);
  };
  bool rebuild = true;
  double best = res;
  int it = 0, best_it = 0, since_build = 0;
  for (; it < o.max_iterations && !(res < o.tolerance); ++it) {
    if (rebuild) {
      system.build();
      rebuild = false;
      since_build = 0;
    }
    ++since_build;
    int counts[3] = {0, 0, 0};
    system.solve(defect, tick, counts);
    for (int x = 0; x < 3; ++x) {
      if (counts[x] < 0)
        throw MeshingError("elliptic_3d: the linear solve broke down at iteration " + std::to_string(it + 1) +
                           " (non-finite values); the initial grid may be nearly degenerate");
      result.linear_iterations += counts[x];
      f.segment(Eigen::Index(std::size_t(x) * n), Eigen::Index(n)) = system.step(x);
    }
    take_misses(pb, frozen, f, wall_at);
    f.segment(slide_at, Eigen::Index(2 * ns + ne)) = slide_step;
    Eigen::VectorXd next_u = anderson.next(u, f);
    set_grid(next_u);
    std::array<std::size_t, 3> cell;
    double omega = 1;
    if (S.folded(pb.sign, cell)) {
      // Accelerated or full steps that fold a cell are replaced by damped plain steps.
      anderson.forget();
      for (int tries = 0;; ++tries) {
        next_u = u + omega * f;
        set_grid(next_u);
        if (!S.folded(pb.sign, cell)) break;
        if (tries == 20) {
          std::ostringstream msg;
          msg << "elliptic_3d folded cell " << cell_text(cell) << " at iteration " << it + 1
              << ": start from a better initial grid or smooth the control functions less";
          throw MeshingError(msg.str());
        }
        omega *= 0.5;
      }
    }
    u = next_u;
    double next = residual();
    if (!std::isfinite(next)) throw MeshingError("elliptic_3d diverged at iteration " + std::to_string(it + 1));
    // Fresh coefficients (and history) when the old operator lets the residual jump or stall,
    // and every few steps anyway, since the frozen operator's lag limits the contraction.
    if (next < best) {
      best = next;
      best_it = it;
    }
    // Sliding points still on their way would carry the first points off target again.
    const bool freeze = !frozen && control_res < settled && grid_res < settled && slide_res < settled;
    const bool release = frozen && nw > 0 && control_res > drifted && released < releases;
    if (freeze || release) {
      frozen = freeze;
      released += release;
      best = next = residual();  // without the control part once frozen, with it again once released
    }
    if (freeze || release || !(next < 5 * res) || it - best_it > 12 || omega < 1 || since_build >= 8) {
      best_it = it;
      rebuild = true;
      anderson.forget();
    }
    res = next;
    report(res);
  }
  progress.finish();
  result.iterations = it;
  result.residual = res;
  result.converged = res < o.tolerance;
  result.wall_points = int(pb.all_held ? pb.measured.size() : nw);
  result.held_points = int(S.m[0] * S.m[1] * S.m[2] - n);  // interior master points that are no unknowns
  result.sliding_points = int(ns);
  result.sliding_edge_points = int(ne);
  sliding_figures(pb, result);
  wall_figures(pb, result);
  result.grid = Grid3(S.n[0], S.n[1], S.n[2]);
  for (std::size_t q = 0; q < N; ++q)
    for (std::size_t x = 0; x < 3; ++x) result.grid.xyz[3 * q + x] = S.p[q][x];
  return result;
}

}  // namespace meshloom::structured
