#pragma once
// Internal: the box around a mask's object voxels, copied out with a background margin and
// written back. Topology counts and thinning run on that box: a vessel tree fills a small part of
// a CT volume, and with a margin of background every object voxel has all 26 neighbours inside
// the box, so the inner loops need no bounds checks.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshloom/image/voxels.hpp"

namespace meshloom::image::detail {

struct Box {
  std::array<std::ptrdiff_t, 3> lo{0, 0, 0};  // voxel (0, 0, 0) of the box in the volume (may be < 0)
  VoxelIndex n{0, 0, 0};                      // voxels of the box along i, j, k
  std::size_t sy = 0, sz = 0;                 // flat strides of the box
  std::size_t flat(std::size_t i, std::size_t j, std::size_t k) const { return i + sy * j + sz * k; }
  std::size_t count() const { return sz * n[2]; }
  // The box voxel of volume voxel v (v must lie in the box).
  std::size_t of(const VoxelIndex& v) const {
    return flat(std::size_t(std::ptrdiff_t(v[0]) - lo[0]), std::size_t(std::ptrdiff_t(v[1]) - lo[1]),
                std::size_t(std::ptrdiff_t(v[2]) - lo[2]));
  }
  // The volume voxel of box voxel q.
  VoxelIndex volume_voxel(std::size_t q) const {
    return {std::size_t(std::ptrdiff_t(q % sy) + lo[0]), std::size_t(std::ptrdiff_t((q / sy) % n[1]) + lo[1]),
            std::size_t(std::ptrdiff_t(q / sz) + lo[2])};
  }
  bool contains(const VoxelIndex& v) const {
    for (int a = 0; a < 3; ++a)
      if (std::ptrdiff_t(v[a]) < lo[a] || std::ptrdiff_t(v[a]) >= lo[a] + std::ptrdiff_t(n[a])) return false;
    return true;
  }
};

// The box of the nonzero voxels grown by `margin` on every side; false for an all-zero mask.
bool object_box(const std::vector<std::uint8_t>& mask, const VoxelIndex& size, std::size_t margin, Box& box);

// The box's voxels as 0/1 (voxels past the volume's border are 0).
std::vector<std::uint8_t> crop(const std::vector<std::uint8_t>& mask, const VoxelIndex& size, const Box& box);

// Writes the box's voxels that lie in the volume back into the mask.
void uncrop(const std::vector<std::uint8_t>& part, const Box& box, std::vector<std::uint8_t>& mask,
            const VoxelIndex& size);

// The 26 neighbour offsets in a box, and each one's (di, dj, dk).
struct Neighbourhood {
  std::ptrdiff_t offset[27];
  int d[27][3];
  explicit Neighbourhood(const Box& box);
};

}  // namespace meshloom::image::detail
