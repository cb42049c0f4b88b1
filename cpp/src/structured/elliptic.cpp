#include "meshloom/structured/elliptic.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <Eigen/OrderingMethods>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "internal/anderson.hpp"
#include "meshloom/errors.hpp"
#include "structured/line_multigrid.hpp"
#include "structured/nested_dissection.hpp"

namespace meshloom::structured {
namespace {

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
  // Thomas-Middlecoff control from the current (initial) grid: on each boundary line the 1-D
  // control -(r_s . r_ss) / |r_s|^2 that keeps its point distribution (P on the j boundaries, Q on
  // the i boundaries; a periodic grid takes Q from its cut line), blended linearly in arc length;
  // a C-grid's wake-cut points take Q from the distribution across the cut.
  void thomas_middlecoff() {
    auto control = [&](std::size_t a, std::size_t c, std::size_t b) {  // neighbours a, b of c
      const double sx = 0.5 * (x[b] - x[a]), sy = 0.5 * (y[b] - y[a]);
      const double ssx = x[b] - 2 * x[c] + x[a], ssy = y[b] - 2 * y[c] + y[a];
      return -(sx * ssx + sy * ssy) / (sx * sx + sy * sy);
    };
    auto p_line = [&](std::size_t j) {
      std::vector<double> v(ni);
      for (std::size_t i = 0; i < ni; ++i) {
        const bool end = !periodic && (i == 0 || i + 1 == ni);
        const long I = end ? (i == 0 ? 1 : long(ni) - 2) : long(i);
        v[i] = control(node(I - 1, long(j)), node(I, long(j)), node(I + 1, long(j)));
      }
      return v;
    };
    auto q_line = [&](std::size_t i) {
      std::vector<double> v(nj);
      for (std::size_t j = 0; j < nj; ++j) {
        const std::size_t J = std::clamp<std::size_t>(j, 1, nj - 2);
        v[j] = control(at(i, J - 1), at(i, J), at(i, J + 1));
      }
      return v;
    };
    const auto p0 = p_line(0), p1 = p_line(nj - 1), q0 = q_line(0), q1 = q_line(periodic ? 0 : ni - 1);
    auto fraction = [&](std::size_t count, auto index) {  // normalized arc length along a line
      std::vector<double> s(count, 0.0);
      for (std::size_t k = 1; k < count; ++k)
        s[k] = s[k - 1] + std::hypot(x[index(k)] - x[index(k - 1)], y[index(k)] - y[index(k - 1)]);
      for (auto& v : s) v /= s.back();
      return s;
    };
    for (std::size_t i = 0; i < ni; ++i) {
      const auto eta = fraction(nj, [&](std::size_t j) { return at(i, j); });
      for (std::size_t j = 0; j < nj; ++j) P[at(i, j)] = (1 - eta[j]) * p0[i] + eta[j] * p1[i];
    }
    for (std::size_t j = 0; j < nj; ++j) {
      const auto xi = fraction(ni, [&](std::size_t i) { return at(i, j); });
      for (std::size_t i = 0; i < ni; ++i) Q[at(i, j)] = (1 - xi[i]) * q0[j] + xi[i] * q1[j];
    }
    // A wake-cut point is not on a boundary: its eta line runs on through the cut, so its Q is the
    // 1-D control across the cut (from the upper-side neighbour to the lower-side one). The blend
    // above would give it the outflow lines' value next to their corner, a one-sided stretching
    // that pushes the cut off its place (by several first cells on a symmetric C-grid).
    for (std::size_t i = 1; i + 1 < wake; ++i) Q[at(i, 0)] = control(node(long(i), -1), at(i, 0), at(i, 1));
  }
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
// the segment it was last found on, so a projection searches only a few segments around it.
struct Polyline {
  std::vector<double> x, y, s;  // points and cumulative arc length
  bool closed = false;          // the last point is the first (a periodic grid's j-line)

  double length() const { return s.back(); }
  void point(double t, double& px, double& py) const {
    if (closed) t -= length() * std::floor(t / length());
    t = std::clamp(t, 0.0, length());
    std::size_t k = std::size_t(std::upper_bound(s.begin(), s.end(), t) - s.begin());
    k = std::clamp<std::size_t>(k, 1, s.size() - 1) - 1;
    const double u = (t - s[k]) / (s[k + 1] - s[k]);
    px = x[k] + u * (x[k + 1] - x[k]);
    py = y[k] + u * (y[k + 1] - y[k]);
  }
  // Arc length of the point nearest to (px, py) on the segments within `window` of `seg`.
  double project(double px, double py, std::size_t& seg) const {
    const long segments = long(s.size()) - 1, window = 4;
    double best = 1e300, t = 0;
    std::size_t best_seg = seg;
    for (long d = -window; d <= window; ++d) {
      long k = long(seg) + d;
      if (closed)
        k = ((k % segments) + segments) % segments;
      else if (k < 0 || k >= segments)
        continue;
      const std::size_t a = std::size_t(k);
      const double ex = x[a + 1] - x[a], ey = y[a + 1] - y[a], len2 = ex * ex + ey * ey;
      const double u = std::clamp(((px - x[a]) * ex + (py - y[a]) * ey) / len2, 0.0, 1.0);
      const double dist = std::hypot(x[a] + u * ex - px, y[a] + u * ey - py);
      if (dist < best) {
        best = dist;
        best_seg = a;
        t = s[a] + u * (s[a + 1] - s[a]);
      }
    }
    seg = best_seg;
    return t;
  }
};

}  // namespace

EllipticResult elliptic_2d(const Grid2& initial, const EllipticOptions& o) {
  validate(initial, "initial grid");
  require(initial.dim == 2, "elliptic_2d needs a planar grid (ni, nj, 2)");
  require(initial.ni >= 3 && initial.nj >= 3, "elliptic_2d needs at least 3 x 3 points");
  require(o.tolerance > 0, "tolerance must be positive");
  require(o.max_iterations > 0, "max_iterations must be positive");
  require(o.smoothing_passes >= 0, "smoothing_passes must be >= 0");
  require(o.smoothing_passes_q >= -1, "smoothing_passes_q must be >= 0 (or -1: as smoothing_passes)");
  const int q_passes = o.smoothing_passes_q < 0 ? o.smoothing_passes : o.smoothing_passes_q;
  require(std::isfinite(o.wall_decay) && o.wall_decay >= 0, "wall_decay must be >= 0");
  require(std::isfinite(o.first_cell) && o.first_cell >= 0, "first_cell must be >= 0 (0 keeps the initial heights)");
  require(!(o.periodic_i && o.wake_points > 0), "a grid has either a periodic branch cut or a wake cut, not both");
  require(o.translated_pairs.empty() || (o.wake_points == 0 && !o.periodic_i),
          "translated_pairs are for a grid without a wake or branch cut");
  Solver S;
  S.ni = initial.ni;
  S.nj = initial.nj;
  S.wake = o.wake_points;
  S.periodic = o.periodic_i;
  const std::size_t ni = S.ni, nj = S.nj;
  require(o.wake_points == 0 || (o.wake_points >= 2 && 2 * o.wake_points < ni),
          "wake_points must be at least 2 and less than half of ni (" + std::to_string(ni) + ")");
  require(!o.periodic_i || ni >= 4, "a periodic grid needs at least 4 i-lines");
  const bool translated = !o.translated_pairs.empty();
  S.x.resize(ni * nj + (translated ? ni : 0));  // ghosts below the translated pairs after the points
  S.y.resize(S.x.size());
  double scale = 0;
  for (std::size_t q = 0; q < ni * nj; ++q) {
    S.x[q] = initial.xyz[2 * q];
    S.y[q] = initial.xyz[2 * q + 1];
    scale = std::max({scale, std::abs(S.x[q]), std::abs(S.y[q])});
  }
  auto gap = [&](std::size_t a, std::size_t b) { return std::hypot(S.x[a] - S.x[b], S.y[a] - S.y[b]); };
  if (S.periodic)
    for (std::size_t j = 0; j < nj; ++j)
      require(gap(S.at(0, j), S.at(ni - 1, j)) <= 1e-9 * scale,
              "periodic_i: the first and last i-lines must coincide (point j = " + std::to_string(j) + " differs)");
  for (std::size_t i = 0; i < o.wake_points; ++i)
    require(gap(S.at(i, 0), S.at(ni - 1 - i, 0)) <= 1e-9 * scale,
            "wake cut: point " + std::to_string(i) + " of j = 0 does not coincide with point " +
                std::to_string(ni - 1 - i));
  if (translated) {
    require(std::isfinite(o.translation[0]) && std::isfinite(o.translation[1]), "translation must be finite");
    S.tx = o.translation[0];
    S.ty = o.translation[1];
    S.below.assign(ni, -1);
    for (const auto& pair : o.translated_pairs) {
      const std::string name = "translated pair (" + std::to_string(pair.first) + ", " + std::to_string(pair.last) +
                               ", offset " + std::to_string(pair.offset) + ")";
      require(pair.first <= pair.last && pair.last < ni, name + ": need first <= last < ni (" + std::to_string(ni) + ")");
      require(long(pair.first) + pair.offset >= 0 && long(pair.last) + pair.offset < long(ni),
              name + ": its partners run past the ends of j = nj - 1");
      for (std::size_t i = pair.first; i <= pair.last; ++i) {
        require(S.below[i] < 0, name + ": point " + std::to_string(i) + " of j = 0 is in another pair too");
        S.below[i] = long(i) + pair.offset;
        const std::size_t partner = S.at(std::size_t(S.below[i]), nj - 1), q = S.at(i, 0);
        require(std::hypot(S.x[q] + S.tx - S.x[partner], S.y[q] + S.ty - S.y[partner]) <= 1e-9 * scale,
                name + ": point " + std::to_string(i) + " of j = 0 moved by the translation is not point " +
                    std::to_string(S.below[i]) + " of j = nj - 1");
      }
    }
  }
  S.sync_copies();  // copies exactly equal, not just within the tolerance
  double sign = 0;
  for (std::size_t i = 0; i + 1 < ni; ++i)
    for (std::size_t j = 0; j + 1 < nj; ++j) sign += S.cell_area(i, j);
  sign = sign >= 0 ? 1 : -1;
  {
    std::size_t fi, fj;
    if (S.folded(sign, fi, fj))
      throw InputError("elliptic_2d: the initial grid has a folded cell (" + std::to_string(fi) + ", " +
                       std::to_string(fj) + "); start from an unfolded grid");
  }

  const std::size_t wake = o.wake_points;
  const bool ranged = o.wall_range[0] != 0 || o.wall_range[1] != 0;
  // Its end points are corners (left out): at least one point must lie between them.
  require(!ranged || (o.wall_range[0] + 2 <= o.wall_range[1] && o.wall_range[1] < ni),
          "wall_range: need i0 + 2 <= i1 < ni (" + std::to_string(ni) + "), got (" + std::to_string(o.wall_range[0]) +
              ", " + std::to_string(o.wall_range[1]) + ")");
  require(!ranged || (wake == 0 && !S.periodic), "wall_range is for a grid without a wake or branch cut");
  // Without a range all of j = 0 would be wall, its periodic parts too.
  require(!translated || !o.wall_control || ranged, "translated_pairs under wall control need wall_range (the wall part of j = 0)");
  const bool top_ranged = o.wall_range_top[0] != 0 || o.wall_range_top[1] != 0;
  require(!top_ranged || (o.wall_range_top[0] + 2 <= o.wall_range_top[1] && o.wall_range_top[1] < ni),
          "wall_range_top: need i0 + 2 <= i1 < ni (" + std::to_string(ni) + "), got (" +
              std::to_string(o.wall_range_top[0]) + ", " + std::to_string(o.wall_range_top[1]) + ")");
  require(!top_ranged || (wake == 0 && !S.periodic), "wall_range_top is for a grid without a wake or branch cut");
  require(!top_ranged || o.wall_control, "wall_range_top picks a wall for wall control, which is off");
  // The range's end points are where the wall meets the fixed part of j = 0: corners, left out.
  const std::size_t wall_first = ranged ? o.wall_range[0] + 1 : wake ? wake : (S.periodic ? 0 : 1);
  const std::size_t wall_last = ranged ? o.wall_range[1] - 1 : wake ? ni - 1 - wake : ni - 2;  // inclusive
  const bool hold = o.wall_control && o.wall_mode == WallControl::Hold;
  const bool hilgenstock = o.wall_control && o.wall_mode == WallControl::HilgenstockWhite;

  // The wall's first line: per wall point its normal side and the requested height (the trailing-
  // edge corners of a C-grid, where the normal is undefined, are not wall points). A wall on
  // j = nj - 1 (`top`) counts its lines from there: line m off the wall is j = nj - 1 - m.
  struct WallPoint {
    std::size_t i, c, n, e, w;
    double side, height, kp = 0, kq = 0;  // kp, kq: first-line displacement per unit P, Q
    bool top = false;
    std::vector<double> reach;            // per line m off the wall: the scaling of P0 (see below)
  };
  auto line_j = [&](const WallPoint& p, std::size_t m) { return p.top ? nj - 1 - m : m; };
  std::vector<WallPoint> wall;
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
  for (std::size_t i = wall_first; i <= wall_last; ++i) {
    // A held branch cut's wall point cannot move its first line: it is not under wall control.
    if (S.periodic && !o.periodic_cut && i == 0) continue;
    add_wall_point(i, false);
  }
  if (ranged && o.wall_control && wall.empty())
    throw InputError("wall_range (" + std::to_string(o.wall_range[0]) + ", " + std::to_string(o.wall_range[1]) +
                     "): no point between its ends can be under wall control (all corners)");
  const std::size_t bottom_walls = wall.size();
  if (top_ranged)
    for (std::size_t i = o.wall_range_top[0] + 1; i < o.wall_range_top[1]; ++i) add_wall_point(i, true);
  if (top_ranged && wall.size() == bottom_walls)
    throw InputError("wall_range_top (" + std::to_string(o.wall_range_top[0]) + ", " +
                     std::to_string(o.wall_range_top[1]) + "): no point between its ends can be under wall control (all corners)");
  // Lean along the wall tangent and height along the normal of a wall point's first line.
  auto first_line = [&](const WallPoint& p, double& lean, double& height) {
    const double tx = S.x[p.e] - S.x[p.w], ty = S.y[p.e] - S.y[p.w], tl = std::hypot(tx, ty);
    const double dx = S.x[p.n] - S.x[p.c], dy = S.y[p.n] - S.y[p.c];
    lean = (tx * dx + ty * dy) / tl;
    height = p.side * (tx * dy - ty * dx) / tl;
  };

  std::vector<char> held(ni * nj, 0);
  if (hold) {
    for (const auto& p : wall) {
      const double tx = S.x[p.e] - S.x[p.w], ty = S.y[p.e] - S.y[p.w], tl = std::hypot(tx, ty);
      S.x[p.n] = S.x[p.c] - p.side * p.height * ty / tl;
      S.y[p.n] = S.y[p.c] + p.side * p.height * tx / tl;
      held[p.n] = 1;
    }
    S.sync_copies();
    std::size_t fi, fj;
    if (S.folded(sign, fi, fj))
      throw InputError("elliptic_2d: first_cell " + std::to_string(o.first_cell) + " folds cell (" +
                       std::to_string(fi) + ", " + std::to_string(fj) +
                       ") of the initial grid; start from a grid with about that first spacing");
  }

  // Sliding sides: the points between the corners, each with its inner neighbour.
  std::vector<Side> sides = o.sliding;
  std::sort(sides.begin(), sides.end());
  require(std::adjacent_find(sides.begin(), sides.end()) == sides.end(), "sliding: a side is listed twice");
  std::vector<Polyline> lines;
  struct Slider {
    std::size_t b, inner, line, seg;
  };
  std::vector<Slider> sliders;
  std::vector<char> sliding(ni * nj, 0);
  for (Side side : sides) {
    const bool along_i = side == Side::JMin || side == Side::JMax;
    require(!(S.periodic && !along_i), "sliding: i = 0 and i = ni-1 of a periodic grid are its branch cut");
    require(!(side == Side::JMin && wake > 0), "sliding: j = 0 of a C-grid holds its wake cut");
    require(!(side == Side::JMin && o.wall_control), "sliding: j = 0 is under wall control (set wall_control false)");
    require(!(side == Side::JMax && top_ranged), "sliding: j = nj - 1 is under wall control (wall_range_top)");
    require(!(along_i && translated), "sliding: j = 0 and j = nj - 1 hold translated periodic pairs");
    Polyline line;
    line.closed = along_i && S.periodic;
    const std::size_t count = along_i ? ni : nj, fixed = side == Side::IMin ? 0 : side == Side::IMax ? ni - 1
                                                        : side == Side::JMin ? 0 : nj - 1;
    auto point_of = [&](std::size_t k) { return along_i ? S.at(k, fixed) : S.at(fixed, k); };
    auto inner_of = [&](std::size_t k) {
      return side == Side::IMin ? S.at(1, k) : side == Side::IMax ? S.at(ni - 2, k)
           : side == Side::JMin ? S.at(k, 1) : S.at(k, nj - 2);
    };
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t q = point_of(k);
      line.s.push_back(k == 0 ? 0 : line.s.back() + std::hypot(S.x[q] - line.x.back(), S.y[q] - line.y.back()));
      line.x.push_back(S.x[q]);
      line.y.push_back(S.y[q]);
    }
    const std::size_t first = line.closed ? 0 : 1, last = count - 2;  // last: inclusive
    for (std::size_t k = first; k <= last; ++k) {
      sliders.push_back({point_of(k), inner_of(k), lines.size(), k});
      sliding[point_of(k)] = 1;
    }
    lines.push_back(std::move(line));
  }

  // Unknowns: interior master points not held, plus the lower copy of each wake-cut point.
  S.unknown.assign(ni * nj, -1);
  std::vector<std::size_t> points;  // (i, j) flat index of each unknown
  const std::size_t i_first = S.periodic ? 0 : 1;
  // A translated pair's j = 0 points strictly inside its range (its ends are corners of the block).
  std::vector<char> paired_inside(ni, 0), copied_inside(ni, 0);  // on j = 0 and on j = nj - 1
  for (const auto& pair : o.translated_pairs)
    for (std::size_t i = pair.first + 1; i < pair.last; ++i) {
      paired_inside[i] = 1;
      copied_inside[std::size_t(S.below[i])] = 1;
    }
  // A wall point must stay where it is: none may be a floating pair point.
  auto check_wall = [&](const std::array<std::size_t, 2>& range, const std::vector<char>& floating,
                        const std::string& name) {
    for (std::size_t i = range[0] + 1; i < range[1]; ++i)
      require(!floating[i], name + " (" + std::to_string(range[0]) + ", " + std::to_string(range[1]) +
                                ") overlaps a translated pair at point " + std::to_string(i));
  };
  if (ranged && o.wall_control) check_wall(o.wall_range, paired_inside, "wall_range");
  if (top_ranged) check_wall(o.wall_range_top, copied_inside, "wall_range_top");
  for (std::size_t i = i_first; i + 1 < ni; ++i)
    for (std::size_t j = 0; j + 1 < nj; ++j) {
      const bool cut = j == 0 && wake > 0 && i >= 1 && i + 1 < wake;
      const bool free_j0 = (cut && o.periodic_cut) || paired_inside[i];
      if ((j == 0 && !free_j0) || held[S.at(i, j)] || sliding[S.at(i, j)]) continue;
      if (S.periodic && i == 0 && !o.periodic_cut) continue;
      S.unknown[S.at(i, j)] = long(points.size());
      points.push_back(S.at(i, j));
    }
  if (translated) {
    S.unknown.resize(S.x.size(), -1);
    for (std::size_t i = 0; i < ni; ++i)
      if (S.below[i] >= 0) {  // the copy on j = nj - 1 and the ghost are their masters' unknowns
        const std::size_t partner = std::size_t(S.below[i]);
        S.unknown[S.at(partner, nj - 1)] = S.unknown[S.at(i, 0)];
        S.unknown[S.ghost(i)] = S.unknown[S.at(partner, nj - 2)];
      }
  }
  const std::size_t n = points.size();
  require(n > 0, "elliptic_2d: the grid has no interior points to solve for");
  std::vector<Solver::Stencil> stencils(n);
  for (std::size_t k = 0; k < n; ++k) stencils[k] = S.stencil(points[k] / nj, points[k] % nj);

  // Interior control, then smoothed P along eta and Q along xi.
  S.P.assign(ni * nj, 0.0);
  S.Q.assign(ni * nj, 0.0);
  if (o.interior_control && o.interior_source == InteriorControl::InitialGrid) {
    for (std::size_t k = 0; k < n; ++k) S.inverse_control(stencils[k], S.P[points[k]], S.Q[points[k]]);
    // Smoothed, a translated pair's point takes the mean control of its neighbours across the
    // pair: its own would keep the initial grid's kink there (an algebraic grid's lines meet the
    // periodic line at an angle), and across thin cells that kink is worth P ~ gamma / alpha ~
    // 1e2-1e3, which the smoothing spread into the field (NACA 6412 passage: points slid 0.19
    // chords and folded). With P unsmoothed (smoothing_passes 0) the initial grid's P and Q are
    // kept there, whatever the passes of Q.
    for (std::size_t i = 0; i < ni && o.smoothing_passes > 0; ++i)
      if (paired_inside[i] && S.unknown[S.at(i, 0)] >= 0) {
        const std::size_t q = S.at(i, 0), up = S.at(i, 1), down = S.at(std::size_t(S.below[i]), nj - 2);
        const bool u = S.unknown[up] >= 0, d = S.unknown[down] >= 0;
        if (!u && !d) continue;
        S.P[q] = u && d ? 0.5 * (S.P[up] + S.P[down]) : u ? S.P[up] : S.P[down];
        S.Q[q] = u && d ? 0.5 * (S.Q[up] + S.Q[down]) : u ? S.Q[up] : S.Q[down];
      }
  }
  if (o.interior_control && o.interior_source == InteriorControl::ThomasMiddlecoff) S.thomas_middlecoff();
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(S.P[points[k]]) || !std::isfinite(S.Q[points[k]]))
      throw InputError("elliptic_2d: the interior control is not finite at point (" + std::to_string(points[k] / nj) +
                       ", " + std::to_string(points[k] % nj) +
                       "): grid lines there have coincident points; remove them or use interior_control none");
  const std::vector<double> P_exact = S.P, Q_exact = S.Q;
  {
    std::vector<double> p2(ni * nj), q2(ni * nj);
    auto is_unknown = [&](std::size_t q) { return S.unknown[q] >= 0; };
    // A translated copy on j = nj - 1 has no control of its own: its master's (on j = 0) stands in.
    std::vector<std::size_t> control_of(ni * nj);
    for (std::size_t q = 0; q < ni * nj; ++q) control_of[q] = q;
    for (std::size_t i = 0; i < S.below.size(); ++i)
      if (S.below[i] >= 0) control_of[S.at(std::size_t(S.below[i]), nj - 1)] = S.at(i, 0);
    for (int pass = 0; pass < std::max(o.smoothing_passes, q_passes); ++pass) {
      p2 = S.P;
      q2 = S.Q;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t q = points[k], i = q / nj, j = q % nj;
        const auto& st = stencils[k];
        if (pass < o.smoothing_passes && j >= 1 && is_unknown(S.at(i, j - 1)) && is_unknown(S.at(i, j + 1)))
          p2[q] = 0.5 * S.P[q] + 0.25 * (S.P[S.at(i, j - 1)] + S.P[control_of[S.at(i, j + 1)]]);
        if (pass < q_passes && is_unknown(st.e) && is_unknown(st.w))
          q2[q] = 0.5 * S.Q[q] + 0.25 * (S.Q[st.e] + S.Q[st.w]);
      }
      S.P.swap(p2);
      S.Q.swap(q2);
    }
  }
  std::vector<double> decay(nj, 0.0);
  for (std::size_t j = 1; j < nj; ++j) decay[j] = std::exp(-o.wall_decay * double(j - 1));
  // Under wall control the smoothing fades out toward the wall as the corrections fade in: an
  // initial grid that already meets the wall targets then starts near its fixed point there.
  if (hilgenstock && o.interior_control && o.interior_source == InteriorControl::InitialGrid)
    for (const auto& p : wall)
      for (std::size_t m = 1; m + 1 < nj; ++m) {
        const std::size_t q = S.at(p.i, line_j(p, m));
        S.P[q] = decay[m] * P_exact[q] + (1 - decay[m]) * S.P[q];
        S.Q[q] = decay[m] * Q_exact[q] + (1 - decay[m]) * S.Q[q];
      }
  const std::vector<double> P_base = S.P, Q_base = S.Q;
  // P acts through alpha = |r_eta|^2, which grows by orders of magnitude off a wall: P0 is scaled
  // by alpha(first line) / alpha so that its push, not its value, decays into the field.
  if (hilgenstock)
    for (auto& p : wall) {
      const double a1 = S.metrics(S.stencil(p.i, line_j(p, 1))).alpha;
      p.reach.assign(nj, 0.0);
      for (std::size_t m = 1; m + 1 < nj; ++m)
        p.reach[m] = std::min(1.0, a1 / S.metrics(S.stencil(p.i, line_j(p, m))).alpha);
    }
  // The gains that turn the first line's lean and height error into corrections of P0 and Q0: its
  // displacement per unit P0 (along the wall) and Q0 (off it). Near a wall the rows are dominated
  // by their eta neighbours, so the grid line i responds like a chain: -u_m + n_m u_{m+1} +
  // s_m u_{m-1} = -f_m over the lines m off the wall, f_m the push of the decayed correction on
  // line m, u = 0 at both ends. A wall on j = nj - 1 turns Q's sign (its lines leave toward -eta).
  const std::size_t nw = hilgenstock ? wall.size() : 0;
  std::vector<double> sub(nj), diag(nj), sup(nj), fp(nj), fq(nj);
  for (std::size_t k = 0; k < nw; ++k) {
    auto& p = wall[k];
    const double tx = S.x[p.e] - S.x[p.w], ty = S.y[p.e] - S.y[p.w], tl = std::hypot(tx, ty);
    const double dir = p.top ? -1 : 1;
    for (std::size_t j = 1; j + 1 < nj; ++j) {  // j: the line's number m off the wall
      const auto st = S.stencil(p.i, line_j(p, j));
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

  // The fixed-point state: unknown x, y; P0 kp and Q0 kq per wall point (displacement units, so
  // that the accelerated least squares weighs them like the grid); sliding arc lengths.
  const std::size_t ns = sliders.size();
  const Eigen::Index m2 = Eigen::Index(2 * n + 2 * nw + ns);
  const Eigen::Index wall_at = Eigen::Index(2 * n), slide_at = Eigen::Index(2 * n + 2 * nw);
  auto set_state = [&](const Eigen::VectorXd& v) {
    for (std::size_t k = 0; k < n; ++k) {
      S.x[points[k]] = v(Eigen::Index(k));
      S.y[points[k]] = v(Eigen::Index(k + n));
    }
    // Both walls of a passage may act on one column: reset, then add each wall's part.
    for (std::size_t k = 0; k < nw; ++k)
      for (std::size_t j = 1; j + 1 < nj; ++j) {
        const std::size_t q = S.at(wall[k].i, j);
        S.P[q] = P_base[q];
        S.Q[q] = Q_base[q];
      }
    for (std::size_t k = 0; k < nw; ++k) {
      const auto& p = wall[k];
      const double p0 = v(wall_at + Eigen::Index(k)) / p.kp, q0 = v(wall_at + Eigen::Index(nw + k)) / p.kq;
      for (std::size_t m = 1; m + 1 < nj; ++m) {
        const std::size_t q = S.at(p.i, line_j(p, m));
        if (S.unknown[q] < 0) continue;
        S.P[q] += p0 * decay[m] * p.reach[m];
        S.Q[q] += (p.top ? -q0 : q0) * decay[m];
      }
    }
    for (std::size_t k = 0; k < ns; ++k) {
      const auto& sl = sliders[k];
      lines[sl.line].point(v(slide_at + Eigen::Index(k)), S.x[sl.b], S.y[sl.b]);
    }
    S.sync_copies();
  };
  Eigen::VectorXd u(m2), f(m2);
  for (std::size_t k = 0; k < n; ++k) {
    u(Eigen::Index(k)) = S.x[points[k]];
    u(Eigen::Index(k + n)) = S.y[points[k]];
  }
  u.segment(wall_at, Eigen::Index(2 * nw)).setZero();
  for (std::size_t k = 0; k < ns; ++k) u(slide_at + Eigen::Index(k)) = lines[sliders[k].line].s[sliders[k].seg];

  std::vector<Solver::Row> rows(n);
  Eigen::MatrixXd defect(n, 2);
  // Rows and defects of the grid equations, and the control part of the fixed-point map, at the
  // current state: returns the relative residual of both.
  // Each map step moves the wall corrections by 0.4 of the first line's miss over its response:
  // the response steepens with the move (below), so full steps overshoot; with them the NACA 0012
  // C-grid took 37 outer iterations at 350 x 100 and 74 at 1400 x 400 (the control loop, not the
  // grid equations, set the pace) and coarse thin-section O-grids (NACA 0004-0006, 250 x 80)
  // folded; at 0.4: 22-28 iterations at every size from 176 x 50 to 1400 x 400, no folds. 0.4 is
  // also the 3-D solver's gain.
  const double gain = 0.4;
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
  const double max_move = 0.5;
  std::vector<double> lean_limit(nw), height_limit(nw);
  for (std::size_t k = 0; k < nw; ++k) {
    double lean, height;
    first_line(wall[k], lean, height);
    lean_limit[k] = std::max(max_move * wall[k].height, std::abs(lean));
    height_limit[k] = std::max(max_move * wall[k].height, std::abs(wall[k].height - height));
  }
  Eigen::VectorXd last_step = Eigen::VectorXd::Zero(Eigen::Index(2 * nw));
  auto limited = [&](Eigen::VectorXd next) {  // the step from u to next, wall part limited
    for (std::size_t k = 0; k < 2 * nw; ++k) {
      const Eigen::Index a = wall_at + Eigen::Index(k);
      const double limit = k < nw ? lean_limit[k] : height_limit[k - nw];
      double step = next(a) - u(a);
      if (step * last_step(Eigen::Index(k)) < 0) step = std::clamp(step, -limit, limit);
      next(a) = u(a) + step;
    }
    return next;
  };
  // The wall corrections stop moving once the first line is within `settled` of its targets (the
  // issue's limits are 0.5 degrees and 1 %): from there on the grid equations, with P and Q fixed,
  // converge at the speed of the plain solve instead of that of the coupled control loop.
  const double settled = 1e-4;
  bool frozen = nw == 0;
  double grid_res = 0, control_res = 0;
  auto evaluate = [&] {
    grid_res = control_res = 0;
    for (std::size_t k = 0; k < n; ++k) {
      rows[k] = S.row(stencils[k]);
      const double rx = S.apply(rows[k], stencils[k], S.x), ry = S.apply(rows[k], stencils[k], S.y);
      defect(long(k), 0) = rx;
      defect(long(k), 1) = ry;
      grid_res = std::max(grid_res, std::hypot(rx, ry) / rows[k].scale);
    }
    for (std::size_t k = 0; k < nw; ++k) {
      double lean, height;
      first_line(wall[k], lean, height);
      f(wall_at + Eigen::Index(k)) = frozen ? 0 : -gain * lean;
      f(wall_at + Eigen::Index(nw + k)) = frozen ? 0 : gain * (wall[k].height - height);
      control_res = std::max(control_res, std::hypot(lean, wall[k].height - height) / wall[k].height);
    }
    double worst = std::max(grid_res, frozen ? 0.0 : control_res);
    for (std::size_t k = 0; k < ns; ++k) {
      auto& sl = sliders[k];
      const Eigen::Index at = slide_at + Eigen::Index(k);
      const double t = lines[sl.line].project(S.x[sl.inner], S.y[sl.inner], sl.seg);
      double step = t - u(at);
      if (lines[sl.line].closed) step -= lines[sl.line].length() * std::round(step / lines[sl.line].length());
      f(at) = step;
      const double spacing = std::hypot(S.x[sl.inner] - S.x[sl.b], S.y[sl.inner] - S.y[sl.b]);
      worst = std::max(worst, std::abs(step) / spacing);
    }
    return worst;
  };
  // Frozen-coefficient operator of the current rows (known neighbours are not unknowns: the
  // defect form x += A^{-1} (-r) needs only the unknown columns).
  using SpMat = Eigen::SparseMatrix<double>;
  SpMat A{Eigen::Index(n), Eigen::Index(n)};
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseLU<SpMat, Eigen::NaturalOrdering<int>> lu;
  // The LU works on the unknowns in nested-dissection order (see nested_dissection.hpp).
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> dissection{Eigen::Index(n)};
  {
    std::vector<std::pair<long, long>> position(n);
    std::vector<char> cut_open(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = points[k] / nj, j = points[k] % nj;
      position[k] = {long(i), long(j)};
      cut_open[k] = ((wake > 0 || translated) && j == 0) || (S.periodic && i == 0);
    }
    const std::vector<long> order = internal::nested_dissection(position, cut_open);
    for (std::size_t p = 0; p < n; ++p) dissection.indices()(Eigen::Index(order[p])) = int(p);
  }
  SpMat A_ordered;
  bool analyzed = false;
  int result_factorizations = 0, result_krylov = 0;
  auto assemble = [&](auto& matrix) {
    triplets.clear();
    triplets.reserve(9 * n);
    for (std::size_t k = 0; k < n; ++k) {
      const auto& st = stencils[k];
      const Solver::Row& r = rows[k];
      auto add = [&](std::size_t q, double v) {
        if (S.unknown[q] >= 0) triplets.emplace_back(long(k), S.unknown[q], v);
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
    matrix.setFromTriplets(triplets.begin(), triplets.end());
  };
  auto factorize = [&] {
    assemble(A);
    A_ordered = A.twistedBy(dissection);
    if (!analyzed) {
      // Diagonal pivots unless one is ten times smaller than its column's largest entry: the
      // rows are scaled to a unit diagonal, and pivoting away from it would spoil the ordering.
      lu.setPivotThreshold(0.1);
      lu.analyzePattern(A_ordered);
      analyzed = true;
    }
    lu.factorize(A_ordered);
    if (lu.info() != Eigen::Success) throw MeshingError("elliptic_2d: the linearized grid equations are singular");
  };
  // Multigrid on the index grid of the unknowns (a periodic grid's period is ni - 1 columns).
  bool use_multigrid = o.linear_solver == LinearSolver::Multigrid;
  internal::RowMatrix A_rows;
  internal::LineMultigrid mg;
  internal::IndexGrid index;
  index.ni = S.periodic ? ni - 1 : ni;
  index.nj = nj;
  index.periodic = S.periodic;
  index.unknown.assign(index.ni * nj, -1);  // masters only: a translated copy is not a second point of a line
  for (std::size_t k = 0; k < n; ++k) index.unknown[points[k]] = long(k);
  if (wake > 0) {
    index.partner.assign(index.ni, -1);
    for (std::size_t i = 1; i + 1 < wake; ++i)
      if (S.unknown[S.at(i, 0)] >= 0) index.partner[i] = long(ni - 1 - i);
  }
  // The hierarchy holds the full operator, P and Q terms included: built without them, it
  // preconditions five times worse where strong control (|P| up to ~200 near a C-grid's
  // outflow) dominates. The operator keeps its natural units (see line_multigrid.hpp).
  auto multigrid_setup = [&] {
    assemble(A_rows);
    mg.setup(A_rows, index);
  };
  // x and y corrections of the frozen operator: multigrid-preconditioned BiCGSTAB to 1e-2 of
  // the defect (the outer iteration lags the coefficients by more than that anyway: tighter
  // solves cost twice the Krylov iterations for the same number of outer ones), or the LU.
  auto fall_back_to_lu = [&] {  // the direct solver for the rest of the run
    use_multigrid = false;
    factorize();
    ++result_factorizations;
  };
  auto linear_solve = [&](Eigen::MatrixXd& step) -> void {
    if (use_multigrid) {
      step.resize(Eigen::Index(n), 2);
      bool ok = true;
      for (int c = 0; c < 2 && ok; ++c) {
        Eigen::VectorXd sol = Eigen::VectorXd::Zero(Eigen::Index(n));
        int its = 0;
        const Eigen::VectorXd b = defect.col(c);
        const double rel = internal::bicgstab(A_rows, mg, b, sol, 1e-2, 30, its);
        result_krylov += its;
        ok = rel <= 1e-2;
        step.col(c) = sol;
      }
      if (ok) return;
      fall_back_to_lu();
    }
    step = dissection.transpose() * lu.solve(dissection * defect);
  };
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
      if (use_multigrid) {
        try {
          multigrid_setup();
        } catch (const MeshingError&) {  // a singular smoother line or coarse level: the LU instead
          use_multigrid = false;
          factorize();
        }
      } else {
        factorize();
      }
      ++result_factorizations;
      refactor = false;
    }
    Eigen::MatrixXd step;
    linear_solve(step);
    take_correction(step);
    Eigen::VectorXd next_u = limited(anderson.next(u, f));
    set_state(next_u);
    std::size_t fi, fj;
    double omega = 1;
    if (S.folded(sign, fi, fj)) {
      // Accelerated or full steps that fold a cell are replaced by damped plain steps; if the
      // multigrid correction still folds after a few halvings, the LU's exact one takes over.
      anderson.forget();
      const int halvings_before_lu = 6, halvings = 20;
      for (int tries = 0;; ++tries) {
        if (use_multigrid && tries == halvings_before_lu) {
          set_state(u);
          evaluate();
          fall_back_to_lu();
          Eigen::MatrixXd exact;
          linear_solve(exact);
          take_correction(exact);
          omega = 1;
        }
        next_u = limited(u + omega * f);
        set_state(next_u);
        if (!S.folded(sign, fi, fj)) break;
        if (tries == halvings_before_lu + halvings) {
          std::ostringstream msg;
          msg << "elliptic_2d folded cell (" << fi << ", " << fj << ") at iteration " << it + 1
              << ": start from a better initial grid or smooth the control functions less";
          throw MeshingError(msg.str());
        }
        omega *= 0.5;
      }
    }
    last_step = next_u.segment(wall_at, Eigen::Index(2 * nw)) - u.segment(wall_at, Eigen::Index(2 * nw));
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
  result.factorizations = result_factorizations;
  result.multigrid = use_multigrid;
  result.krylov_iterations = result_krylov;
  result.residual = res;
  result.converged = res < o.tolerance;
  for (const auto& p : wall) {
    double lean, height;
    first_line(p, lean, height);
    result.wall_angle_max_deg = std::max(result.wall_angle_max_deg, std::abs(std::atan2(lean, height)) * 180 / M_PI);
    result.first_cell_max_error = std::max(result.first_cell_max_error, std::abs(height / p.height - 1));
  }
  result.grid = Grid2(ni, nj, 2);
  for (std::size_t q = 0; q < ni * nj; ++q) {
    result.grid.xyz[2 * q] = S.x[q];
    result.grid.xyz[2 * q + 1] = S.y[q];
  }
  return result;
}

}  // namespace meshloom::structured
