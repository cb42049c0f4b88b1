#include "meshloom/structured/stretching.hpp"

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include "internal/format.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::structured {
namespace {

using internal::fmt;

void require_count(std::size_t n, const char* who) {
  require(n >= 2, std::string(who) + " needs at least 2 points, got " + std::to_string(n));
}

void require_spacing(double spacing, double length, const char* name, const char* who) {
  require(std::isfinite(length) && length > 0, std::string(who) + ": length must be positive, got " + fmt(length));
  require(std::isfinite(spacing) && spacing > 0, std::string(who) + ": " + name + " must be positive, got " + fmt(spacing));
}

// Root of a continuous f on [lo, hi] with f(lo), f(hi) of opposite signs, to full precision.
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  double flo = f(lo);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    const double fmid = f(mid);
    if ((fmid < 0) == (flo < 0)) { lo = mid; flo = fmid; } else { hi = mid; }
  }
  return 0.5 * (lo + hi);
}

// Normalized one-sided stretching with shape parameter delta: positive delta clusters toward 0
// (tanh), negative delta spreads from 0 (tan), zero is uniform.
double one_sided(double xi, double delta) {
  if (std::abs(delta) < 1e-9) return xi;
  if (delta > 0) return 1.0 + std::tanh(delta * (xi - 1.0)) / std::tanh(delta);
  const double d = -delta;
  return 1.0 + std::tan(d * (xi - 1.0)) / std::tan(d);
}

// Normalized two-sided stretching: symmetric u(xi) with shape delta (tanh for delta > 0, tan for
// delta < 0), made asymmetric by A (A = 1 symmetric).
double two_sided(double xi, double delta, double A) {
  double u;
  if (std::abs(delta) < 1e-9) {
    u = xi;
  } else if (delta > 0) {
    u = 0.5 * (1.0 + std::tanh(delta * (xi - 0.5)) / std::tanh(0.5 * delta));
  } else {
    const double d = -delta;
    u = 0.5 * (1.0 + std::tan(d * (xi - 0.5)) / std::tan(0.5 * d));
  }
  return u / (A + (1.0 - A) * u);
}

}  // namespace

std::vector<double> uniform(std::size_t n) {
  require_count(n, "uniform");
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = double(i) / double(n - 1);
  return s;
}

std::vector<double> exponential(double L, std::size_t N, double s) {
  require(N >= 1, "exponential: N (number of intervals) must be at least 1");
  require(std::isfinite(L) && L > 0, "exponential: L must be positive, got " + fmt(L));
  require(std::isfinite(s), "exponential: s must be finite");
  require(std::abs(s) <= 700, "exponential: |s| = " + fmt(std::abs(s)) + " overflows exp(s); use |s| <= 700");
  std::vector<double> delta(N + 1);
  for (std::size_t i = 0; i <= N; ++i) {
    const double t = double(i) / double(N);
    // expm1 keeps the small-s limit (uniform) accurate.
    delta[i] = std::abs(s) < 1e-12 ? L * t : L * std::expm1(s * t) / std::expm1(s);
  }
  delta[0] = 0.0;
  delta[N] = L;
  return delta;
}

double geometric_ratio(std::size_t n, double first_spacing, double length) {
  require_count(n, "geometric");
  require_spacing(first_spacing, length, "first_spacing", "geometric");
  const double intervals = double(n - 1);
  require(first_spacing < length, "geometric: first_spacing " + fmt(first_spacing) +
                                      " must be smaller than the length " + fmt(length));
  if (n == 2) {
    require(std::abs(first_spacing - length) <= 1e-12 * length,
            "geometric: with 2 points the only spacing is the length " + fmt(length) +
                ", not first_spacing " + fmt(first_spacing));
    return 1.0;
  }
  const double target = length / first_spacing;  // sum_{k<n-1} r^k
  if (std::abs(target - intervals) < 1e-12 * intervals) return 1.0;
  auto total = [&](double r) {
    return std::abs(r - 1.0) < 1e-12 ? intervals : std::expm1(intervals * std::log(r)) / (r - 1.0);
  };
  // The sum grows monotonically with r; bracket the root and bisect in log(r).
  double lo = 0.0, hi = 0.0;
  if (target > intervals) { lo = 1.0; hi = 2.0; while (total(hi) < target) hi *= 2.0; }
  else { hi = 1.0; lo = 0.5; while (total(lo) > target) lo *= 0.5; }
  return bisect([&](double r) { return total(r) - target; }, lo, hi);
}

std::vector<double> geometric(std::size_t n, double first_spacing, double length) {
  const double r = geometric_ratio(n, first_spacing, length);
  std::vector<double> s(n, 0.0);
  double h = first_spacing;
  for (std::size_t i = 1; i < n; ++i, h *= r) s[i] = s[i - 1] + h;
  for (double& v : s) v /= s.back();
  return s;
}

std::vector<double> tanh_one_sided(std::size_t n, double first_spacing, double length) {
  require_count(n, "tanh_one_sided");
  require_spacing(first_spacing, length, "first_spacing", "tanh_one_sided");
  const double target = first_spacing / length;
  require(target < 1.0, "tanh_one_sided: first_spacing " + fmt(first_spacing) +
                            " must be smaller than the length " + fmt(length));
  if (n == 2) return {0.0, 1.0};
  const double xi1 = 1.0 / double(n - 1);
  // The first normalized spacing decreases monotonically with delta over (-pi/2, inf).
  auto first = [&](double delta) { return one_sided(xi1, delta) - target; };
  double delta = 0.0;
  if (target < xi1) {
    double hi = 1.0;
    while (first(hi) > 0) {
      hi *= 2.0;
      require(hi < 1e4, "tanh_one_sided: first_spacing " + fmt(first_spacing) + " is too small for " +
                            std::to_string(n) + " points over length " + fmt(length));
    }
    delta = bisect(first, 0.0, hi);
  } else if (target > xi1) {
    delta = bisect(first, -(M_PI / 2) * (1 - 1e-12), 0.0);
  }
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = one_sided(double(i) * xi1, delta);
  s.front() = 0.0;
  s.back() = 1.0;
  validate_distribution(s, "tanh_one_sided");
  return s;
}

std::vector<double> tanh_two_sided(std::size_t n, double first_spacing, double last_spacing,
                                   double length) {
  require_count(n, "tanh_two_sided");
  require_spacing(first_spacing, length, "first_spacing", "tanh_two_sided");
  require_spacing(last_spacing, length, "last_spacing", "tanh_two_sided");
  const double s0 = first_spacing / length, s1 = last_spacing / length;
  require(n >= 3, "tanh_two_sided needs at least 3 points to set two end spacings");
  require(s0 + s1 < 1.0, "tanh_two_sided: first_spacing " + fmt(first_spacing) + " + last_spacing " +
                             fmt(last_spacing) + " must be smaller than the length " + fmt(length));
  const double N = double(n - 1);
  const double xa = 1.0 / N, xb = 1.0 - 1.0 / N;
  // Two nested monotone solves: for a given delta, A sets the ratio of the end spacings; delta
  // then sets their geometric mean. Both are met to machine precision.
  auto spacings = [&](double delta, double A) {
    return std::array<double, 2>{two_sided(xa, delta, A), 1.0 - two_sided(xb, delta, A)};
  };
  auto solve_A = [&](double delta) {
    // log(first/last) decreases monotonically with log A.
    auto f = [&](double logA) {
      auto sp = spacings(delta, std::exp(logA));
      return std::log(sp[0] / sp[1]) - std::log(s0 / s1);
    };
    double lo = -1.0, hi = 1.0;
    for (int k = 0; k < 60 && f(lo) < 0; ++k) lo *= 2.0;
    for (int k = 0; k < 60 && f(hi) > 0; ++k) hi *= 2.0;
    return std::exp(bisect(f, lo, hi));
  };
  // The geometric mean of the end spacings decreases with delta over (-pi, inf).
  auto mean_error = [&](double delta) {
    auto sp = spacings(delta, solve_A(delta));
    return std::log(std::sqrt(sp[0] * sp[1])) - std::log(std::sqrt(s0 * s1));
  };
  double lo = -M_PI * (1 - 1e-9), hi = 1.0;
  while (mean_error(hi) > 0) {
    hi *= 2.0;
    require(hi < 1e4, "tanh_two_sided: spacings " + fmt(first_spacing) + " and " + fmt(last_spacing) +
                          " are too small for " + std::to_string(n) + " points over length " + fmt(length));
  }
  require(mean_error(lo) > 0, "tanh_two_sided: spacings " + fmt(first_spacing) + " and " +
                                  fmt(last_spacing) + " are too large for " + std::to_string(n) +
                                  " points over length " + fmt(length));
  const double delta = bisect(mean_error, lo, hi);
  const double A = solve_A(delta);
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = two_sided(double(i) / N, delta, A);
  s.front() = 0.0;
  s.back() = 1.0;
  auto sp = spacings(delta, A);
  require(std::abs(sp[0] - s0) < 1e-6 * s0 + 1e-14 && std::abs(sp[1] - s1) < 1e-6 * s1 + 1e-14,
          "tanh_two_sided: spacings " + fmt(first_spacing) + " and " + fmt(last_spacing) +
              " cannot both be met with " + std::to_string(n) + " points over length " + fmt(length));
  validate_distribution(s, "tanh_two_sided");
  return s;
}

std::size_t ramp_cells(double first_spacing, double growth, double blend_spacing) {
  require(std::isfinite(growth) && growth > 1,
          "ramped_tanh: growth is the largest ratio of neighbouring spacings and must be a finite number above 1, "
          "got " + fmt(growth));
  require(std::isfinite(first_spacing) && first_spacing > 0,
          "ramped_tanh: first_spacing must be positive, got " + fmt(first_spacing));
  require(std::isfinite(blend_spacing) && blend_spacing > 0,
          "ramped_tanh: blend_spacing must be positive, got " + fmt(blend_spacing));
  if (first_spacing >= blend_spacing) return 0;
  // The tolerance keeps an exact power (blend = first * growth^m) at m cells.
  return std::size_t(std::ceil(std::log(blend_spacing / first_spacing) / std::log(growth) - 1e-9));
}

std::vector<double> ramped_tanh(std::size_t n, double first_spacing, double growth, double blend_spacing,
                                double last_spacing, double length) {
  require_count(n, "ramped_tanh");
  require_spacing(first_spacing, length, "first_spacing", "ramped_tanh");
  require_spacing(last_spacing, length, "last_spacing", "ramped_tanh");
  const std::size_t m = ramp_cells(first_spacing, growth, blend_spacing);
  if (m == 0) return tanh_two_sided(n, first_spacing, last_spacing, length);
  const double r = std::pow(blend_spacing / first_spacing, 1.0 / double(m));
  // Its length in closed form, checked before anything of its size is allocated (a growth of
  // 1 + 1e-8 asks for ~1e9 cells).
  const double ramp_length = first_spacing * (std::pow(r, double(m)) - 1) / (r - 1), rest = length - ramp_length;
  require(n >= m + 3 && rest > blend_spacing + last_spacing,
          "ramped_tanh: a ramp from " + fmt(first_spacing) + " to " + fmt(blend_spacing) + " growing by at most " +
              std::to_string(growth) + " takes " + std::to_string(m) + " cells over " + fmt(ramp_length) +
              " and leaves " + (n >= m + 1 ? std::to_string(n - m) + " of " + std::to_string(n) + " points"
                                           : std::string("none of the ") + std::to_string(n) + " points") +
              " and " + fmt(rest) + " of the length " + fmt(length) +
              " for the tanh part (it needs 3 points and more than its two end spacings); use more points, a "
              "larger growth or a smaller blend_spacing");
  std::vector<double> x(m + 1, 0.0);  // the ramp, physical
  double h = first_spacing;
  for (std::size_t k = 1; k <= m; ++k, h *= r) x[k] = x[k - 1] + h;
  const double tail_length = length - x[m];
  std::vector<double> tail;
  try {
    tail = tanh_two_sided(n - m, blend_spacing, last_spacing, tail_length);
  } catch (const InputError& e) {
    throw InputError("ramped_tanh: after a ramp of " + std::to_string(m) + " cells (" + fmt(first_spacing) + " to " +
                     fmt(blend_spacing) + "): " + e.what());
  }
  std::vector<double> s(n);
  for (std::size_t k = 0; k <= m; ++k) s[k] = x[k] / length;
  for (std::size_t k = 1; k < n - m; ++k) s[m + k] = (x[m] + tail_length * tail[k]) / length;
  s.front() = 0.0;
  s.back() = 1.0;
  validate_distribution(s, "ramped_tanh");
  // The tanh on the points the ramp leaves may grow faster than the ramp itself.
  double worst = 1;
  std::size_t at = 0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double a = s[k] - s[k - 1], b = s[k + 1] - s[k], q = std::max(a / b, b / a);
    if (q > worst) { worst = q; at = k; }
  }
  require(worst <= growth * (1 + 1e-9),
          "ramped_tanh: after a ramp of " + std::to_string(m) + " cells (" + fmt(first_spacing) + " to " +
              fmt(blend_spacing) + ") the tanh on the other " + std::to_string(n - m) + " points grows by " +
              fmt(worst) + " at point " + std::to_string(at) + ", more than the growth " + fmt(growth) +
              "; use more points, a larger growth or a smaller blend_spacing");
  return s;
}

void validate_distribution(const std::vector<double>& positions, const char* what) {
  const std::string who(what);
  require(positions.size() >= 2, who + ": a distribution needs at least 2 positions");
  require_finite(positions.data(), positions.size(), who);
  require(std::abs(positions.front()) < 1e-12 && std::abs(positions.back() - 1.0) < 1e-12,
          who + ": a distribution must run from 0 to 1, got " + fmt(positions.front()) + " to " +
              fmt(positions.back()));
  for (std::size_t i = 1; i < positions.size(); ++i)
    require(positions[i] > positions[i - 1],
            who + ": positions must increase strictly; position " + std::to_string(i) + " (" +
                fmt(positions[i]) + ") is not above position " + std::to_string(i - 1) + " (" +
                fmt(positions[i - 1]) + ")");
}

}  // namespace meshloom::structured
