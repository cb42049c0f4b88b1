#pragma once
// Delaunay triangulation of planar points (CGAL behind the scenes). In the surface area: capping a
// vessel's cut ends is a planar triangulation too.
#include <array>
#include <cstdint>
#include <vector>

namespace meshloom::surface {

// Triangles of the Delaunay triangulation, counter-clockwise, as indices into `points`.
// Throws InputError for fewer than 3 points, non-finite coordinates or duplicate points.
std::vector<std::array<std::int64_t, 3>> delaunay_2d(const std::vector<std::array<double, 2>>& points);

}  // namespace meshloom::surface
