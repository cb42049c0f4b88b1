#pragma once
// 3-vector arithmetic on centerline::Point, and a median, for the extraction's private files.
#include <algorithm>
#include <cmath>
#include <vector>

#include "meshloom/centerline/tree.hpp"

namespace meshloom::centerline::extraction {

inline Point operator+(const Point& a, const Point& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Point operator-(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Point operator*(double s, const Point& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline double operator|(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }  // dot
inline Point operator^(const Point& a, const Point& b) {  // cross
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double length(const Point& a) { return std::sqrt(a | a); }
inline double distance(const Point& a, const Point& b) { return length(a - b); }
// a / |a|, or the zero vector for a zero a.
inline Point unit(const Point& a) {
  const double l = length(a);
  return l > 0 ? (1.0 / l) * a : Point{0, 0, 0};
}
// The part of a perpendicular to the unit vector n.
inline Point across(const Point& a, const Point& n) { return a - (a | n) * n; }

// The median (the upper one of an even count) of `values`, 0 for none.
inline double median_of(std::vector<double> values) {
  if (values.empty()) return 0;
  auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace meshloom::centerline::extraction
