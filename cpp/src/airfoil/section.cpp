#include "meshloom/airfoil/section.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numeric>
#include <sstream>

#include "internal/format.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/structured/curve.hpp"
#include "meshloom/structured/stretching.hpp"

namespace meshloom::airfoil {

using structured::CubicSpline;
using structured::distance;
using structured::normalized_arc_length;
using structured::Points;
using structured::ramped_tanh;
using structured::tanh_two_sided;
using structured::validate;

namespace {

using internal::fmt;

std::string point_text(const double* p) { return "(" + fmt(p[0]) + ", " + fmt(p[1]) + ")"; }

double cross(const double* o, const double* a, const double* b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Closed or touching segments a-b and c-d intersect (orientation tests; collinear overlap counts).
bool segments_meet(const double* a, const double* b, const double* c, const double* d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const double* p, const double* q, const double* r) {  // r on segment p-q, given collinear
    return std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) && std::min(p[1], q[1]) <= r[1] &&
           r[1] <= std::max(p[1], q[1]);
  };
  return (d1 == 0 && on(c, d, a)) || (d2 == 0 && on(c, d, b)) || (d3 == 0 && on(a, b, c)) ||
         (d4 == 0 && on(a, b, d));
}

// The polygon p_0 .. p_{m-1} (segment k joins p_k and p_{(k+1) % m}) must not cross itself.
// Sweep over x: segments sorted by their left end, each tested against those whose x-range overlaps.
void require_simple(const Points& p, std::size_t m, std::size_t count) {
  auto name = [&](std::size_t k) {
    const std::size_t next = (k + 1) % m;
    if (next == 0 && m == count) return "the trailing-edge base (points " + std::to_string(k) + "-0)";
    return "segment " + std::to_string(k) + "-" + std::to_string(next == 0 ? count - 1 : next);
  };
  auto a = [&](std::size_t k) { return p.at(k); };
  auto b = [&](std::size_t k) { return p.at((k + 1) % m); };
  // A contour that runs straight back along itself does not cross in the test below.
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t j = (k + 1) % m;
    const double* o = b(k);
    const double ux = a(k)[0] - o[0], uy = a(k)[1] - o[1], vx = b(j)[0] - o[0], vy = b(j)[1] - o[1];
    const double c = ux * vy - uy * vx, dot = ux * vx + uy * vy;
    if (std::abs(c) <= 1e-12 * std::hypot(ux, uy) * std::hypot(vx, vy) && dot > 0)
      throw InputError("airfoil contour turns straight back on itself at point " + std::to_string((k + 1) % m) +
                       " " + point_text(o) + " (" + name(k) + " and " + name(j) + " overlap)");
  }
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  auto xmin = [&](std::size_t k) { return std::min(a(k)[0], b(k)[0]); };
  auto xmax = [&](std::size_t k) { return std::max(a(k)[0], b(k)[0]); };
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return xmin(i) < xmin(j); });
  for (std::size_t u = 0; u < m; ++u) {
    const std::size_t i = order[u];
    for (std::size_t v = u + 1; v < m && xmin(order[v]) <= xmax(i); ++v) {
      const std::size_t j = order[v];
      if ((i + 1) % m == j || (j + 1) % m == i) continue;  // neighbours share a point
      if (segments_meet(a(i), b(i), a(j), b(j)))
        throw InputError("airfoil contour intersects itself: " + name(std::min(i, j)) + " " +
                         point_text(a(std::min(i, j))) + " crosses " + name(std::max(i, j)) + " " +
                         point_text(a(std::max(i, j))));
    }
  }
}

void te_midpoint(const Points& p, double* mid) {
  for (int c = 0; c < 2; ++c) mid[c] = 0.5 * (p.at(0)[c] + p.at(p.count - 1)[c]);
}

std::size_t farthest_from(const Points& p, const double* mid) {
  std::size_t best = 0;
  double dmax = -1;
  for (std::size_t i = 0; i < p.count; ++i) {
    const double d = distance(p.at(i), mid, 2);
    if (d > dmax) { dmax = d; best = i; }
  }
  return best;
}

// Height of the contour normal to the chord line through mid and the point le.
double thickness_normal_to_chord(const Points& p, const double* mid, const double* le) {
  const double cx = mid[0] - le[0], cy = mid[1] - le[1], c = std::hypot(cx, cy);
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < p.count; ++i) {
    const double h = ((p.at(i)[0] - le[0]) * -cy + (p.at(i)[1] - le[1]) * cx) / c;
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  return hi - lo;
}

}  // namespace

Airfoil make_airfoil(Points contour, const AirfoilOptions& options, std::string name) {
  validate(contour, "airfoil contour", 5);
  require(contour.dim == 2, "airfoil contour must be 2-D (x, y), got " + std::to_string(contour.dim) +
                                " coordinates per point");
  require(std::isfinite(options.max_te_gap) && options.max_te_gap >= 0,
          "max_te_gap must be a non-negative number, got " + fmt(options.max_te_gap));
  require(std::isfinite(options.sharp_tolerance) && options.sharp_tolerance >= 0,
          "sharp_tolerance must be a non-negative number, got " + fmt(options.sharp_tolerance));
  Points& p = contour;
  const std::size_t n = p.count;
  double size = 0;
  for (std::size_t i = 1; i < n; ++i) size = std::max(size, distance(p.at(0), p.at(i), 2));
  require(size > 0, "airfoil contour has zero size (all points coincide)");
  for (std::size_t i = 0; i + 1 < n; ++i)
    require(distance(p.at(i), p.at(i + 1), 2) > 1e-12 * size,
            "airfoil contour points " + std::to_string(i) + " and " + std::to_string(i + 1) + " coincide " +
                point_text(p.at(i)) + " (duplicate consecutive points)");

  Airfoil out;
  out.name = std::move(name);
  double mid[2];
  te_midpoint(p, mid);
  const double chord0 = distance(p.at(farthest_from(p, mid)), mid, 2);
  const double gap = distance(p.at(0), p.at(n - 1), 2);
  out.sharp_te = gap <= options.sharp_tolerance * chord0;
  if (out.sharp_te && gap > 0) {
    std::copy(mid, mid + 2, p.at(0));
    std::copy(mid, mid + 2, p.at(n - 1));
    out.notes.push_back("trailing-edge gap of " + fmt(gap / chord0) + " chords closed to a sharp trailing edge");
  }
  if (!out.sharp_te) {
    const double thick = thickness_normal_to_chord(p, mid, p.at(farthest_from(p, mid)));
    require(gap <= options.max_te_gap * thick,
            "airfoil contour is open: the gap between its first point " + point_text(p.at(0)) + " and last point " +
                point_text(p.at(n - 1)) + " is " + fmt(gap) + ", " + fmt(gap / thick) +
                " times the section's thickness " + fmt(thick) + " (a blunt trailing edge is accepted up to " +
                fmt(options.max_te_gap) + " times; raise max_te_gap for a thicker base, or check that the contour "
                "starts and ends at the trailing edge)");
  }
  // Sharp: the last point repeats the first, so the polygon has n - 1 corners; blunt: n, the base
  // closing it.
  const std::size_t corners = out.sharp_te ? n - 1 : n;
  require(corners >= 3, "airfoil contour needs at least 3 distinct points");
  require_simple(p, corners, n);

  double area = 0;
  for (std::size_t k = 0; k < corners; ++k) {
    const double* a = p.at(k);
    const double* b = p.at((k + 1) % corners);
    area += a[0] * b[1] - a[1] * b[0];
  }
  area *= 0.5;
  require(std::abs(area) > 1e-12 * size * size, "airfoil contour encloses no area");
  if (area < 0) {
    Points r(n, 2);
    for (std::size_t i = 0; i < n; ++i) std::copy(p.at(n - 1 - i), p.at(n - 1 - i) + 2, r.at(i));
    p = std::move(r);
    out.reversed = true;
    out.notes.push_back("the contour ran clockwise and was reversed to counter-clockwise (Selig order)");
  }
  te_midpoint(p, mid);
  out.le_index = farthest_from(p, mid);
  out.chord = distance(p.at(out.le_index), mid, 2);
  require(out.le_index > 0 && out.le_index + 1 < n,
          "airfoil contour: the point farthest from the trailing edge is an end point; the contour must start "
          "and end at the trailing edge");
  out.points = std::move(p);
  return out;
}

double te_gap(const Airfoil& airfoil) {
  const Points& p = airfoil.points;
  require(p.count >= 2 && p.dim == 2, "airfoil has no 2-D contour");
  return distance(p.at(0), p.at(p.count - 1), 2);
}

Airfoil redistribute(const Airfoil& airfoil, std::size_t n, double le_spacing, double te_spacing,
                     std::size_t n_base, double te_growth, double te_blend_spacing) {
  const Points& p = airfoil.points;
  validate(p, "airfoil contour", 5);
  require(p.dim == 2, "airfoil contour must be 2-D");
  require(airfoil.le_index > 0 && airfoil.le_index + 1 < p.count,
          "airfoil le_index " + std::to_string(airfoil.le_index) + " must be an interior point of the " +
              std::to_string(p.count) + "-point contour");
  require(n >= 5, "redistribute needs at least 5 surface points, got " + std::to_string(n));
  require(std::isfinite(le_spacing) && le_spacing > 0, "le_spacing must be positive, got " + fmt(le_spacing));
  require(std::isfinite(te_spacing) && te_spacing > 0, "te_spacing must be positive, got " + fmt(te_spacing));
  require(te_growth == 0 || (std::isfinite(te_growth) && te_growth > 1),
          "te_growth is the largest ratio of neighbouring surface spacings from the trailing edge and must be a "
          "finite number above 1 (or 0 for no ramp), got " + fmt(te_growth));
  require(te_growth == 0 || (std::isfinite(te_blend_spacing) && te_blend_spacing > 0),
          "te_blend_spacing (where the trailing-edge ramp joins the tanh distribution) must be positive, got " +
              fmt(te_blend_spacing));
  require(airfoil.sharp_te || n_base == 0 || n_base >= 2,
          "n_base must be at least 2 (both base corners), got " + std::to_string(n_base));

  const CubicSpline spline(p, false);
  double mid[2];
  te_midpoint(p, mid);
  auto dist2 = [&](double s) {
    const auto q = spline.point_at(s);
    return (q[0] - mid[0]) * (q[0] - mid[0]) + (q[1] - mid[1]) * (q[1] - mid[1]);
  };
  // Leading edge: sample the spline around the input point farthest from the TE midpoint, then
  // bisect on the sign of a central difference of the squared distance (the maximum is flat, so
  // comparing values alone would stop at sqrt(eps)).
  const auto arc = normalized_arc_length(p, "airfoil contour");
  const std::size_t le = airfoil.le_index;
  const double lo0 = arc[le >= 3 ? le - 3 : 0], hi0 = arc[std::min(le + 3, p.count - 1)];
  constexpr int kSamples = 200;
  int best = 0;
  double dbest = -1;
  for (int k = 0; k <= kSamples; ++k) {
    const double d = dist2(lo0 + (hi0 - lo0) * k / kSamples);
    if (d > dbest) { dbest = d; best = k; }
  }
  double lo = lo0 + (hi0 - lo0) * std::max(best - 1, 0) / kSamples;
  double hi = lo0 + (hi0 - lo0) * std::min(best + 1, kSamples) / kSamples;
  // h: large enough that the difference stands above the ~1e-14 noise of point_at, small enough
  // that its bias (zero for a symmetric section) stays below 1e-9.
  const double h = 1e-5;
  for (int it = 0; it < 100 && hi - lo > 1e-15; ++it) {
    const double s = 0.5 * (lo + hi);
    if (dist2(s + h) - dist2(s - h) > 0) lo = s; else hi = s;
  }
  const double s_le = 0.5 * (lo + hi);
  const auto le_point = spline.point_at(s_le);
  const double chord = std::sqrt(dist2(s_le));

  const std::size_t n_lower = (n + 1) / 2, n_upper = n + 1 - n_lower;
  const double upper_length = s_le * spline.length(), lower_length = (1 - s_le) * spline.length();
  auto distribute = [&](std::size_t count, double length, const char* surface) {
    try {
      if (te_growth == 0) return tanh_two_sided(count, le_spacing * chord, te_spacing * chord, length);
      // The ramp starts at the TE, the far end of this LE-to-TE distribution.
      auto f = ramped_tanh(count, te_spacing * chord, te_growth, te_blend_spacing * chord, le_spacing * chord, length);
      std::vector<double> s(count);
      for (std::size_t k = 0; k < count; ++k) s[k] = 1.0 - f[count - 1 - k];
      s.front() = 0.0;
      return s;
    } catch (const InputError& e) {
      throw InputError(std::string("redistribute: ") + surface + " surface (" + std::to_string(count) +
                       " points over " + fmt(length / chord) + " chords, LE spacing " + fmt(le_spacing) +
                       ", TE spacing " + fmt(te_spacing) + " chords" +
                       (te_growth == 0 ? std::string()
                                       : ", ramp from the TE by te_growth " + fmt(te_growth) +
                                             " up to te_blend_spacing " + fmt(te_blend_spacing)) +
                       "): " + e.what());
    }
  };
  // Both surfaces are distributed from the LE, so a symmetric section gets mirrored points.
  const auto fu = distribute(n_upper, upper_length, "upper");
  const auto fl = distribute(n_lower, lower_length, "lower");
  std::vector<double> s(n);
  for (std::size_t k = 0; k < n_upper; ++k) s[k] = s_le * (1.0 - fu[n_upper - 1 - k]);
  for (std::size_t k = 1; k < n_lower; ++k) s[n_upper - 1 + k] = s_le + (1.0 - s_le) * fl[k];

  Airfoil out;
  out.points = spline.points_at(s);
  out.le_index = n_upper - 1;
  std::copy(le_point.begin(), le_point.end(), out.points.at(out.le_index));
  std::copy(p.at(0), p.at(0) + 2, out.points.at(0));
  std::copy(p.at(p.count - 1), p.at(p.count - 1) + 2, out.points.at(n - 1));
  out.chord = chord;
  out.sharp_te = airfoil.sharp_te;
  out.reversed = airfoil.reversed;
  out.notes = airfoil.notes;
  out.name = airfoil.name;
  if (!airfoil.sharp_te) {
    const double gap = te_gap(airfoil);
    if (n_base == 0)
      n_base = std::max<std::size_t>(3, std::size_t(std::lround(gap / (te_spacing * chord))) + 1);
    out.base = Points(n_base, 2);
    const double* a = p.at(p.count - 1);
    const double* b = p.at(0);
    for (std::size_t k = 0; k < n_base; ++k) {
      const double t = double(k) / double(n_base - 1);
      for (int c = 0; c < 2; ++c) out.base.at(k)[c] = (1 - t) * a[c] + t * b[c];
    }
    std::copy(a, a + 2, out.base.at(0));
    std::copy(b, b + 2, out.base.at(n_base - 1));
  }
  return out;
}

NacaSection::NacaSection(const std::string& code) {
  std::string digits;
  std::string rest = code;
  std::size_t start = rest.find_first_not_of(" \t");
  if (start != std::string::npos && rest.size() - start >= 4) {
    std::string head = rest.substr(start, 4);
    std::transform(head.begin(), head.end(), head.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (head == "naca") rest = rest.substr(start + 4);
  }
  for (char c : rest) {
    if (c == ' ' || c == '-' || c == '_' || c == '\t') continue;
    require(std::isdigit(static_cast<unsigned char>(c)),
            "NACA designation '" + code + "' must be 4 or 5 digits (e.g. 0012, 2412, 23012)");
    digits += c;
  }
  require(digits.size() == 4 || digits.size() == 5,
          "NACA designation '" + code + "' must be 4 or 5 digits (e.g. 0012, 2412, 23012), got " +
              std::to_string(digits.size()));
  auto d = [&](std::size_t i) { return digits[i] - '0'; };
  digits_ = int(digits.size());
  name_ = "NACA " + digits;
  thickness_ = (10 * d(digits.size() - 2) + d(digits.size() - 1)) / 100.0;
  require(thickness_ > 0, name_ + ": thickness (last two digits) must be positive");
  if (digits_ == 4) {
    m_ = d(0) / 100.0;
    p_ = d(1) / 10.0;
    require(m_ == 0 || p_ > 0, name_ + ": a cambered section needs the position of maximum camber (second "
                                       "digit) between 1 and 9");
    return;
  }
  const int L = d(0), P = d(1), S = d(2);
  require(S == 0 || S == 1, name_ + ": the third digit must be 0 (standard) or 1 (reflexed camber line), got " +
                                std::to_string(S));
  require(P >= 1 && P <= 5, name_ + ": the second digit (maximum camber at 5P/100 chord) must be 1..5, got " +
                                std::to_string(P));
  reflexed_ = S == 1;
  // NACA's tables for a design lift coefficient of 0.3 (L = 2); k1 scales with the lift coefficient.
  // Thin-airfoil theory reproduces them to about 0.5 % (3 % for P = 1).
  static constexpr double kR[5] = {0.0580, 0.1260, 0.2025, 0.2900, 0.3910};
  static constexpr double kK1[5] = {361.400, 51.640, 15.957, 6.643, 3.230};
  static constexpr double kRReflexed[5] = {0, 0.1300, 0.2170, 0.3180, 0.4410};
  static constexpr double kK1Reflexed[5] = {0, 51.990, 15.793, 6.520, 3.191};
  static constexpr double kK21Reflexed[5] = {0, 0.000764, 0.00677, 0.0303, 0.1355};
  if (reflexed_) {
    require(P >= 2, name_ + ": reflexed camber lines are defined for a camber position digit of 2..5, got 1");
    r_ = kRReflexed[P - 1];
    k1_ = kK1Reflexed[P - 1] * L / 2.0;
    k21_ = kK21Reflexed[P - 1];
  } else {
    r_ = kR[P - 1];
    k1_ = kK1[P - 1] * L / 2.0;
  }
}

double NacaSection::half_thickness(double x, bool sharp_te) const {
  require(std::isfinite(x) && x >= 0 && x <= 1, name_ + ": chord position x must be in [0, 1], got " + fmt(x));
  if (sharp_te && x == 1) return 0.0;  // the coefficients sum to zero; avoid the rounding residue
  const double a4 = sharp_te ? -0.1036 : -0.1015;
  return 5 * thickness_ *
         (0.2969 * std::sqrt(x) + x * (-0.1260 + x * (-0.3516 + x * (0.2843 + x * a4))));
}

std::array<double, 2> NacaSection::camber(double x) const {
  require(std::isfinite(x) && x >= 0 && x <= 1, name_ + ": chord position x must be in [0, 1], got " + fmt(x));
  if (digits_ == 4) {
    if (m_ == 0) return {0.0, 0.0};
    if (x < p_) return {m_ / (p_ * p_) * (2 * p_ * x - x * x), 2 * m_ / (p_ * p_) * (p_ - x)};
    const double q = (1 - p_) * (1 - p_);
    return {m_ / q * (1 - 2 * p_ + 2 * p_ * x - x * x), 2 * m_ / q * (p_ - x)};
  }
  const double r = r_, k = k1_ / 6.0, r3 = r * r * r;
  if (!reflexed_) {
    if (x < r) return {k * (x * x * x - 3 * r * x * x + r * r * (3 - r) * x), k * (3 * x * x - 6 * r * x + r * r * (3 - r))};
    return {k * r3 * (1 - x), -k * r3};
  }
  const double q = k21_ * (1 - r) * (1 - r) * (1 - r), t = x - r;
  if (x < r) return {k * (t * t * t - q * x - r3 * x + r3), k * (3 * t * t - q - r3)};
  return {k * (k21_ * t * t * t - q * x - r3 * x + r3), k * (3 * k21_ * t * t - q - r3)};
}

Points NacaSection::contour(std::size_t points_per_side, bool sharp_te) const {
  require(points_per_side >= 3, name_ + ": need at least 3 points per side, got " + std::to_string(points_per_side));
  const std::size_t m = points_per_side;
  Points out(2 * m - 1, 2);
  for (std::size_t k = 0; k < m; ++k) {
    // Cosine spacing: x ~ beta^2 near the LE, where the surface ~ sqrt(x), so the points follow
    // a smooth parametrization of the contour.
    const double beta = M_PI * double(k) / double(m - 1);
    const double x = k + 1 == m ? 1.0 : 0.5 * (1 - std::cos(beta));
    const auto [yc, slope] = camber(x);
    const double yt = half_thickness(x, sharp_te);
    const double norm = std::sqrt(1 + slope * slope), sn = slope / norm, cs = 1 / norm;
    double* upper = out.at(m - 1 - k);
    double* lower = out.at(m - 1 + k);
    upper[0] = x - yt * sn;
    upper[1] = yc + yt * cs;
    lower[0] = x + yt * sn;
    lower[1] = yc - yt * cs;
  }
  if (sharp_te) {  // every camber line ends at (1, 0); remove the rounding residue
    out.at(0)[0] = out.at(2 * m - 2)[0] = 1.0;
    out.at(0)[1] = out.at(2 * m - 2)[1] = 0.0;
  }
  return out;
}

Airfoil naca(const std::string& code, std::size_t points_per_side, bool sharp_te) {
  const NacaSection section(code);
  return make_airfoil(section.contour(points_per_side, sharp_te), AirfoilOptions{}, section.name());
}

}  // namespace meshloom::airfoil
