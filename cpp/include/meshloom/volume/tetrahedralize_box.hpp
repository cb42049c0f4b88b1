#pragma once
// Quality tetrahedralization of an axis-aligned box (TetGen behind the scenes).
#include <array>

#include "meshloom/mesh_types.hpp"

namespace meshloom::volume {

// Tetrahedra filling the box [lo, hi] with every tetrahedron's volume below max_volume.
// Throws InputError for an empty box or a non-positive volume bound, MeshingError if TetGen fails.
TetMesh tetrahedralize_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                           double max_volume);

}  // namespace meshloom::volume
