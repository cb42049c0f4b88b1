#include "structured/elliptic_3d/thomas_middlecoff.hpp"

#include <cmath>
#include <string>

#include "meshloom/errors.hpp"

namespace meshloom::structured::internal {

namespace {

using Vec3 = std::array<double, 3>;
using Index = std::array<std::size_t, 3>;

struct Block {
  const std::vector<Vec3>& p;
  Index n;
  std::array<bool, 3> periodic;

  std::size_t at(const Index& q) const { return (q[0] * n[1] + q[1]) * n[2] + q[2]; }
  // The neighbour of q one index step along d (s = +-1); periodic directions wrap past their cut
  // (plane n_d - 1 is plane 0), open ones are one-sided at their ends (the caller shifts).
  Index step(Index q, int d, int s) const {
    const std::size_t m = n[std::size_t(d)];
    std::size_t& v = q[std::size_t(d)];
    if (periodic[std::size_t(d)])
      v = s > 0 ? (v + 1) % (m - 1) : (v + m - 2) % (m - 1);
    else
      v = std::size_t(long(v) + s);
    return q;
  }
  // The 1-D control along d at q: -(r_d . r_dd) / |r_d|^2 by central differences, at an open end
  // the value one point in.
  double control(Index q, int d) const {
    const std::size_t dd = std::size_t(d);
    if (!periodic[dd]) q[dd] = std::min(std::max<std::size_t>(q[dd], 1), n[dd] - 2);
    const Vec3 &a = p[at(step(q, d, -1))], &c = p[at(q)], &b = p[at(step(q, d, 1))];
    double ss = 0, sdd = 0;
    for (std::size_t x = 0; x < 3; ++x) {
      const double s1 = 0.5 * (b[x] - a[x]), s2 = b[x] - 2 * c[x] + a[x];
      ss += s1 * s1;
      sdd += s1 * s2;
    }
    if (!(ss > 0))
      throw InputError("Thomas-Middlecoff control: the grid line along index direction " + std::to_string(d) +
                       " through (" + std::to_string(q[0]) + ", " + std::to_string(q[1]) + ", " +
                       std::to_string(q[2]) + ") has coincident points");
    return -sdd / ss;
  }
  // Normalized arc length along the e-line through each point (0 at e = 0, 1 at e = n_e - 1).
  std::vector<double> fractions(int e) const {
    const std::size_t de = std::size_t(e);
    std::vector<double> u(p.size(), 0.0);
    Index q{};
    for (q[0] = 0; q[0] < n[0]; ++q[0])
      for (q[1] = 0; q[1] < n[1]; ++q[1])
        for (q[2] = 0; q[2] < n[2]; ++q[2]) {
          if (q[de] != 0) continue;
          double s = 0;
          Index r = q;
          for (std::size_t l = 1; l < n[de]; ++l) {
            const Index before = r;
            r[de] = l;
            const Vec3 &a = p[at(before)], &b = p[at(r)];
            s += std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]));
            u[at(r)] = s;
          }
          for (std::size_t l = 1; l < n[de]; ++l) {
            r[de] = l;
            u[at(r)] = s > 0 ? u[at(r)] / s : double(l) / double(n[de] - 1);
          }
        }
    return u;
  }
};

}  // namespace

std::vector<std::array<double, 3>> thomas_middlecoff_3d(const std::vector<std::array<double, 3>>& p,
                                                        const std::array<std::size_t, 3>& n,
                                                        const std::array<bool, 3>& periodic) {
  const Block B{p, n, periodic};
  std::vector<Vec3> ctl(p.size(), Vec3{0, 0, 0});
  std::array<std::vector<double>, 3> frac;
  for (int e = 0; e < 3; ++e)
    if (!periodic[std::size_t(e)]) frac[std::size_t(e)] = B.fractions(e);
  for (int d = 0; d < 3; ++d) {
    const int e = (d + 1) % 3, f = (d + 2) % 3;
    const std::size_t de = std::size_t(e), df = std::size_t(f);
    const bool open_e = !periodic[de], open_f = !periodic[df];
    const std::size_t last_e = n[de] - 1, last_f = n[df] - 1;
    Index q{};
    for (q[0] = 0; q[0] < n[0]; ++q[0])
      for (q[1] = 0; q[1] < n[1]; ++q[1])
        for (q[2] = 0; q[2] < n[2]; ++q[2]) {
          // The control of the d-line at (e index a, f index b), the d index of q.
          auto line = [&](std::size_t a, std::size_t b) {
            Index r = q;
            r[de] = a;
            r[df] = b;
            return B.control(r, d);
          };
          double v;
          if (open_e && open_f) {
            const double u = frac[de][B.at(q)], w = frac[df][B.at(q)];
            const std::size_t a = q[de], b = q[df];
            v = (1 - u) * line(0, b) + u * line(last_e, b) + (1 - w) * line(a, 0) + w * line(a, last_f) -
                ((1 - u) * (1 - w) * line(0, 0) + u * (1 - w) * line(last_e, 0) + (1 - u) * w * line(0, last_f) +
                 u * w * line(last_e, last_f));
          } else if (open_e) {
            const double u = frac[de][B.at(q)];
            v = (1 - u) * line(0, q[df]) + u * line(last_e, q[df]);
          } else if (open_f) {
            const double w = frac[df][B.at(q)];
            v = (1 - w) * line(q[de], 0) + w * line(q[de], last_f);
          } else {
            v = line(0, 0);
          }
          ctl[B.at(q)][std::size_t(d)] = v;
        }
  }
  return ctl;
}

}  // namespace meshloom::structured::internal
