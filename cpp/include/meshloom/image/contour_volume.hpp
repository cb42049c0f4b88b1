#pragma once
// Isosurface of a scalar volume by VTK's Flying Edges (VTK stays behind the scenes): the anchor that
// Marching Tetrahedra (marching_tetrahedra.hpp) is compared with.
#include <array>
#include <cstddef>

#include "meshloom/mesh_types.hpp"

namespace meshloom::image {

// Triangles of the iso-surface values == iso of a volume stored x-fastest (index i + nx*(j + ny*k)),
// in physical coordinates origin + index * spacing.
TriangleSurface contour_volume(const double* values, const std::array<std::size_t, 3>& dims,
                               const std::array<double, 3>& spacing,
                               const std::array<double, 3>& origin, double iso);

}  // namespace meshloom::image
