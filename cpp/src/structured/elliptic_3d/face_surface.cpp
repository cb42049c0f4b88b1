#include "structured/elliptic_3d/face_surface.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "meshloom/errors.hpp"

namespace meshloom::structured::internal {
namespace {

using Vec3 = FaceSurface::Vec3;
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// A bilinear quad X(s, t) = p00 + s eu + t ev + s t w.
struct Quad {
  Vec3 p00, eu, ev, w;
  Vec3 at(double s, double t) const {
    Vec3 x;
    for (int c = 0; c < 3; ++c) x[std::size_t(c)] = p00[std::size_t(c)] + s * eu[std::size_t(c)] + t * ev[std::size_t(c)] + s * t * w[std::size_t(c)];
    return x;
  }
  Vec3 du(double t) const { return {eu[0] + t * w[0], eu[1] + t * w[1], eu[2] + t * w[2]}; }
  Vec3 dv(double s) const { return {ev[0] + s * w[0], ev[1] + s * w[1], ev[2] + s * w[2]}; }
};

}  // namespace

FaceSurface::FaceSurface(std::size_t nu, std::size_t nv, std::vector<Vec3> points, std::array<bool, 2> periodic)
    : n_{nu, nv}, periodic_(periodic), p_(std::move(points)) {
  for (int d = 0; d < 2; ++d) {
    const std::size_t need = periodic_[std::size_t(d)] ? 3 : 2;
    require(n_[std::size_t(d)] >= need, std::string("FaceSurface needs at least ") + std::to_string(need) +
                                            " points in " + (d == 0 ? "u" : "v") + ", got " +
                                            std::to_string(n_[std::size_t(d)]));
  }
  require(p_.size() == nu * nv, "FaceSurface: " + std::to_string(p_.size()) + " points for a " + std::to_string(nu) +
                                    " x " + std::to_string(nv) + " face");
  for (const Vec3& x : p_) require_finite(x.data(), 3, "FaceSurface points");
}

long FaceSurface::quad(double w, int d) const {
  const long q = long(std::floor(w)), last = long(n_[std::size_t(d)]) - 2;
  return periodic_[std::size_t(d)] ? q : std::clamp(q, 0L, last);
}

const Vec3& FaceSurface::at(long a, long b) const {
  const long idx[2] = {a, b};
  std::size_t c[2];
  for (int d = 0; d < 2; ++d) {
    const long n = long(n_[std::size_t(d)]);
    if (periodic_[std::size_t(d)]) {
      const long period = n - 1;
      c[d] = std::size_t(((idx[d] % period) + period) % period);
    } else {
      c[d] = std::size_t(std::clamp(idx[d], 0L, n - 1));
    }
  }
  return p_[c[0] * n_[1] + c[1]];
}

namespace {
Quad quad_of(const Vec3& p00, const Vec3& p10, const Vec3& p01, const Vec3& p11) {
  Quad q{p00, sub(p10, p00), sub(p01, p00), {}};
  for (int c = 0; c < 3; ++c) q.w[std::size_t(c)] = p11[std::size_t(c)] - p10[std::size_t(c)] - p01[std::size_t(c)] + p00[std::size_t(c)];
  return q;
}
}  // namespace

Vec3 FaceSurface::point(double u, double v) const {
  if (!periodic_[0]) u = std::clamp(u, 0.0, double(n_[0] - 1));
  if (!periodic_[1]) v = std::clamp(v, 0.0, double(n_[1] - 1));
  const long a = quad(u, 0), b = quad(v, 1);
  return quad_of(at(a, b), at(a + 1, b), at(a, b + 1), at(a + 1, b + 1)).at(u - double(a), v - double(b));
}

Vec3 FaceSurface::normal(double u, double v) const {
  if (!periodic_[0]) u = std::clamp(u, 0.0, double(n_[0] - 1));
  if (!periodic_[1]) v = std::clamp(v, 0.0, double(n_[1] - 1));
  const long a = quad(u, 0), b = quad(v, 1);
  const Quad Q = quad_of(at(a, b), at(a + 1, b), at(a, b + 1), at(a + 1, b + 1));
  Vec3 nrm = cross(Q.du(v - double(b)), Q.dv(u - double(a)));
  const double len = std::sqrt(dot(nrm, nrm));
  return len > 0 ? Vec3{nrm[0] / len, nrm[1] / len, nrm[2] / len} : nrm;
}

double FaceSurface::project_quad(long a, long b, const Vec3& q, double& s, double& t) const {
  const Quad Q = quad_of(at(a, b), at(a + 1, b), at(a, b + 1), at(a + 1, b + 1));
  s = std::clamp(s, 0.0, 1.0);
  t = std::clamp(t, 0.0, 1.0);
  Vec3 r = sub(Q.at(s, t), q);
  double d2 = dot(r, r);
  for (int it = 0; it < 20; ++it) {
    const Vec3 xs = Q.du(t), xt = Q.dv(s);
    const double gs = dot(xs, r), gt = dot(xt, r);
    const double hss = dot(xs, xs), htt = dot(xt, xt), gn = dot(xs, xt);
    // A bound is active where the gradient pushes the foot out of the quad.
    const bool free_s = !((s <= 0 && gs > 0) || (s >= 1 && gs < 0));
    const bool free_t = !((t <= 0 && gt > 0) || (t >= 1 && gt < 0));
    double ds = 0, dt = 0;
    if (free_s && free_t) {
      // Newton on |X - q|^2 / 2; where its Hessian is not positive (far off a strongly warped
      // quad) Gauss-Newton, whose matrix is the quad's metric.
      double hst = gn + dot(Q.w, r), det = hss * htt - hst * hst;
      if (!(det > 1e-12 * hss * htt)) {
        hst = gn;
        det = hss * htt - hst * hst;
      }
      if (!(det > 0)) break;  // a degenerate quad
      ds = -(htt * gs - hst * gt) / det;
      dt = -(hss * gt - hst * gs) / det;
    } else if (free_s && hss > 0) {
      ds = -gs / hss;
    } else if (free_t && htt > 0) {
      dt = -gt / htt;
    } else {
      break;  // a corner of the quad is the foot
    }
    // Damped until the distance does not grow (the bilinear map is not quadratic).
    double step = 1, s1 = s, t1 = t, e2 = d2;
    Vec3 r1 = r;
    for (int half = 0; half < 8; ++half, step *= 0.5) {
      s1 = std::clamp(s + step * ds, 0.0, 1.0);
      t1 = std::clamp(t + step * dt, 0.0, 1.0);
      r1 = sub(Q.at(s1, t1), q);
      e2 = dot(r1, r1);
      if (e2 <= d2) break;
    }
    if (!(e2 <= d2)) break;
    const double moved = std::abs(s1 - s) + std::abs(t1 - t);
    s = s1;
    t = t1;
    r = r1;
    d2 = e2;
    if (moved < 1e-15) break;
  }
  return d2;
}

Vec3 FaceSurface::project(const Vec3& q, double& u, double& v, int window) const {
  require_finite(q.data(), 3, "FaceSurface::project point");
  require(std::isfinite(u) && std::isfinite(v), "FaceSurface::project: (u, v) must be finite");
  require(window >= 0, "FaceSurface::project: window must be >= 0");
  if (!periodic_[0]) u = std::clamp(u, 0.0, double(n_[0] - 1));
  if (!periodic_[1]) v = std::clamp(v, 0.0, double(n_[1] - 1));
  const long a0 = quad(u, 0), b0 = quad(v, 1);
  long a = a0, b = b0;
  double s = u - double(a), t = v - double(b);
  double best = project_quad(a, b, q, s, t);
  auto inside = [&](long c, int d, long start) {
    if (std::abs(c - start) > window) return false;
    return periodic_[std::size_t(d)] || (c >= 0 && c <= long(n_[std::size_t(d)]) - 2);
  };
  // Descent over the quads: move to the nearest neighbour across the sides the foot touches.
  for (int move = 0; move < 8 * (window + 1); ++move) {
    const int lo_s = s <= 0 ? -1 : 0, hi_s = s >= 1 ? 1 : 0, lo_t = t <= 0 ? -1 : 0, hi_t = t >= 1 ? 1 : 0;
    double next = best, ns = s, nt = t;
    long na = a, nb = b;
    for (int da = lo_s; da <= hi_s; ++da)
      for (int db = lo_t; db <= hi_t; ++db) {
        if ((da == 0 && db == 0) || !inside(a + da, 0, a0) || !inside(b + db, 1, b0)) continue;
        double cs = s - da, ct = t - db;
        const double d2 = project_quad(a + da, b + db, q, cs, ct);
        if (d2 < next * (1 - 1e-12)) {
          next = d2;
          na = a + da;
          nb = b + db;
          ns = cs;
          nt = ct;
        }
      }
    if (na == a && nb == b) break;
    a = na;
    b = nb;
    s = ns;
    t = nt;
    best = next;
  }
  u = double(a) + s;
  v = double(b) + t;
  return quad_of(at(a, b), at(a + 1, b), at(a, b + 1), at(a + 1, b + 1)).at(s, t);
}

}  // namespace meshloom::structured::internal
