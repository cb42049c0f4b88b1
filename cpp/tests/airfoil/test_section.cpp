#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "meshloom/airfoil/section.hpp"
#include "meshloom/errors.hpp"

using namespace meshloom;
using namespace meshloom::airfoil;
using namespace meshloom::structured;

namespace {

// y of the polyline through pts[first..last] (x monotone there) at x.
double y_at(const Points& pts, std::size_t first, std::size_t last, double x) {
  for (std::size_t i = first; i < last; ++i) {
    const double x0 = pts.at(i)[0], x1 = pts.at(i + 1)[0];
    if ((x0 - x) * (x1 - x) <= 0 && x0 != x1)
      return pts.at(i)[1] + (x - x0) / (x1 - x0) * (pts.at(i + 1)[1] - pts.at(i)[1]);
  }
  return NAN;
}

// Argmax and max of f on [0, 1] sampled at 1e5 + 1 points.
std::pair<double, double> maximum(const std::function<double(double)>& f) {
  double best_x = 0, best = -1e300;
  for (int i = 0; i <= 100000; ++i) {
    const double x = i / 100000.0, v = f(x);
    if (v > best) { best = v; best_x = x; }
  }
  return {best_x, best};
}

// Thin-airfoil coefficient A_n = 2/pi int_0^pi dyc/dx cos(n theta) dtheta, x = (1 - cos theta) / 2.
double thin_airfoil_A(const NacaSection& s, int n) {
  const int N = 20000;
  double sum = 0;
  for (int k = 0; k < N; ++k) {
    const double th = (k + 0.5) * M_PI / N;
    sum += s.camber(0.5 * (1 - std::cos(th)))[1] * std::cos(n * th);
  }
  return 2.0 / N * sum;
}

Points from(std::vector<double> xy) {
  Points p(xy.size() / 2, 2);
  p.xyz = std::move(xy);
  return p;
}

// A diamond-like closed section, counter-clockwise from the TE.
Points diamond() { return from({1, 0, 0.5, 0.1, 0, 0, 0.5, -0.1, 1, 0}); }

void expect_input_error(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no InputError, expected one mentioning '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Naca, ThicknessOf0012) {
  const NacaSection s("0012");
  EXPECT_NEAR(2 * s.half_thickness(0.3, false), 0.12, 1e-3);
  EXPECT_NEAR(2 * s.half_thickness(0.3, true), 0.12, 1e-3);
  const auto [x_max, t_max] = maximum([&](double x) { return 2 * s.half_thickness(x, false); });
  EXPECT_NEAR(t_max, 0.12, 1e-3);
  EXPECT_NEAR(x_max, 0.3, 0.01);
  // Measured on the generated contour as well.
  const Points c = s.contour(201, true);
  EXPECT_NEAR(y_at(c, 0, 200, 0.3) - y_at(c, 200, 400, 0.3), 0.12, 1e-3);
}

TEST(Naca, TrailingEdges) {
  for (const char* code : {"0012", "2412", "23015"}) {
    const NacaSection s(code);
    const Points sharp = s.contour(101, true);
    EXPECT_EQ(sharp.at(0)[0], sharp.at(sharp.count - 1)[0]);
    EXPECT_EQ(sharp.at(0)[1], sharp.at(sharp.count - 1)[1]);
    EXPECT_EQ(s.half_thickness(1.0, true), 0.0);
    // Standard coefficients sum to 0.2969 - 0.1260 - 0.3516 + 0.2843 - 0.1015 = 0.0021, so the
    // half thickness at x = 1 is 5 t 0.0021 and the gap, normal to the camber line, twice that.
    const Airfoil blunt = naca(code, 101, false);
    EXPECT_FALSE(blunt.sharp_te);
    EXPECT_NEAR(te_gap(blunt), 2 * 5 * s.thickness() * 0.0021, 1e-12) << code;
    EXPECT_TRUE(naca(code, 101, true).sharp_te);
  }
  EXPECT_NEAR(te_gap(naca("0012", 101, false)), 0.00252, 1e-12);
}

TEST(Naca, SymmetricSectionsAreSymmetric) {
  const Points c = NacaSection("0015").contour(151, false);
  const std::size_t n = c.count;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_DOUBLE_EQ(c.at(i)[0], c.at(n - 1 - i)[0]);
    EXPECT_DOUBLE_EQ(c.at(i)[1], -c.at(n - 1 - i)[1]);
  }
  EXPECT_EQ(c.at(150)[0], 0.0);
  EXPECT_EQ(c.at(150)[1], 0.0);
}

TEST(Naca, CamberLines) {
  const NacaSection s2412("2412");
  auto [x, yc] = maximum([&](double v) { return s2412.camber(v)[0]; });
  EXPECT_NEAR(x, 0.4, 1e-4);
  EXPECT_NEAR(yc, 0.02, 1e-9);
  EXPECT_NEAR(s2412.camber(0.4)[1], 0.0, 1e-12);
  const NacaSection s23012("23012");
  std::tie(x, yc) = maximum([&](double v) { return s23012.camber(v)[0]; });
  EXPECT_NEAR(x, 0.15, 2e-3);
  // Design lift coefficient 3 L / 20 = 0.3 is pi A_1 by thin-airfoil theory at the ideal angle.
  EXPECT_NEAR(M_PI * thin_airfoil_A(s23012, 1), 0.3, 0.003);
  // The reflexed line has its maximum at the same place and (nearly) no quarter-chord moment,
  // Cm = pi/4 (A2 - A1), against a clearly negative one for the standard line.
  const NacaSection s23112("23112");
  std::tie(x, yc) = maximum([&](double v) { return s23112.camber(v)[0]; });
  EXPECT_NEAR(x, 0.15, 2e-3);
  const double cm_standard = M_PI / 4 * (thin_airfoil_A(s23012, 2) - thin_airfoil_A(s23012, 1));
  const double cm_reflexed = M_PI / 4 * (thin_airfoil_A(s23112, 2) - thin_airfoil_A(s23112, 1));
  EXPECT_LT(cm_standard, -0.005);
  EXPECT_LT(std::abs(cm_reflexed), 0.2 * std::abs(cm_standard));
  EXPECT_NEAR(M_PI * thin_airfoil_A(s23112, 1), 0.3, 0.006);
  for (const NacaSection* s : {&s2412, &s23012, &s23112}) {
    EXPECT_NEAR(s->camber(0.0)[0], 0.0, 1e-15);
    EXPECT_NEAR(s->camber(1.0)[0], 0.0, 1e-15);
  }
  // The thickness is laid off normal to the camber line: upper and lower points at one station
  // are mirror images through the camber point, along the camber normal.
  const Points c = s2412.contour(61, false);
  for (std::size_t k = 1; k < 61; ++k) {
    const double* u = c.at(60 - k);
    const double* l = c.at(60 + k);
    const double xm = 0.5 * (u[0] + l[0]);
    const double xs = 0.5 * (1 - std::cos(M_PI * k / 60.0));
    EXPECT_NEAR(xm, xs, 1e-14);
    EXPECT_NEAR(0.5 * (u[1] + l[1]), s2412.camber(xs)[0], 1e-14);
    EXPECT_NEAR((u[0] - l[0]) + (u[1] - l[1]) * s2412.camber(xs)[1], 0.0, 1e-14);
  }
}

TEST(Naca, BadDesignations) {
  for (const char* code : {"12", "abcd", "001", "123456", "2012", "0000", "23212", "26012", "20012x", "21112"})
    EXPECT_THROW(NacaSection{code}, InputError) << code;
  EXPECT_EQ(NacaSection("NACA 4415").name(), "NACA 4415");
  EXPECT_EQ(NacaSection("naca-23012").name(), "NACA 23012");
  EXPECT_THROW(NacaSection("0012").half_thickness(1.5, true), InputError);
  EXPECT_THROW(NacaSection("0012").camber(NAN), InputError);
}

TEST(Airfoil, RedistributeMeetsSpacingsAndFindsTheLeadingEdge) {
  const double le_c = 1e-3, te_c = 4e-3;
  for (const char* code : {"0012", "2412", "4415", "23012"}) {
    const Airfoil a = redistribute(naca(code), 201, le_c, te_c);
    const Points& p = a.points;
    ASSERT_EQ(p.count, 201u);
    ASSERT_EQ(a.le_index, 100u);
    const std::size_t i = a.le_index;
    // Spacings are in chords; a cambered section's chord (LE to TE) is a little over 1.
    const double le = le_c * a.chord, te = te_c * a.chord;
    EXPECT_NEAR(distance(p.at(i), p.at(i - 1), 2), le, 2e-3 * le) << code;
    EXPECT_NEAR(distance(p.at(i), p.at(i + 1), 2), le, 2e-3 * le) << code;
    EXPECT_NEAR(distance(p.at(0), p.at(1), 2), te, 1e-4 * te) << code;
    EXPECT_NEAR(distance(p.at(200), p.at(199), 2), te, 1e-4 * te) << code;
    EXPECT_EQ(p.at(0)[0], p.at(200)[0]);
    EXPECT_EQ(p.at(0)[1], p.at(200)[1]);
    // The LE is the farthest point from the TE of the dense analytic contour too, to 1e-9.
    const Points dense = NacaSection(code).contour(4001, true);
    double far = 0;
    for (std::size_t k = 0; k < dense.count; ++k) far = std::max(far, distance(dense.at(k), p.at(0), 2));
    // (The sampled contour falls short of its true LE by ~ curvature x sample spacing^2 / 2.)
    EXPECT_GE(a.chord, far - 1e-12) << code;
    EXPECT_LT(a.chord - far, 1e-7) << code;
    EXPECT_DOUBLE_EQ(distance(p.at(i), p.at(0), 2), a.chord) << code;
    for (std::size_t k = 0; k < p.count; ++k) EXPECT_LE(distance(p.at(k), p.at(0), 2), a.chord) << code;
  }
  const Airfoil sym = redistribute(naca("0012"), 161, 2e-3, 5e-3);
  EXPECT_NEAR(sym.points.at(80)[0], 0.0, 1e-10);
  EXPECT_NEAR(sym.points.at(80)[1], 0.0, 1e-10);
  EXPECT_NEAR(sym.chord, 1.0, 1e-10);
  for (std::size_t k = 0; k < 161; ++k) {
    EXPECT_NEAR(sym.points.at(k)[0], sym.points.at(160 - k)[0], 1e-10);
    EXPECT_NEAR(sym.points.at(k)[1], -sym.points.at(160 - k)[1], 1e-10);
  }
}

TEST(Airfoil, RedistributeScalesSpacingsWithTheChord) {
  Airfoil a = naca("0012", 401);
  for (double& v : a.points.xyz) v *= 3.0;
  a = make_airfoil(a.points);
  EXPECT_NEAR(a.chord, 3.0, 1e-12);
  const Airfoil r = redistribute(a, 101, 1e-3, 4e-3);
  EXPECT_NEAR(distance(r.points.at(50), r.points.at(51), 2), 3e-3, 6e-6);
}

TEST(Airfoil, BluntTrailingEdgeBase) {
  const Airfoil a = redistribute(naca("0012", 1001, false), 200, 2e-3, 5e-4, 7);
  EXPECT_FALSE(a.sharp_te);
  EXPECT_EQ(a.le_index, 100u);  // even n: the upper surface has the extra point
  ASSERT_EQ(a.base.count, 7u);
  EXPECT_EQ(a.base.at(0)[1], a.points.at(199)[1]);
  EXPECT_EQ(a.base.at(6)[1], a.points.at(0)[1]);
  EXPECT_NEAR(a.base.at(3)[1], 0.0, 1e-15);
  EXPECT_NEAR(distance(a.base.at(0), a.base.at(6), 2), 0.00252, 1e-12);
  // Automatic count: gap / te_spacing intervals.
  const Airfoil b = redistribute(naca("0012", 1001, false), 201, 2e-3, 5e-4);
  EXPECT_EQ(b.base.count, std::size_t(std::lround(0.00252 / 5e-4)) + 1);
  EXPECT_EQ(redistribute(naca("0012"), 201, 2e-3, 5e-4).base.count, 0u);
}

TEST(Airfoil, RedistributeGradesFromTheTrailingEdgeCorners) {
  const Airfoil blunt = naca("0012", 1001, false);
  const double first = 1e-5, growth = 1.2, blend = 0.8 / 252;
  const Airfoil a = redistribute(blunt, 252, 0.0016, first, 2, growth, blend);
  const Points& p = a.points;
  ASSERT_EQ(p.count, 252u);
  std::vector<double> h(p.count - 1);
  for (std::size_t k = 0; k + 1 < p.count; ++k) h[k] = distance(p.at(k), p.at(k + 1), 2);
  EXPECT_NEAR(h.front(), first * a.chord, 1e-3 * first);
  EXPECT_NEAR(h.back(), first * a.chord, 1e-3 * first);
  // Spline arc length against chords: the ratios hold to the spline's straightness, ~1e-4.
  for (std::size_t k = 1; k < h.size(); ++k)
    EXPECT_LE(std::max(h[k] / h[k - 1], h[k - 1] / h[k]), growth + 1e-3) << k;
  // Mid-chord the spacing comes back toward the usual TE spacing's tanh (0.0141 chords; 0.0283 for
  // the tanh from the first cell, 0.0205 with the ramp, whose 32 points a side the tanh lacks).
  const Airfoil usual = redistribute(blunt, 252, 0.0016, blend, 2);
  const Airfoil plain = redistribute(blunt, 252, 0.0016, first, 2);
  auto mid = [](const Airfoil& f) {
    std::size_t best = 0;
    for (std::size_t k = 0; k < f.le_index; ++k)
      if (std::abs(f.points.at(k)[0] - 0.5) < std::abs(f.points.at(best)[0] - 0.5)) best = k;
    return distance(f.points.at(best), f.points.at(best + 1), 2);
  };
  EXPECT_LT(mid(a), 1.5 * mid(usual));
  EXPECT_LT(mid(a), 0.75 * mid(plain));
  EXPECT_GT(mid(plain), 1.9 * mid(usual));
  EXPECT_THROW(redistribute(blunt, 252, 0.0016, first, 2, 1.0, blend), InputError);
  EXPECT_THROW(redistribute(blunt, 252, 0.0016, first, 2, std::nan(""), blend), InputError);
  EXPECT_THROW(redistribute(blunt, 252, 0.0016, first, 2, growth, 0.0), InputError);
  EXPECT_THROW(redistribute(blunt, 60, 0.0016, first, 2, growth, 0.8 / 60), InputError);  // ramp too long
}

TEST(Airfoil, RedistributeRejectsImpossibleSpacings) {
  const Airfoil a = naca("0012", 201);
  expect_input_error([&] { redistribute(a, 21, 0.5, 0.6); }, "upper surface");
  expect_input_error([&] { redistribute(a, 4, 1e-3, 1e-3); }, "at least 5");
  expect_input_error([&] { redistribute(a, 101, -1e-3, 1e-3); }, "le_spacing");
  expect_input_error([&] { redistribute(a, 101, 1e-3, NAN); }, "te_spacing");
  Airfoil bad = a;
  bad.le_index = 0;
  expect_input_error([&] { redistribute(bad, 101, 1e-3, 1e-3); }, "le_index");
}

TEST(Airfoil, ClockwiseInputIsReversed) {
  const Airfoil ccw = make_airfoil(diamond());
  EXPECT_FALSE(ccw.reversed);
  EXPECT_TRUE(ccw.notes.empty());
  EXPECT_EQ(ccw.le_index, 2u);
  EXPECT_DOUBLE_EQ(ccw.chord, 1.0);
  Points cw = from({1, 0, 0.5, -0.1, 0, 0, 0.5, 0.1, 1, 0});
  const Airfoil fixed = make_airfoil(cw);
  EXPECT_TRUE(fixed.reversed);
  ASSERT_EQ(fixed.notes.size(), 1u);
  EXPECT_NE(fixed.notes[0].find("clockwise"), std::string::npos);
  EXPECT_EQ(fixed.points.xyz, ccw.points.xyz);
  // A NACA section given lower surface first.
  Points lower_first = naca("2412", 101).points;
  std::reverse(lower_first.xyz.begin(), lower_first.xyz.end());  // reverses points and swaps x, y
  for (std::size_t i = 0; i < lower_first.count; ++i) std::swap(lower_first.at(i)[0], lower_first.at(i)[1]);
  const Airfoil r = make_airfoil(lower_first);
  EXPECT_TRUE(r.reversed);
  EXPECT_EQ(r.points.xyz, naca("2412", 101).points.xyz);
}

TEST(Airfoil, SmallGapsCloseAndLargeOnesAreOpen) {
  Points p = diamond();
  p.at(4)[1] = -1e-9;
  const Airfoil a = make_airfoil(p);
  EXPECT_TRUE(a.sharp_te);
  EXPECT_EQ(te_gap(a), 0.0);
  EXPECT_NEAR(a.points.at(0)[1], -5e-10, 1e-20);
  ASSERT_EQ(a.notes.size(), 1u);
  p.at(4)[1] = -0.01;  // 5 % of the thickness 0.2: a blunt TE
  EXPECT_FALSE(make_airfoil(p).sharp_te);
  p.at(4)[1] = -0.05;  // 25 %: open unless allowed
  expect_input_error([&] { make_airfoil(p); }, "open");
  AirfoilOptions wide;
  wide.max_te_gap = 0.3;
  EXPECT_FALSE(make_airfoil(p, wide).sharp_te);
  // Only the upper surface: the gap is the whole thickness.
  expect_input_error([&] { make_airfoil(from({1, 0, 0.75, 0.05, 0.5, 0.1, 0.25, 0.08, 0, 0})); }, "open");
}

TEST(Airfoil, BadContours) {
  expect_input_error([&] { make_airfoil(from({1, 0, 0, 0.1, 0, -0.1, 1, 0})); }, "at least 5");
  Points dup = from({1, 0, 0.5, 0.1, 0.5, 0.1, 0, 0, 0.5, -0.1, 1, 0});
  expect_input_error([&] { make_airfoil(dup); }, "points 1 and 2 coincide");
  Points nan = diamond();
  nan.at(2)[1] = NAN;
  expect_input_error([&] { make_airfoil(nan); }, "non-finite");
  // A figure eight: the upper surface crosses the lower one.
  Points eight = from({1, 0, 0.75, 0.1, 0.5, -0.1, 0.25, -0.1, 0, 0, 0.25, 0.1, 0.5, 0.1, 0.75, -0.1, 1, 0});
  expect_input_error([&] { make_airfoil(eight); }, "intersects itself");
  // A spike back along the previous segment.
  Points spike = from({1, 0, 0.5, 0.1, 0.25, 0.15, 0.5, 0.1, 0, 0, 0.5, -0.1, 1, 0});
  expect_input_error([&] { make_airfoil(spike); }, "back on itself at point 2");
  Points line = from({1, 0, 0.75, 0, 0.5, 0, 0.25, 0, 0, 0});
  EXPECT_THROW(make_airfoil(line), InputError);
  Points three(5, 3);
  EXPECT_THROW(make_airfoil(three), InputError);
  AirfoilOptions neg;
  neg.max_te_gap = -1;
  EXPECT_THROW(make_airfoil(diamond(), neg), InputError);
}

TEST(Airfoil, SelfIntersectionNamesTheSegments) {
  // A dense NACA section with one lower point pulled through the upper surface.
  Points p = naca("0012", 301).points;
  p.at(400)[1] = 0.2;
  try {
    make_airfoil(p);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("intersects itself"), std::string::npos) << msg;
    EXPECT_TRUE(msg.find("segment 399-400") != std::string::npos || msg.find("segment 400-401") != std::string::npos)
        << msg;
  }
}
