#pragma once
// numpy <-> voxel conversions shared by the image bindings: volumes are [k, j, i] arrays, voxel
// indices (i, j, k) rows, masks uint8 arrays handed back without a copy.
#include <cstdint>
#include <string>
#include <vector>

#include "convert.hpp"
#include "meshloom/image/voxels.hpp"

namespace meshloom::bindings {

// The size (i, j, k) of a 3-D [k, j, i] array; InputError for other dimensions.
image::VoxelIndex volume_size(const py::array& values);

// Rows (i, j, k) of an (n, 3) integer array; InputError naming `what` for another shape or a
// negative index (outside the volume, rather than wrapped around).
std::vector<image::VoxelIndex> voxel_indices(const py::array& points, const std::string& what);

// A [k, j, i] uint8 array's bytes (copied: the algorithms work on their own copy anyway) and its size
// (i, j, k); InputError for another dimension or dtype.
std::vector<std::uint8_t> mask_bytes(const py::array& mask, image::VoxelIndex& size);

// Voxel values handed to numpy without a copy, as a [k, j, i] array of size n (i, j, k).
template <class T>
py::array_t<T> adopt_volume(std::vector<T>&& values, const image::VoxelIndex& n) {
  return adopt(std::move(values), {py::ssize_t(n[2]), py::ssize_t(n[1]), py::ssize_t(n[0])});
}

inline py::array_t<std::uint8_t> adopt_mask(std::vector<std::uint8_t>&& mask, const image::VoxelIndex& n) {
  return adopt_volume(std::move(mask), n);
}

}  // namespace meshloom::bindings
