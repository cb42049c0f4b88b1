#pragma once
// Airfoil sections as input to body-fitted grids: the contour type, its checks, NACA 4- and 5-digit
// sections and the redistribution of points over the surface with leading- and trailing-edge
// clustering.
//
// A contour runs counter-clockwise in Selig order: from the upper-surface trailing edge over the
// leading edge to the lower-surface trailing edge. A sharp trailing edge closes the contour (the
// first and last points are the same point); a blunt one leaves a base, the straight segment from
// the last point (lower TE) back to the first (upper TE). The leading edge is the point farthest
// from the midpoint of the trailing edge, and the chord is that distance.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "meshloom/structured/grid.hpp"

namespace meshloom::airfoil {

struct Airfoil {
  structured::Points points;   // 2-D, Selig order; sharp TE: points[0] == points[count - 1]
  structured::Points base;     // blunt TE after redistribute(): lower TE -> upper TE, both corners
                               // included; empty otherwise
  double chord = 0;            // |LE - TE midpoint|, in the units of the points
  bool sharp_te = true;
  std::size_t le_index = 0;    // index of the leading edge in points
  bool reversed = false;       // the input ran clockwise and was reversed
  std::vector<std::string> notes;  // what was changed in the input (reversed, TE closed), for users
  std::string name;
};

struct AirfoilOptions {
  // A TE gap up to this fraction of the contour's thickness is a blunt trailing edge; a larger one
  // is an open contour (InputError). Raise it for flat-back sections.
  double max_te_gap = 0.1;
  // A TE gap up to this many chords is closed to a sharp TE (both ends move to their midpoint);
  // it absorbs the rounding of coordinate files.
  double sharp_tolerance = 1e-7;
};

// Checks a contour and puts it in the form above. InputError, with the offending index or segment,
// for: fewer than 5 points, not 2-D, NaN/inf, duplicate consecutive points, a contour that turns
// straight back on itself, self-intersection, zero enclosed area, and a TE gap beyond
// options.max_te_gap. A clockwise contour is reversed (reversed = true, and a note says so).
Airfoil make_airfoil(structured::Points contour, const AirfoilOptions& options = {}, std::string name = "");

// Distance between the two trailing-edge points (0 for a sharp TE).
double te_gap(const Airfoil& airfoil);

// The points of `airfoil` moved onto a C2 cubic spline through them (chord-length knots): `n`
// points from the upper TE over the LE to the lower TE (both TE points included; for a sharp TE
// they coincide). The leading edge, found on the spline, is point le_index = n / 2 exactly.
// Each surface gets Vinokur's two-sided tanh distribution in arc length with end spacings
// le_spacing and te_spacing (in chords), so an odd n gives a symmetric section symmetric points.
// A blunt TE also gets `n_base` points (corners included, uniform) on its base; n_base = 0 picks
// about gap / te_spacing + 1 points, at least 3. InputError for spacings that cannot be met.
// te_growth > 1 grades each surface from its TE point: the spacing starts at te_spacing and grows
// geometrically by at most te_growth per point until it reaches te_blend_spacing (chords), then
// runs on as the two-sided tanh to le_spacing (ramped_tanh in structured/stretching.hpp); for a blunt TE whose
// corner spacing must be a first cell far below the surface spacing. te_growth = 0: no ramp.
Airfoil redistribute(const Airfoil& airfoil, std::size_t n, double le_spacing, double te_spacing,
                     std::size_t n_base = 0, double te_growth = 0, double te_blend_spacing = 0);

// A NACA designation (4 or 5 digits, "NACA" prefix, spaces and hyphens allowed).
//  4-digit MPTT: max camber M/100 at P/10 chord, thickness TT/100.
//  5-digit LPSTT: design lift coefficient 3L/20, max camber at 5P/100 chord, S = 0 standard or 1
//  reflexed camber line, thickness TT/100. The camber constants r, k1 (and k2/k1 when reflexed) are
//  those tabulated by NACA (Abbott & von Doenhoff) for a design lift coefficient of 0.3, scaled with
//  L / 2; reflexed lines exist for P = 2..5.
class NacaSection {
public:
  explicit NacaSection(const std::string& code);
  const std::string& name() const { return name_; }
  double thickness() const { return thickness_; }
  // Half thickness at chord position x in [0, 1]:
  // 5 t (0.2969 sqrt(x) - 0.1260 x - 0.3516 x^2 + 0.2843 x^3 + a4 x^4), a4 = -0.1036 for a sharp TE
  // (the coefficients then sum to zero) and -0.1015 for the standard blunt one.
  double half_thickness(double x, bool sharp_te) const;
  // Camber line height y_c(x) and slope dy_c/dx at x in [0, 1].
  std::array<double, 2> camber(double x) const;
  // The analytic contour in Selig order, thickness applied normal to the camber line, at cosine-
  // spaced chord stations (points_per_side on each surface, the LE shared): chord 1, LE at (0, 0).
  structured::Points contour(std::size_t points_per_side, bool sharp_te) const;

private:
  std::string name_;
  int digits_ = 4;
  double thickness_ = 0;
  double m_ = 0, p_ = 0;                    // 4-digit
  double r_ = 0, k1_ = 0, k21_ = 0;         // 5-digit
  bool reflexed_ = false;
};

// NacaSection(code).contour(points_per_side, sharp_te) checked by make_airfoil.
Airfoil naca(const std::string& code, std::size_t points_per_side = 1001, bool sharp_te = true);

}  // namespace meshloom::airfoil
