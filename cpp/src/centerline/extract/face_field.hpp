#pragma once
// The linear vector field of a triangle (step 2 of extract.hpp): the corner vectors projected
// onto the face's plane and interpolated linearly, its zero, and the zero's type by the
// eigenvalues of the 2x2 Jacobian.
#include <array>

#include "meshloom/centerline/extract.hpp"

namespace meshloom::centerline::extraction {

// Fills `out` and returns true, or returns false for a face of (nearly) zero area. The zero is
// found as barycentric coordinates l with sum_k l_k w_k = 0 and sum_k l_k = 1 (w_k the projected
// vectors): l_k is proportional to the 2-D cross product of the other two w, which is exact for
// any corner order and needs no inverse of the face's own coordinates.
bool solve_face_field(const std::array<Point, 3>& corners, const std::array<Point, 3>& vectors, FaceSingularity& out);

}  // namespace meshloom::centerline::extraction
