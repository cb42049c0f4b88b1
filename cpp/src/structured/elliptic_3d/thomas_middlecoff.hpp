#pragma once
// Thomas-Middlecoff control functions of a 3-D block (internal to the library): for each index
// direction d, P_d = -(r_d . r_dd) / |r_d|^2 of the d-lines on the boundary faces that contain
// them (the four faces across the two other directions e, f), blended into the block by
// transfinite interpolation in the arc-length fractions along the e- and f-lines through each
// point (linearly across one direction when the other is periodic). With both e and f periodic
// no face carries d-lines: the d-line where their cuts meet gives its control to all (as a 2-D
// O-grid takes Q from its branch cut). The scaled form of elliptic_3d.hpp needs exactly these
// values: a tensor-product grid of 1-D distributions is then an exact solution.
#include <array>
#include <cstddef>
#include <vector>

namespace meshloom::structured::internal {

// p: points flat as (i * n1 + j) * n2 + k; periodic[d]: planes 0 and n_d - 1 coincide.
// Returns (P, Q, R) at every point. InputError where a line has coincident points.
std::vector<std::array<double, 3>> thomas_middlecoff_3d(const std::vector<std::array<double, 3>>& p,
                                                        const std::array<std::size_t, 3>& n,
                                                        const std::array<bool, 3>& periodic);

}  // namespace meshloom::structured::internal
