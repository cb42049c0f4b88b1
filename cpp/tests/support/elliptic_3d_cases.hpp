#pragma once
// Initial grids and independent measures for the 3-D elliptic solver's wall control, held walls and
// sliding margins (test_elliptic_3d_wall.cpp, test_elliptic_3d_hold.cpp, test_elliptic_3d_slide.cpp,
// test_elliptic_3d_mixed.cpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "meshloom/structured/grid.hpp"
#include "meshloom/structured/stretching.hpp"
#include "vec3.hpp"

namespace meshloom::test {

inline Vec3 point(const structured::Grid3& g, std::size_t i, std::size_t j, std::size_t k) {
  const double* p = g.at(i, j, k);
  return {p[0], p[1], p[2]};
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Patch |x|, |y| <= z of the spherical shell 1 <= r <= 3, radii clustered to r = 1, directions
// sheared and twisted about z by an amount that vanishes on both spheres: lines leave r = 1 about
// 45 degrees off its normal.
inline structured::Grid3 twisted_shell(std::size_t n, std::size_t nk, double twist = 0.6, double shear = 0.3) {
  structured::Grid3 g(n, n, nk);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < nk; ++k) {
        const double a = -1 + 2 * double(i) / double(n - 1), b = -1 + 2 * double(j) / double(n - 1);
        const double s = (std::exp(4 * double(k) / double(nk - 1)) - 1) / (std::exp(4.0) - 1);
        const double h = 4 * s * (1 - s), t = twist * h;
        const double x0 = std::tan(M_PI / 4 * (a + shear * h * (1 - a * a))), y0 = std::tan(M_PI / 4 * b);
        const double x = x0 * std::cos(t) - y0 * std::sin(t), y = x0 * std::sin(t) + y0 * std::cos(t);
        const double r = (1 + 2 * s) / std::sqrt(x * x + y * y + 1);
        double* p = g.at(i, j, k);
        p[0] = r * x;
        p[1] = r * y;
        p[2] = r;
      }
  return g;
}

// Cylindrical annulus 1 <= r <= 3, 0 <= z <= 1: i around (periodic, clockwise: right-handed), j out
// (clustered to r = 1), k up; radial lines sheared around by an amount that vanishes on both
// cylinders and varies with z, so the lines kink where the initial grid's shear profile does. z is
// uniform, or clustered to z = 0 with a first spacing first_z if that is > 0 (a boundary layer on kmin).
inline structured::Grid3 sheared_annulus(std::size_t ni, std::size_t nj, std::size_t nk, double shear = 0.4,
                                         double first_z = 0) {
  structured::Grid3 g(ni, nj, nk);
  const std::vector<double> zs = first_z > 0 ? structured::tanh_one_sided(nk, first_z, 1) : structured::uniform(nk);
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j)
      for (std::size_t k = 0; k < nk; ++k) {
        const double u = double(i % (ni - 1)) / double(ni - 1), z = zs[k];
        const double s = (std::exp(3 * double(j) / double(nj - 1)) - 1) / (std::exp(3.0) - 1);
        const double t = -2 * M_PI * u + shear * 4 * s * (1 - s) * (1 + 0.5 * std::sin(M_PI * z)), r = 1 + 2 * s;
        double* p = g.at(i, j, k);
        p[0] = r * std::cos(t);
        p[1] = r * std::sin(t);
        p[2] = z;
      }
  return g;
}

// The parallelepiped 0 <= x <= 1, s x <= y <= 1 + s x, 0 <= z <= 1 on a uniform n^3 lattice: every
// face planar, the face x = 0 the unit square's lattice (face coordinates (u, v) = (n - 1) (y, z)),
// the i-lines atan(s) off its normal, so from the row next to its y = 1 edge the foot of the
// perpendicular lies (s - 1) index steps past that edge for s > 1.
inline structured::Grid3 slanted_box(std::size_t n, double s) {
  structured::Grid3 g(n, n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k) {
        const double x = double(i) / double(n - 1);
        double* p = g.at(i, j, k);
        p[0] = x;
        p[1] = double(j) / double(n - 1) + s * x;
        p[2] = double(k) / double(n - 1);
      }
  return g;
}

// The smallest corner Jacobian det[E_i, E_j, E_k] over all cells, signed positive for unfolded
// right-handed cells.
inline double min_corner_jacobian(const structured::Grid3& g) {
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < g.ni; ++i)
    for (std::size_t j = 0; j + 1 < g.nj; ++j)
      for (std::size_t k = 0; k + 1 < g.nk; ++k)
        for (int c = 0; c < 8; ++c) {
          const std::size_t b[3] = {std::size_t(c & 1), std::size_t((c >> 1) & 1), std::size_t((c >> 2) & 1)};
          const Vec3 o = point(g, i + b[0], j + b[1], k + b[2]);
          Vec3 e[3];
          double sign = 1;
          for (int d = 0; d < 3; ++d) {
            std::size_t f[3] = {b[0], b[1], b[2]};
            f[d] = 1 - f[d];
            e[d] = minus(point(g, i + f[0], j + f[1], k + f[2]), o);
            if (b[d]) sign = -sign;
          }
          worst = std::min(worst, sign * dot(e[0], cross(e[1], e[2])));
        }
  return worst;
}

// The largest turn (degrees) of a grid line at a point: the angle between its two edges through
// the point, over the three lines, at every point off the boundary faces (periodic in i: all
// around, wrapping) whose index along `axis` is at least `from` (the points a solve moved).
inline double max_turn_deg(const structured::Grid3& g, bool periodic_i, std::size_t axis, std::size_t from) {
  const std::size_t n[3] = {g.ni, g.nj, g.nk};
  double worst = 0;
  for (std::size_t i = periodic_i ? 0 : 1; i + 1 < n[0]; ++i)
    for (std::size_t j = 1; j + 1 < n[1]; ++j)
      for (std::size_t k = 1; k + 1 < n[2]; ++k) {
        const std::size_t c[3] = {i, j, k};
        if (c[axis] < from) continue;
        for (std::size_t d = 0; d < 3; ++d) {
          std::size_t lo[3] = {i, j, k}, hi[3] = {i, j, k};
          lo[d] = d == 0 && periodic_i && i == 0 ? n[0] - 2 : c[d] - 1;
          hi[d] = c[d] + 1;
          const Vec3 p = point(g, i, j, k);
          const Vec3 a = minus(p, point(g, lo[0], lo[1], lo[2])), b = minus(point(g, hi[0], hi[1], hi[2]), p);
          const double cosine = std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0);
          worst = std::max(worst, std::acos(cosine) * 180 / M_PI);
        }
      }
  return worst;
}

// Every point of the grids with index along `axis` in [lo, hi] is bit-identical (held slabs).
inline bool same_slab(const structured::Grid3& a, const structured::Grid3& b, std::size_t axis, std::size_t lo,
                      std::size_t hi) {
  for (std::size_t i = 0; i < a.ni; ++i)
    for (std::size_t j = 0; j < a.nj; ++j)
      for (std::size_t k = 0; k < a.nk; ++k) {
        const std::size_t c[3] = {i, j, k};
        if (c[axis] < lo || c[axis] > hi) continue;
        for (int x = 0; x < 3; ++x)
          if (a.at(i, j, k)[x] != b.at(i, j, k)[x]) return false;
      }
  return true;
}

}  // namespace meshloom::test
