#pragma once
// The voxel types every image algorithm shares: where a volume's voxels sit in patient space, and
// the index of one voxel. Volumes are stored i fastest (index i + size[0] * (j + size[1] * k)),
// i.e. as C-order numpy arrays indexed [k, j, i].
#include <array>
#include <cstddef>

namespace meshloom::image {

// Where voxel index (i, j, k) sits in patient space (mm): origin + direction * (spacing * ijk);
// the columns of `direction` are the physical directions of the i, j, k axes (ITK convention).
struct VoxelGeometry {
  std::array<std::size_t, 3> size{0, 0, 0};  // voxels along i, j, k
  std::array<double, 3> spacing{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0};
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major 3x3
};

using VoxelIndex = std::array<std::size_t, 3>;  // (i, j, k)

}  // namespace meshloom::image
