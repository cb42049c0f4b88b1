#pragma once
// One-dimensional point distributions ("stretching functions"). Every function returns the n
// normalized positions s_0 = 0 < s_1 < ... < s_{n-1} = 1 (fractions of a length) unless it says
// otherwise; spacings are given in the same units as `length`. An infeasible combination of
// spacings, counts and lengths is an InputError whose message names it.
#include <cstddef>
#include <vector>

namespace meshloom::structured {

// n equally spaced positions.
std::vector<double> uniform(std::size_t n);

// Eq. 3.3.1 of the lectures: delta_i = L (1 - exp(s i / N)) / (1 - exp(s)), i = 0..N, returned as
// physical distances (delta_0 = 0, delta_N = L). s > 0 clusters points near i = 0, s < 0 near
// i = N, s = 0 is the uniform limit.
std::vector<double> exponential(double L, std::size_t N, double s);

// n positions over `length` whose spacings grow geometrically from `first_spacing`; the ratio is
// solved for. Infeasible when first_spacing >= length.
std::vector<double> geometric(std::size_t n, double first_spacing, double length);

// The common growth ratio of geometric(n, first_spacing, length).
double geometric_ratio(std::size_t n, double first_spacing, double length);

// Vinokur's one-sided hyperbolic-tangent distribution with the first spacing met exactly.
std::vector<double> tanh_one_sided(std::size_t n, double first_spacing, double length);

// Vinokur's two-sided hyperbolic-tangent distribution with both end spacings met exactly.
std::vector<double> tanh_two_sided(std::size_t n, double first_spacing, double last_spacing,
                                   double length);

// tanh_two_sided behind a geometric ramp, for an end that must start much finer than the rest
// (a blunt trailing edge's corner, where the surface meets a wall of first-cell spacing). From 0
// the spacings are first_spacing * r^k, k = 0 .. m-1, with m the fewest cells for which
// r = (blend_spacing / first_spacing)^(1/m) <= growth; the rest of the points are
// tanh_two_sided(blend_spacing, last_spacing) over the rest of the length, so its first spacing is
// first_spacing * r^m and the ramp joins it with the ratio r. first_spacing >= blend_spacing: no
// ramp, tanh_two_sided itself. InputError for a growth that is not a finite number above 1, a
// blend_spacing that is not positive, a ramp that leaves fewer than 3 points or too little length
// for the tanh (the message says how many points the ramp takes), and a tanh on the points left
// whose neighbouring spacings differ by more than growth: no two neighbouring spacings of the
// result differ by a ratio above growth.
std::vector<double> ramped_tanh(std::size_t n, double first_spacing, double growth, double blend_spacing,
                                double last_spacing, double length);

// Number of cells of ramped_tanh's geometric ramp (0 when first_spacing >= blend_spacing).
std::size_t ramp_cells(double first_spacing, double growth, double blend_spacing);

// InputError unless positions are finite, strictly increasing and run from 0 to 1.
void validate_distribution(const std::vector<double>& positions, const char* what);

}  // namespace meshloom::structured
