#pragma once
// Steps 1 and 2 of extract.hpp, the only file of the extraction that sees CGAL: the Delaunay
// tetrahedrization, the inside test of its tetrahedra and the cross-section faces with their
// field singularities (before the ring part of the noise rule).
#include <array>
#include <cstdint>
#include <vector>

#include "meshloom/centerline/extract.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::centerline::extraction {

// The tolerance of "the zero lies in the face": barycentric coordinates >= -this. Where the axis
// crosses a face near its edge, rounding must not drop it from both faces.
constexpr double kInFaceTolerance = 0.02;

struct CenterPoint {
  Point position{};                    // the face field's zero (mm)
  Point normal{};                      // the face's unit normal
  std::array<std::int32_t, 3> corners{};  // ranks of the wall points in insertion order, ascending
  std::array<std::int32_t, 2> cells{};    // the inside tetrahedra sharing the face (-1: none)
  double radius = 0;                   // mean distance across the normal from the corners (mm)
};

struct FaceScan {
  std::vector<CenterPoint> centers;  // ordered by corners
};

// The points with use[i] set, tetrahedrized; the counts and seconds of these stages go into
// `stats` (noise_rejected: the singular faces whose corners do not point at the zero). InputError
// when the points span no volume (all on a plane or a line).
FaceScan scan_faces(const std::vector<Point>& points, const std::vector<Point>& inward, const std::vector<char>& use,
                    const ExtractOptions& options, ExtractStats& stats, const ProgressCallback& progress);

}  // namespace meshloom::centerline::extraction
