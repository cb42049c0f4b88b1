#include "meshloom/image/boundary_points.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "internal/parallel.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::image {
namespace {

void check_geometry(const VoxelGeometry& g) {
  for (int a = 0; a < 3; ++a) {
    require(g.size[a] >= 1, "boundary_points: the volume is empty along axis " + std::to_string(a));
    require(std::isfinite(g.spacing[a]) && g.spacing[a] > 0,
            "boundary_points: spacing must be positive and finite along axis " + std::to_string(a));
    require(std::isfinite(g.origin[a]), "boundary_points: origin must be finite");
  }
  const auto& d = g.direction;
  require_finite(d.data(), 9, "boundary_points direction");
  const double det = d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) +
                     d[2] * (d[3] * d[7] - d[4] * d[6]);
  require(std::abs(std::abs(det) - 1.0) < 1e-6, "boundary_points: direction must be orthonormal (|det| = 1)");
}

}  // namespace

double cylinder_peak_radius(double rho) {
  require(std::isfinite(rho) && rho >= 0, "cylinder_peak_radius: the radius / sigma must be finite and >= 0");
  if (rho < 1e-6) return 1.0;
  // Beyond this the Bessel functions overflow; the asymptotic series is exact to ~1e-5 there.
  if (rho > 20) return rho - 1 / (2 * rho) + 1 / (8 * rho * rho * rho);
  // h(r) = rho I1'(r rho) / I1(r rho) - r is positive below the peak (h ~ 1/r - r near 0) and
  // negative beyond rho + 2 (I1' / I1 < 1): bisect.
  auto h = [&](double r) {
    const double x = r * rho;
    const double i1 = std::cyl_bessel_i(1.0, x);
    const double d1 = 0.5 * (std::cyl_bessel_i(0.0, x) + std::cyl_bessel_i(2.0, x));
    return rho * d1 / i1 - r;
  };
  double lo = 1e-9, hi = rho + 2;
  for (int it = 0; it < 100 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (h(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

// cylinder_peak_radius(rho) by Newton's method from `start`, a neighbour's peak (a few steps
// instead of the bisection's ~45), or the bisection itself when Newton does not settle.
double peak_radius_from(double rho, double start) {
  double r = start;
  for (int it = 0; it < 20; ++it) {
    const double x = r * rho;
    const double i1 = std::cyl_bessel_i(1.0, x);
    const double d1 = 0.5 * (std::cyl_bessel_i(0.0, x) + std::cyl_bessel_i(2.0, x));
    const double d2 = ((x * x + 1) * i1 - x * d1) / (x * x);  // the modified Bessel equation
    const double ratio = d1 / i1;
    const double h = rho * ratio - r, slope = rho * rho * (d2 / i1 - ratio * ratio) - 1;
    const double next = r - h / slope;
    if (!std::isfinite(next) || next <= 0 || next > rho + 2) break;
    if (std::abs(next - r) < 1e-13) return next;
    r = next;
  }
  return cylinder_peak_radius(rho);
}

}  // namespace

double cylinder_radius_from_peak(double peak) {
  require(std::isfinite(peak) && peak >= 0, "cylinder_radius_from_peak: the peak / sigma must be finite and >= 0");
  constexpr double step = 0.005, top = 20;
  // r*(rho) at rho = 0, step, ..., top: rises from 1 (checked once, so the interpolation is an inverse).
  static const std::vector<double> forward = [] {
    std::vector<double> r(std::size_t(std::lround(top / step)) + 1);
    r[0] = cylinder_peak_radius(0.0);
    for (std::size_t n = 1; n < r.size(); ++n) r[n] = peak_radius_from(double(n) * step, r[n - 1]);
    for (std::size_t n = 1; n < r.size(); ++n)
      if (!(r[n] > r[n - 1])) throw std::logic_error("cylinder_peak_radius is not increasing");
    return r;
  }();
  if (peak <= forward.front()) return 0.0;
  if (peak >= forward.back()) {
    // Newton on rho - 1/(2 rho) + 1/(8 rho^3) = peak, from its first-order inverse.
    double rho = peak + 1 / (2 * peak);
    for (int it = 0; it < 8; ++it) {
      const double f = rho - 1 / (2 * rho) + 1 / (8 * rho * rho * rho) - peak;
      rho -= f / (1 + 1 / (2 * rho * rho) - 3 / (8 * rho * rho * rho * rho));
    }
    return rho;
  }
  const std::size_t n = std::size_t(std::upper_bound(forward.begin(), forward.end(), peak) - forward.begin());
  const double f = (peak - forward[n - 1]) / (forward[n] - forward[n - 1]);
  return (double(n - 1) + f) * step;
}

CylinderPeakShift max_cylinder_peak_shift() {
  // rho - r*(rho) rises from -1 at rho = 0 to one maximum and decays as 1 / (2 rho): golden section.
  static const CylinderPeakShift best = [] {
    auto shift_at = [](double rho) { return rho - cylinder_peak_radius(rho); };
    const double phi = 0.5 * (std::sqrt(5.0) - 1);
    double a = 0.5, b = 8;
    double c = b - phi * (b - a), d = a + phi * (b - a);
    for (int it = 0; it < 80; ++it) {
      if (shift_at(c) > shift_at(d)) b = d;
      else a = c;
      c = b - phi * (b - a), d = a + phi * (b - a);
    }
    const double rho = 0.5 * (a + b);
    return CylinderPeakShift{rho, shift_at(rho)};
  }();
  return best;
}

void correct_for_curvature(BoundaryPoints& result) {
  const std::size_t total = result.points.size();
  if (result.normals.size() != total || result.mean_curvature.size() != total || result.width.size() != total)
    throw InputError("correct_for_curvature: points, normals, mean curvatures and widths differ in number");
  if (total == 0) return;
  // One blur for the whole image (scanner plus filter): the median width, robust to noisy fits.
  std::vector<double> widths = result.width;
  std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
  const double blur = widths[widths.size() / 2];
  // Thin vessels: the first-order shift blur^2 * H overshoots (1/H is near the blur there), so it
  // is capped at its value on the cylinder with the largest true shift (see BoundaryOptions).
  const CylinderPeakShift worst = max_cylinder_peak_shift();
  const double cap = blur / (2 * cylinder_peak_radius(worst.radius_over_sigma));
  for (std::size_t p = 0; p < total; ++p) {
    const double shift = std::min(blur * blur * result.mean_curvature[p], cap);
    for (int c = 0; c < 3; ++c) result.points[p][c] += shift * result.normals[p][c];
  }
}

BoundaryPoints boundary_points(const float* gi, const float* gj, const float* gk, const VoxelGeometry& g,
                               const BoundaryOptions& options, const ProgressCallback& callback) {
  check_geometry(g);
  const double threshold = options.threshold;
  require(gi && gj && gk, "boundary_points: missing gradient component");
  require(std::isfinite(threshold) && threshold >= 0,
          "boundary_points: the threshold must be finite and >= 0, got " + std::to_string(threshold));
  const std::size_t nx = g.size[0], ny = g.size[1], nz = g.size[2];
  const std::size_t plane = nx * ny;
  const double t2 = threshold * threshold;
  const std::array<double, 3> inv_spacing{1 / g.spacing[0], 1 / g.spacing[1], 1 / g.spacing[2]};

  auto magnitude = [&](std::size_t q) {
    return std::sqrt(double(gi[q]) * gi[q] + double(gj[q]) * gj[q] + double(gk[q]) * gk[q]);
  };
  // Magnitude at the continuous index base + offset by trilinear interpolation; on a cube face one offset is an integer, so this is the face's bilinear one.
  // Corners with zero weight are not read: they may lie outside the volume.
  auto interpolate = [&](const std::array<long, 3>& base, const std::array<double, 3>& offset) {
    std::array<long, 3> lo;
    std::array<double, 3> frac;
    for (int a = 0; a < 3; ++a) {
      const double c = double(base[a]) + offset[a];
      const double f = std::floor(c);
      lo[a] = long(f);
      frac[a] = c - f;
    }
    double sum = 0;
    for (int corner = 0; corner < 8; ++corner) {
      double w = 1;
      std::array<long, 3> at = lo;
      for (int a = 0; a < 3; ++a) {
        if (corner >> a & 1) {
          w *= frac[a];
          ++at[a];
        } else {
          w *= 1 - frac[a];
        }
      }
      if (w == 0) continue;
      sum += w * magnitude(std::size_t(at[0]) + nx * (std::size_t(at[1]) + ny * std::size_t(at[2])));
    }
    return sum;
  };
  // Mean curvature of the isophote through voxel q: half the divergence of the unit normal field
  // -grad / |grad|, by central differences (q is an interior voxel).
  auto mean_curvature = [&](std::size_t q) {
    const float* comp[3] = {gi, gj, gk};
    const std::size_t stride[3] = {1, nx, plane};
    double divergence = 0;
    for (int a = 0; a < 3; ++a) {
      const std::size_t up = q + stride[a], down = q - stride[a];
      const double mu = magnitude(up), md = magnitude(down);
      const double nu = mu > 0 ? -comp[a][up] / mu : 0.0, nd = md > 0 ? -comp[a][down] / md : 0.0;
      divergence += (nu - nd) * 0.5 * inv_spacing[a];
    }
    return 0.5 * divergence;
  };
  auto to_physical = [&](const std::array<double, 3>& index) {
    std::array<double, 3> p = g.origin;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) p[r] += g.direction[3 * r + c] * g.spacing[c] * index[c];
    return p;
  };

  // One task per k-slice; slices are concatenated in order afterwards.
  std::vector<BoundaryPoints> slices(nz);
  Progress progress(callback, "boundary points", nz);
  internal::parallel_for(nz, [&](std::size_t k) {
    const std::size_t base_q = plane * k;
    // The inputs are checked for finiteness as they are read: one pass over the volume in all.
    for (std::size_t q = base_q; q < base_q + plane; ++q)
      if (!std::isfinite(gi[q]) || !std::isfinite(gj[q]) || !std::isfinite(gk[q]))
        throw InputError("boundary_points: the gradient has a non-finite value at voxel (i, j, k) = (" +
                         std::to_string((q - base_q) % nx) + ", " + std::to_string((q - base_q) / nx) + ", " +
                         std::to_string(k) + ")");
    if (k == 0 || k + 1 >= nz || nx < 3 || ny < 3) return;
    BoundaryPoints& out = slices[k];
    for (std::size_t j = 1; j + 1 < ny; ++j)
      for (std::size_t i = 1; i + 1 < nx; ++i) {
        const std::size_t q = i + nx * j + base_q;
        const double a = gi[q], b = gj[q], c = gk[q];
        const double m2 = a * a + b * b + c * c;
        if (m2 < t2 || m2 == 0) continue;
        // The physical gradient line in index units; scaled so that it leaves the 3x3x3 cube at
        // offset +-u, on the face of its largest component.
        std::array<double, 3> u{a * inv_spacing[0], b * inv_spacing[1], c * inv_spacing[2]};
        const double largest = std::max({std::abs(u[0]), std::abs(u[1]), std::abs(u[2])});
        for (double& v : u) v = std::clamp(v / largest, -1.0, 1.0);
        const std::array<long, 3> at{long(i), long(j), long(k)};
        const double m0 = std::sqrt(m2);
        const double plus = interpolate(at, u);
        const double minus = interpolate(at, {-u[0], -u[1], -u[2]});
        // Strict on one side only, so a plateau of two equal voxels yields one point, not two.
        if (!(m0 > minus && m0 >= plus)) continue;
        // Step length along the gradient line (mm): the profile's samples are this far apart.
        double step2 = 0;
        for (int d = 0; d < 3; ++d) step2 += u[d] * g.spacing[d] * u[d] * g.spacing[d];
        // The log-magnitudes: a parabola for a Gaussian profile, whose second difference gives its
        // width. Available unless a neighbour's magnitude is zero.
        const bool logs = minus > 0 && plus > 0;
        const double lm = logs ? std::log(minus) : 0, l0 = std::log(m0), lp = logs ? std::log(plus) : 0;
        // Parabola through (-1, f-), (0, f0), (1, f+): its vertex lies in [-1/2, 1/2] since f0 is the
        // largest of the three.
        double t, peak;
        if (options.fit == BoundaryOptions::Fit::gaussian && logs && 2 * l0 - lm - lp > 0) {
          t = 0.5 * (lp - lm) / (2 * l0 - lm - lp);
          peak = std::exp(l0 + 0.25 * (lp - lm) * t);
        } else {
          t = 0.5 * (plus - minus) / (2 * m0 - minus - plus);
          peak = m0 + 0.25 * (plus - minus) * t;
        }
        const double log_curvature = 2 * l0 - lm - lp;
        const double width = logs && log_curvature > 0 ? std::sqrt(step2 / log_curvature)
                                                       : std::sqrt(step2 * peak / (2 * m0 - minus - plus));
        const std::array<double, 3> index{double(i) + t * u[0], double(j) + t * u[1], double(k) + t * u[2]};
        out.points.push_back(to_physical(index));
        // Normal: -gradient in patient space (direction * components), bright vessel -> dark.
        std::array<double, 3> n{0, 0, 0};
        for (int r = 0; r < 3; ++r)
          n[r] = -(g.direction[3 * r] * a + g.direction[3 * r + 1] * b + g.direction[3 * r + 2] * c) / m0;
        out.normals.push_back(n);
        out.magnitude.push_back(peak);
        out.mean_curvature.push_back(mean_curvature(q));
        out.width.push_back(width);
      }
  }, progress);

  BoundaryPoints result;
  std::size_t total = 0;
  for (const auto& s : slices) total += s.points.size();
  result.points.reserve(total);
  result.normals.reserve(total);
  result.magnitude.reserve(total);
  for (auto& s : slices) {
    result.points.insert(result.points.end(), s.points.begin(), s.points.end());
    result.normals.insert(result.normals.end(), s.normals.begin(), s.normals.end());
    result.magnitude.insert(result.magnitude.end(), s.magnitude.begin(), s.magnitude.end());
    result.mean_curvature.insert(result.mean_curvature.end(), s.mean_curvature.begin(), s.mean_curvature.end());
    result.width.insert(result.width.end(), s.width.begin(), s.width.end());
  }
  if (options.correct_curvature) correct_for_curvature(result);
  return result;
}

}  // namespace meshloom::image
