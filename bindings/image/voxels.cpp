#include "image/voxels.hpp"

#include "meshloom/errors.hpp"

namespace meshloom::bindings {

image::VoxelIndex volume_size(const py::array& values) {
  if (values.ndim() != 3) throw InputError("the volume must be a 3-D array indexed [k, j, i], got " + shape_text(values));
  return {std::size_t(values.shape(2)), std::size_t(values.shape(1)), std::size_t(values.shape(0))};
}

std::vector<image::VoxelIndex> voxel_indices(const py::array& points, const std::string& what) {
  auto a = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(points);
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw InputError(what + " must be an (n, 3) array of voxel indices (i, j, k), got " + shape_text(points));
  std::vector<image::VoxelIndex> out(std::size_t(a.shape(0)));
  for (std::size_t s = 0; s < out.size(); ++s)
    for (int c = 0; c < 3; ++c) {
      const std::int64_t v = a.at(py::ssize_t(s), c);
      if (v < 0)
        throw InputError(what + " " + std::to_string(s) + " has a negative voxel index " + std::to_string(v) +
                         ": it is outside the volume");
      out[s][c] = std::size_t(v);
    }
  return out;
}

std::vector<std::uint8_t> mask_bytes(const py::array& mask, image::VoxelIndex& size) {
  if (mask.ndim() != 3) throw InputError("the mask must be a 3-D array indexed [k, j, i], got " + shape_text(mask));
  auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(mask);
  if (!a) throw InputError("the mask must be a uint8 array");
  size = {std::size_t(mask.shape(2)), std::size_t(mask.shape(1)), std::size_t(mask.shape(0))};
  return std::vector<std::uint8_t>(a.data(), a.data() + a.size());
}

}  // namespace meshloom::bindings
