// elliptic_2d's set-up: the initial grid with its checks, cuts and orientation, and the interior
// control functions (see state.hpp for the parts).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "meshloom/errors.hpp"
#include "structured/elliptic/state.hpp"

namespace meshloom::structured::internal::elliptic2d {

Problem load(const Grid2& initial, const EllipticOptions& o) {
  validate(initial, "initial grid");
  require(initial.dim == 2, "elliptic_2d needs a planar grid (ni, nj, 2)");
  require(initial.ni >= 3 && initial.nj >= 3, "elliptic_2d needs at least 3 x 3 points");
  require(o.tolerance > 0, "tolerance must be positive");
  require(o.max_iterations > 0, "max_iterations must be positive");
  require(o.smoothing_passes >= 0, "smoothing_passes must be >= 0");
  require(o.smoothing_passes_q >= -1, "smoothing_passes_q must be >= 0 (or -1: as smoothing_passes)");
  require(std::isfinite(o.wall_decay) && o.wall_decay >= 0, "wall_decay must be >= 0");
  require(std::isfinite(o.first_cell) && o.first_cell >= 0, "first_cell must be >= 0 (0 keeps the initial heights)");
  require(!(o.periodic_i && o.wake_points > 0), "a grid has either a periodic branch cut or a wake cut, not both");
  require(o.translated_pairs.empty() || (o.wake_points == 0 && !o.periodic_i),
          "translated_pairs are for a grid without a wake or branch cut");
  Problem pb;
  Solver& S = pb.S;
  S.ni = initial.ni;
  S.nj = initial.nj;
  S.wake = o.wake_points;
  S.periodic = o.periodic_i;
  const std::size_t ni = S.ni, nj = S.nj;
  require(o.wake_points == 0 || (o.wake_points >= 2 && 2 * o.wake_points < ni),
          "wake_points must be at least 2 and less than half of ni (" + std::to_string(ni) + ")");
  require(!o.periodic_i || ni >= 4, "a periodic grid needs at least 4 i-lines");
  pb.translated = !o.translated_pairs.empty();
  S.x.resize(ni * nj + (pb.translated ? ni : 0));  // ghosts below the translated pairs after the points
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
  if (pb.translated) pair_translated_points(pb, o, scale);
  S.sync_copies();  // copies exactly equal, not just within the tolerance
  double sign = 0;
  for (std::size_t i = 0; i + 1 < ni; ++i)
    for (std::size_t j = 0; j + 1 < nj; ++j) sign += S.cell_area(i, j);
  pb.sign = sign >= 0 ? 1 : -1;
  {
    std::size_t fi, fj;
    if (S.folded(pb.sign, fi, fj))
      throw InputError("elliptic_2d: the initial grid has a folded cell (" + std::to_string(fi) + ", " +
                       std::to_string(fj) + "); start from an unfolded grid");
  }
  return pb;
}

// Thomas-Middlecoff control from the current (initial) grid: on each boundary line the 1-D
// control -(r_s . r_ss) / |r_s|^2 that keeps its point distribution (P on the j boundaries, Q on
// the i boundaries; a periodic grid takes Q from its cut line), blended linearly in arc length;
// a C-grid's wake-cut points take Q from the distribution across the cut.
void Solver::thomas_middlecoff() {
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

void set_interior_control(Problem& pb, const EllipticOptions& o) {
  Solver& S = pb.S;
  const std::size_t ni = S.ni, nj = S.nj, n = pb.points.size();
  const auto& points = pb.points;
  const auto& stencils = pb.stencils;
  const int q_passes = o.smoothing_passes_q < 0 ? o.smoothing_passes : o.smoothing_passes_q;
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
      if (pb.paired_inside[i] && S.unknown[S.at(i, 0)] >= 0) {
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
  pb.decay.assign(nj, 0.0);
  for (std::size_t j = 1; j < nj; ++j) pb.decay[j] = std::exp(-o.wall_decay * double(j - 1));
  // Under wall control the smoothing fades out toward the wall as the corrections fade in: an
  // initial grid that already meets the wall targets then starts near its fixed point there.
  if (pb.hilgenstock && o.interior_control && o.interior_source == InteriorControl::InitialGrid)
    for (const auto& p : pb.wall)
      for (std::size_t m = 1; m + 1 < nj; ++m) {
        const std::size_t q = S.at(p.i, line_j(nj, p, m));
        S.P[q] = pb.decay[m] * P_exact[q] + (1 - pb.decay[m]) * S.P[q];
        S.Q[q] = pb.decay[m] * Q_exact[q] + (1 - pb.decay[m]) * S.Q[q];
      }
  pb.P_base = S.P;
  pb.Q_base = S.Q;
}

}  // namespace meshloom::structured::internal::elliptic2d
