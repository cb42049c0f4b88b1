#pragma once
// Internal to elliptic_2d (meshloom/structured/elliptic.hpp): the state its parts share.
//   setup.cpp                the initial grid and its checks, the interior control functions
//   boundary_conditions.cpp  translated periodic pairs, sliding sides, which points are unknowns
//   wall_control.cpp         wall points, the held first line, the Hilgenstock-White corrections
//   linear_solve.cpp         the frozen-coefficient operator: multigrid-preconditioned BiCGSTAB or LU
//   driver.cpp               elliptic_2d(): the accelerated fixed-point iteration and its result
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "meshloom/structured/elliptic.hpp"

namespace meshloom::structured::internal::elliptic2d {

// The scaled form is eq. 3.4.7 with its P, Q replaced by alpha P / J^2 and gamma Q / J^2: P and Q
// are then O(ln(growth ratio)) per index step, independent of the grid's size and stretching,
// which keeps the inverse control and its smoothing well conditioned near a 1e-5 wall spacing.
struct Solver {
  std::size_t ni = 0, nj = 0, wake = 0;
  bool periodic = false, cut_free = true;
  std::vector<double> x, y, P, Q;
  std::vector<long> unknown;  // per flat index of a master point (and its copies): its unknown number, or -1
  // Translated periodic pairs: per i of j = 0, the partner column on j = nj - 1, or -1 (empty: none).
  // Below each paired j = 0 point a ghost (i, -1) holds its partner's j = nj - 2 neighbour moved
  // back by the translation (tx, ty), stored after the grid's points.
  std::vector<long> below;
  double tx = 0, ty = 0;
  std::size_t ghost(std::size_t i) const { return ni * nj + i; }

  std::size_t at(std::size_t i, std::size_t j) const { return i * nj + j; }
  // The one stored copy of a point: periodic column ni-1 is column 0, and the upper wake half of
  // j = 0 is the lower one.
  std::size_t master(std::size_t i, std::size_t j) const {
    if (periodic && i == ni - 1) i = 0;
    if (wake > 0 && j == 0 && i >= ni - wake) i = ni - 1 - i;
    return at(i, j);
  }
  // Neighbour (i, j) of a stencil: i wraps for periodic grids, and j = -1 (below a lower wake-cut
  // point) crosses the cut to the mirrored column of the upper wake half, where xi and eta keep
  // their orientation: (i + di, -1) is (ni - 1 - i - di, 1); below a translated pair it is the ghost.
  std::size_t node(long i, long j) const {
    if (periodic) i = ((i % long(ni - 1)) + long(ni - 1)) % long(ni - 1);
    // Only stencils centred strictly inside a pair's range reach j = -1, so below[i] >= 0 here.
    if (j < 0 && !below.empty()) return ghost(std::size_t(i));
    if (j < 0) {
      i = long(ni) - 1 - i;
      j = -j;
    }
    return master(std::size_t(i), std::size_t(j));
  }

  struct Stencil {
    std::size_t c, e, w, n, s, ne, nw, se, sw;
  };
  Stencil stencil(std::size_t i, std::size_t j) const {
    const long I = long(i), J = long(j);
    return {at(i, j),          node(I + 1, J),     node(I - 1, J),     node(I, J + 1),    node(I, J - 1),
            node(I + 1, J + 1), node(I - 1, J + 1), node(I + 1, J - 1), node(I - 1, J - 1)};
  }
  struct Metrics {
    double alpha, beta, gamma, jac, xxi, yxi, xeta, yeta;
  };
  Metrics metrics(const Stencil& k) const {
    Metrics m;
    m.xxi = 0.5 * (x[k.e] - x[k.w]);
    m.yxi = 0.5 * (y[k.e] - y[k.w]);
    m.xeta = 0.5 * (x[k.n] - x[k.s]);
    m.yeta = 0.5 * (y[k.n] - y[k.s]);
    m.alpha = m.xeta * m.xeta + m.yeta * m.yeta;
    m.beta = m.xxi * m.xeta + m.yxi * m.yeta;
    m.gamma = m.xxi * m.xxi + m.yxi * m.yxi;
    m.jac = m.xxi * m.yeta - m.xeta * m.yxi;
    return m;
  }
  // The frozen-coefficient equation of a point, divided by 2 (alpha + gamma) so that the centre
  // coefficient is -1: weights of e, w, n, s and of the cross term (ne + sw - nw - se).
  struct Row {
    double e, w, n, s, cross, scale;
  };
  Row row(const Stencil& k) const {
    const Metrics m = metrics(k);
    const double d = 2 * (m.alpha + m.gamma), p = P[k.c], q = Q[k.c];
    return {m.alpha * (1 + 0.5 * p) / d, m.alpha * (1 - 0.5 * p) / d, m.gamma * (1 + 0.5 * q) / d,
            m.gamma * (1 - 0.5 * q) / d, -0.5 * m.beta / d, std::sqrt(std::min(m.alpha, m.gamma))};
  }
  double apply(const Row& r, const Stencil& k, const std::vector<double>& v) const {
    return r.e * v[k.e] + r.w * v[k.w] + r.n * v[k.n] + r.s * v[k.s] +
           r.cross * (v[k.ne] + v[k.sw] - v[k.nw] - v[k.se]) - v[k.c];
  }
  // The control functions that make the grid an exact solution at this point (its curvature
  // included): [alpha x_xi, gamma x_eta; alpha y_xi, gamma y_eta] [P; Q] = -[Lx; Ly].
  void inverse_control(const Stencil& k, double& p, double& q) const {
    const Metrics m = metrics(k);
    auto lap = [&](const std::vector<double>& v) {
      return m.alpha * (v[k.e] - 2 * v[k.c] + v[k.w]) - 0.5 * m.beta * (v[k.ne] + v[k.sw] - v[k.nw] - v[k.se]) +
             m.gamma * (v[k.n] - 2 * v[k.c] + v[k.s]);
    };
    const double lx = lap(x), ly = lap(y), det = m.alpha * m.gamma * m.jac;
    p = -m.gamma * (m.yeta * lx - m.xeta * ly) / det;
    q = -m.alpha * (m.xxi * ly - m.yxi * lx) / det;
  }
  // Thomas-Middlecoff control from the current (initial) grid (setup.cpp).
  void thomas_middlecoff();
  void sync_copies() {
    for (std::size_t i = 0; i < ni; ++i)
      for (std::size_t j = 0; j < nj; ++j) {
        const std::size_t q = at(i, j), m = master(i, j);
        if (m != q) {
          x[q] = x[m];
          y[q] = y[m];
        }
      }
    for (std::size_t i = 0; i < below.size(); ++i)
      if (below[i] >= 0) {
        const std::size_t partner = std::size_t(below[i]), copy = at(partner, nj - 1), g = ghost(i);
        x[copy] = x[at(i, 0)] + tx;
        y[copy] = y[at(i, 0)] + ty;
        x[g] = x[at(partner, nj - 2)] - tx;
        y[g] = y[at(partner, nj - 2)] - ty;
      }
  }
  // Twice the signed area of cell (i, j) from its diagonals.
  double cell_area(std::size_t i, std::size_t j) const {
    const std::size_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
    return (x[c] - x[a]) * (y[d] - y[b]) - (y[c] - y[a]) * (x[d] - x[b]);
  }
  // The first cell (i, j) whose area does not have the orientation's sign, or false.
  bool folded(double sign, std::size_t& fi, std::size_t& fj) const {
    for (std::size_t i = 0; i + 1 < ni; ++i)
      for (std::size_t j = 0; j + 1 < nj; ++j)
        if (!(sign * cell_area(i, j) > 0)) {
          fi = i;
          fj = j;
          return true;
        }
    return false;
  }
};

// A boundary side's initial points as a polyline parametrized by arc length; a sliding point keeps
// the segment it was last found on, so a projection searches only a few segments around it
// (boundary_conditions.cpp).
struct Polyline {
  std::vector<double> x, y, s;  // points and cumulative arc length
  bool closed = false;          // the last point is the first (a periodic grid's j-line)

  double length() const { return s.back(); }
  void point(double t, double& px, double& py) const;
  // Arc length of the point nearest to (px, py) on the segments within `window` of `seg`.
  double project(double px, double py, std::size_t& seg) const;
};

// The wall's first line: per wall point its normal side and the requested height (the trailing-
// edge corners of a C-grid, where the normal is undefined, are not wall points). A wall on
// j = nj - 1 (`top`) counts its lines from there: line m off the wall is j = nj - 1 - m.
struct WallPoint {
  std::size_t i, c, n, e, w;
  double side, height, kp = 0, kq = 0;  // kp, kq: first-line displacement per unit P, Q
  bool top = false;
  std::vector<double> reach;            // per line m off the wall: the scaling of P0 (see wall_gains)
};
inline std::size_t line_j(std::size_t nj, const WallPoint& p, std::size_t m) { return p.top ? nj - 1 - m : m; }

// A point of a sliding side, with its inner neighbour, its polyline and its current segment there.
struct Slider {
  std::size_t b, inner, line, seg;
};

// What the iteration works on, fixed before its first step except for the points' positions,
// P and Q, the wall points' gains and the sliders' segments.
struct Problem {
  Solver S;
  double sign = 0;           // orientation of the cells: +1 or -1
  bool translated = false;   // the grid has translated periodic pairs
  // Wall control (wall_control.cpp).
  bool ranged = false, top_ranged = false;  // wall_range, wall_range_top given
  std::size_t wall_first = 0, wall_last = 0;  // the wall part of j = 0, inclusive
  bool hold = false, hilgenstock = false;
  std::vector<WallPoint> wall;
  std::vector<char> held;    // per point: a first-line point placed on its normal (Hold)
  // Boundary conditions (boundary_conditions.cpp).
  std::vector<Polyline> lines;
  std::vector<Slider> sliders;
  std::vector<char> sliding;  // per point: on a sliding side
  // A translated pair's j = 0 points strictly inside its range (its ends are corners of the
  // block), on j = 0 and their copies on j = nj - 1.
  std::vector<char> paired_inside, copied_inside;
  std::vector<std::size_t> points;  // (i, j) flat index of each unknown
  std::vector<Solver::Stencil> stencils;
  // Interior control (setup.cpp): per line m off a wall the decay of the wall corrections, and P
  // and Q before the corrections.
  std::vector<double> decay;
  std::vector<double> P_base, Q_base;
  std::size_t nw = 0;  // wall points under Hilgenstock-White control (their corrections are state)
};

// setup.cpp
Problem load(const Grid2& initial, const EllipticOptions& o);
void set_interior_control(Problem& pb, const EllipticOptions& o);

// boundary_conditions.cpp
void pair_translated_points(Problem& pb, const EllipticOptions& o, double scale);
void add_sliding_sides(Problem& pb, const EllipticOptions& o);
void number_unknowns(Problem& pb, const EllipticOptions& o);
// Moves the sliders to the arc lengths v(slide_at + k).
void place_sliders(Problem& pb, const Eigen::VectorXd& v, Eigen::Index slide_at);
// The sliders' part of the fixed-point map: each one's move to the foot of the perpendicular from
// its inner neighbour (f(slide_at + k)); returns `worst` raised to the largest move over its spacing.
double slide_map(Problem& pb, const Eigen::VectorXd& u, Eigen::VectorXd& f, Eigen::Index slide_at, double worst);

// wall_control.cpp
void check_wall_ranges(Problem& pb, const EllipticOptions& o);
void find_wall_points(Problem& pb, const EllipticOptions& o);
void hold_first_line(Problem& pb, const EllipticOptions& o);
void wall_gains(Problem& pb);
// Largest deviation from 90 degrees and first-cell error of the wall points' first lines.
void wall_figures(const Problem& pb, EllipticResult& result);

// The wall corrections' part of the fixed-point state and map (wall_control.cpp): their gain, the
// limits of a reversing step and the first line's residual.
class WallCorrections {
 public:
  WallCorrections(const Problem& pb, Eigen::Index wall_at);
  // P and Q of the wall points' lines from the corrections v(wall_at ...).
  void apply(Problem& pb, const Eigen::VectorXd& v) const;
  // The step from u to next, its wall part limited.
  Eigen::VectorXd limited(const Eigen::VectorXd& u, Eigen::VectorXd next) const;
  // The corrections' part of the map (zero when frozen); returns the control residual.
  double map(const Problem& pb, bool frozen, Eigen::VectorXd& f) const;
  // Remembers the step from u to next: a step that reverses it is limited.
  void remember_step(const Eigen::VectorXd& u, const Eigen::VectorXd& next);

 private:
  std::size_t nw_;
  Eigen::Index wall_at_;
  std::vector<double> lean_limit_, height_limit_;
  Eigen::VectorXd last_step_;
};

}  // namespace meshloom::structured::internal::elliptic2d
