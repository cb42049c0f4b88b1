#pragma once
// Small 3-vector helpers shared by the tests of the 3-D projections.
#include <array>
#include <cmath>

namespace meshloom::test {
using Vec3 = std::array<double, 3>;
inline Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
}  // namespace meshloom::test
