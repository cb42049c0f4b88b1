// elliptic_2d's wall control: the wall points of j = 0 (and of j = nj - 1), the held first line
// (WallControl::Hold) and the Hilgenstock-White corrections P0, Q0 (see state.hpp for the parts).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "meshloom/errors.hpp"
#include "structured/elliptic/state.hpp"

namespace meshloom::structured::internal::elliptic2d {
namespace {

// Lean along the wall tangent and height along the normal of a wall point's first line.
void first_line(const Solver& S, const WallPoint& p, double& lean, double& height) {
  const double tx = S.x[p.e] - S.x[p.w], ty = S.y[p.e] - S.y[p.w], tl = std::hypot(tx, ty);
  const double dx = S.x[p.n] - S.x[p.c], dy = S.y[p.n] - S.y[p.c];
  lean = (tx * dx + ty * dy) / tl;
  height = p.side * (tx * dy - ty * dx) / tl;
}

// Each map step moves the wall corrections by 0.4 of the first line's miss over its response:
// the response steepens with the move (below), so full steps overshoot; with them the NACA 0012
// C-grid took 37 outer iterations at 350 x 100 and 74 at 1400 x 400 (the control loop, not the
// grid equations, set the pace) and coarse thin-section O-grids (NACA 0004-0006, 250 x 80)
// folded; at 0.4: 22-28 iterations at every size from 176 x 50 to 1400 x 400, no folds. 0.4 is
// also the 3-D solver's gain.
constexpr double gain = 0.4;
// A step of the wall corrections (accelerated, plain or damped) that reverses a point's last
// step may move its first line by at most `max_move` of its height, or by its initial error
// where that is larger. The chain gains are exact for small moves (1 % off on NACA 0006), but
// the response steepens with the move (after the grid settles, a Q0 meant to lift the line by
// 0.3 of its height lifts it 1.16 times as far, by one height 1.67 times): around a thin
// section's nose (NACA 0006 O-grid, 1e-5 first cell) full steps overshot, alternated in sign,
// grew to P0 ~ 80 (P there 0.17) and folded the leading-edge cell at iteration 41. Steps in the
// same direction are not limited: a limit on them lagged the control behind the grid on coarse
// grids with large first cells (NACA 0012 O 176 x 50 at 1e-3 folded). The limit acts on the
// step, not on the map, so that the accelerated least squares still sees the map.
constexpr double max_move = 0.5;

}  // namespace

void check_wall_ranges(Problem& pb, const EllipticOptions& o) {
  const Solver& S = pb.S;
  const std::size_t ni = S.ni, wake = o.wake_points;
  pb.ranged = o.wall_range[0] != 0 || o.wall_range[1] != 0;
  // Its end points are corners (left out): at least one point must lie between them.
  require(!pb.ranged || (o.wall_range[0] + 2 <= o.wall_range[1] && o.wall_range[1] < ni),
          "wall_range: need i0 + 2 <= i1 < ni (" + std::to_string(ni) + "), got (" + std::to_string(o.wall_range[0]) +
              ", " + std::to_string(o.wall_range[1]) + ")");
  require(!pb.ranged || (wake == 0 && !S.periodic), "wall_range is for a grid without a wake or branch cut");
  // Without a range all of j = 0 would be wall, its periodic parts too.
  require(!pb.translated || !o.wall_control || pb.ranged,
          "translated_pairs under wall control need wall_range (the wall part of j = 0)");
  pb.top_ranged = o.wall_range_top[0] != 0 || o.wall_range_top[1] != 0;
  require(!pb.top_ranged || (o.wall_range_top[0] + 2 <= o.wall_range_top[1] && o.wall_range_top[1] < ni),
          "wall_range_top: need i0 + 2 <= i1 < ni (" + std::to_string(ni) + "), got (" +
              std::to_string(o.wall_range_top[0]) + ", " + std::to_string(o.wall_range_top[1]) + ")");
  require(!pb.top_ranged || (wake == 0 && !S.periodic), "wall_range_top is for a grid without a wake or branch cut");
  require(!pb.top_ranged || o.wall_control, "wall_range_top picks a wall for wall control, which is off");
  // The range's end points are where the wall meets the fixed part of j = 0: corners, left out.
  pb.wall_first = pb.ranged ? o.wall_range[0] + 1 : wake ? wake : (S.periodic ? 0 : 1);
  pb.wall_last = pb.ranged ? o.wall_range[1] - 1 : wake ? ni - 1 - wake : ni - 2;  // inclusive
  pb.hold = o.wall_control && o.wall_mode == WallControl::Hold;
  pb.hilgenstock = o.wall_control && o.wall_mode == WallControl::HilgenstockWhite;
}

void find_wall_points(Problem& pb, const EllipticOptions& o) {
  const Solver& S = pb.S;
  const std::size_t nj = S.nj;
  auto& wall = pb.wall;
  const double corner_turn = 60 * M_PI / 180;  // turn of the wall's direction that makes a corner
  auto add_wall_point = [&](std::size_t i, bool top) {
    const long I = long(i);
    const std::size_t j = top ? nj - 1 : 0, jn = top ? nj - 2 : 1;
    WallPoint p{i, S.at(i, j), S.at(i, jn), top ? S.at(i + 1, j) : S.node(I + 1, 0),
                top ? S.at(i - 1, j) : S.node(I - 1, 0), 1, 0};
    p.top = top;
    // A corner of the wall (a blunt trailing edge's base corners) has no normal to hold its line
    // to: its line is left to the interior equations, as a C-grid's trailing-edge corners are.
    const double ax = S.x[p.c] - S.x[p.w], ay = S.y[p.c] - S.y[p.w], bx = S.x[p.e] - S.x[p.c], by = S.y[p.e] - S.y[p.c];
    if (ax * bx + ay * by < std::cos(corner_turn) * std::hypot(ax, ay) * std::hypot(bx, by)) return;
    const double tx = S.x[p.e] - S.x[p.w], ty = S.y[p.e] - S.y[p.w], tl = std::hypot(tx, ty);
    const double cross = tx * (S.y[p.n] - S.y[p.c]) - ty * (S.x[p.n] - S.x[p.c]);
    p.side = cross >= 0 ? 1 : -1;  // the normal on the grid's side of the wall
    p.height = o.first_cell > 0 ? o.first_cell : std::abs(cross) / tl;
    wall.push_back(p);
  };
  for (std::size_t i = pb.wall_first; i <= pb.wall_last; ++i) {
    // A held branch cut's wall point cannot move its first line: it is not under wall control.
    if (S.periodic && !o.periodic_cut && i == 0) continue;
    add_wall_point(i, false);
  }
  if (pb.ranged && o.wall_control && wall.empty())
    throw InputError("wall_range (" + std::to_string(o.wall_range[0]) + ", " + std::to_string(o.wall_range[1]) +
                     "): no point between its ends can be under wall control (all corners)");
  const std::size_t bottom_walls = wall.size();
  if (pb.top_ranged)
    for (std::size_t i = o.wall_range_top[0] + 1; i < o.wall_range_top[1]; ++i) add_wall_point(i, true);
  if (pb.top_ranged && wall.size() == bottom_walls)
    throw InputError("wall_range_top (" + std::to_string(o.wall_range_top[0]) + ", " +
                     std::to_string(o.wall_range_top[1]) + "): no point between its ends can be under wall control (all corners)");
}

void hold_first_line(Problem& pb, const EllipticOptions& o) {
  Solver& S = pb.S;
  pb.held.assign(S.ni * S.nj, 0);
  if (!pb.hold) return;
  for (const auto& p : pb.wall) {
    const double tx = S.x[p.e] - S.x[p.w], ty = S.y[p.e] - S.y[p.w], tl = std::hypot(tx, ty);
    S.x[p.n] = S.x[p.c] - p.side * p.height * ty / tl;
    S.y[p.n] = S.y[p.c] + p.side * p.height * tx / tl;
    pb.held[p.n] = 1;
  }
  S.sync_copies();
  std::size_t fi, fj;
  if (S.folded(pb.sign, fi, fj))
    throw InputError("elliptic_2d: first_cell " + std::to_string(o.first_cell) + " folds cell (" +
                     std::to_string(fi) + ", " + std::to_string(fj) +
                     ") of the initial grid; start from a grid with about that first spacing");
}

void wall_gains(Problem& pb) {
  const Solver& S = pb.S;
  const std::size_t nj = S.nj;
  const auto& decay = pb.decay;
  // P acts through alpha = |r_eta|^2, which grows by orders of magnitude off a wall: P0 is scaled
  // by alpha(first line) / alpha so that its push, not its value, decays into the field.
  if (pb.hilgenstock)
    for (auto& p : pb.wall) {
      const double a1 = S.metrics(S.stencil(p.i, line_j(nj, p, 1))).alpha;
      p.reach.assign(nj, 0.0);
      for (std::size_t m = 1; m + 1 < nj; ++m)
        p.reach[m] = std::min(1.0, a1 / S.metrics(S.stencil(p.i, line_j(nj, p, m))).alpha);
    }
  // The gains that turn the first line's lean and height error into corrections of P0 and Q0: its
  // displacement per unit P0 (along the wall) and Q0 (off it). Near a wall the rows are dominated
  // by their eta neighbours, so the grid line i responds like a chain: -u_m + n_m u_{m+1} +
  // s_m u_{m-1} = -f_m over the lines m off the wall, f_m the push of the decayed correction on
  // line m, u = 0 at both ends. A wall on j = nj - 1 turns Q's sign (its lines leave toward -eta).
  pb.nw = pb.hilgenstock ? pb.wall.size() : 0;
  std::vector<double> sub(nj), diag(nj), sup(nj), fp(nj), fq(nj);
  for (std::size_t k = 0; k < pb.nw; ++k) {
    auto& p = pb.wall[k];
    const double tx = S.x[p.e] - S.x[p.w], ty = S.y[p.e] - S.y[p.w], tl = std::hypot(tx, ty);
    const double dir = p.top ? -1 : 1;
    for (std::size_t j = 1; j + 1 < nj; ++j) {  // j: the line's number m off the wall
      const auto st = S.stencil(p.i, line_j(nj, p, j));
      const auto m = S.metrics(st);
      const auto r = S.row(st);
      const double d = 2 * (m.alpha + m.gamma);
      sub[j] = p.top ? r.n : r.s;
      diag[j] = -1;
      sup[j] = p.top ? r.s : r.n;
      fp[j] = m.alpha / (2 * d) * ((S.x[st.e] - S.x[st.w]) * tx + (S.y[st.e] - S.y[st.w]) * ty) / tl * decay[j] *
              p.reach[j];
      fq[j] = dir * m.gamma / (2 * d) * p.side * (tx * (S.y[st.n] - S.y[st.s]) - ty * (S.x[st.n] - S.x[st.s])) / tl *
              decay[j];
      fp[j] = -fp[j];
      fq[j] = -fq[j];
    }
    for (std::size_t j = 2; j + 1 < nj; ++j) {  // Thomas, both right-hand sides
      const double f = sub[j] / diag[j - 1];
      diag[j] -= f * sup[j - 1];
      fp[j] -= f * fp[j - 1];
      fq[j] -= f * fq[j - 1];
    }
    double up = fp[nj - 2] / diag[nj - 2], uq = fq[nj - 2] / diag[nj - 2];
    for (std::size_t j = nj - 2; j-- > 1;) {
      up = (fp[j] - sup[j] * up) / diag[j];
      uq = (fq[j] - sup[j] * uq) / diag[j];
    }
    p.kp = up;
    p.kq = uq;
    if (!(p.kp > 0 && p.kq > 0))
      throw InputError("elliptic_2d: the initial grid's first line at wall point " + std::to_string(p.i) +
                       " does not leave the wall; start from an unfolded body-fitted grid");
  }
}

void wall_figures(const Problem& pb, EllipticResult& result) {
  for (const auto& p : pb.wall) {
    double lean, height;
    first_line(pb.S, p, lean, height);
    result.wall_angle_max_deg = std::max(result.wall_angle_max_deg, std::abs(std::atan2(lean, height)) * 180 / M_PI);
    result.first_cell_max_error = std::max(result.first_cell_max_error, std::abs(height / p.height - 1));
  }
}

WallCorrections::WallCorrections(const Problem& pb, Eigen::Index wall_at)
    : nw_(pb.nw), wall_at_(wall_at), lean_limit_(nw_), height_limit_(nw_) {
  for (std::size_t k = 0; k < nw_; ++k) {
    double lean, height;
    first_line(pb.S, pb.wall[k], lean, height);
    lean_limit_[k] = std::max(max_move * pb.wall[k].height, std::abs(lean));
    height_limit_[k] = std::max(max_move * pb.wall[k].height, std::abs(pb.wall[k].height - height));
  }
  last_step_ = Eigen::VectorXd::Zero(Eigen::Index(2 * nw_));
}

void WallCorrections::apply(Problem& pb, const Eigen::VectorXd& v) const {
  Solver& S = pb.S;
  const std::size_t nj = S.nj;
  // Both walls of a passage may act on one column: reset, then add each wall's part.
  for (std::size_t k = 0; k < nw_; ++k)
    for (std::size_t j = 1; j + 1 < nj; ++j) {
      const std::size_t q = S.at(pb.wall[k].i, j);
      S.P[q] = pb.P_base[q];
      S.Q[q] = pb.Q_base[q];
    }
  for (std::size_t k = 0; k < nw_; ++k) {
    const auto& p = pb.wall[k];
    const double p0 = v(wall_at_ + Eigen::Index(k)) / p.kp, q0 = v(wall_at_ + Eigen::Index(nw_ + k)) / p.kq;
    for (std::size_t m = 1; m + 1 < nj; ++m) {
      const std::size_t q = S.at(p.i, line_j(nj, p, m));
      if (S.unknown[q] < 0) continue;
      S.P[q] += p0 * pb.decay[m] * p.reach[m];
      S.Q[q] += (p.top ? -q0 : q0) * pb.decay[m];
    }
  }
}

Eigen::VectorXd WallCorrections::limited(const Eigen::VectorXd& u, Eigen::VectorXd next) const {
  for (std::size_t k = 0; k < 2 * nw_; ++k) {
    const Eigen::Index a = wall_at_ + Eigen::Index(k);
    const double limit = k < nw_ ? lean_limit_[k] : height_limit_[k - nw_];
    double step = next(a) - u(a);
    if (step * last_step_(Eigen::Index(k)) < 0) step = std::clamp(step, -limit, limit);
    next(a) = u(a) + step;
  }
  return next;
}

double WallCorrections::map(const Problem& pb, bool frozen, Eigen::VectorXd& f) const {
  double control_res = 0;
  for (std::size_t k = 0; k < nw_; ++k) {
    double lean, height;
    first_line(pb.S, pb.wall[k], lean, height);
    f(wall_at_ + Eigen::Index(k)) = frozen ? 0 : -gain * lean;
    f(wall_at_ + Eigen::Index(nw_ + k)) = frozen ? 0 : gain * (pb.wall[k].height - height);
    control_res = std::max(control_res, std::hypot(lean, pb.wall[k].height - height) / pb.wall[k].height);
  }
  return control_res;
}

void WallCorrections::remember_step(const Eigen::VectorXd& u, const Eigen::VectorXd& next) {
  last_step_ = next.segment(wall_at_, Eigen::Index(2 * nw_)) - u.segment(wall_at_, Eigen::Index(2 * nw_));
}

}  // namespace meshloom::structured::internal::elliptic2d
