#include <pybind11/stl.h>

#include "convert.hpp"
#include "image/voxels.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/image/region_growing.hpp"

namespace meshloom::bindings {
namespace {

template <class T>
std::vector<std::uint8_t> grow(const py::array& values, const image::VoxelGeometry& g,
                               const std::vector<image::VoxelIndex>& seeds, double lower, double upper,
                               const ProgressCallback& cb) {
  auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(values);
  const T* data = a.data();
  py::gil_scoped_release release;
  return image::connected_threshold(data, g, seeds, lower, upper, cb);
}

}  // namespace

void bind_image_region_growing(py::module_& m) {
  m.def("connected_threshold", [](const py::array& values, std::array<double, 3> spacing, const py::array& seeds,
                                  double lower, double upper, py::object progress) {
    image::VoxelGeometry g;
    g.size = volume_size(values);
    g.spacing = spacing;
    const auto voxels = voxel_indices(seeds, "seed");
    auto cb = python_progress(progress);
    const char kind = values.dtype().kind();
    std::vector<std::uint8_t> mask;
    // uint8 and float32 images are read in place; other numbers as float64 (a copy).
    if (kind == 'b' || (kind == 'u' && values.itemsize() == 1)) mask = grow<std::uint8_t>(values, g, voxels, lower, upper, cb);
    else if (kind == 'f' && values.itemsize() == 4) mask = grow<float>(values, g, voxels, lower, upper, cb);
    else if (kind == 'f' || kind == 'i' || kind == 'u') mask = grow<double>(values, g, voxels, lower, upper, cb);
    else throw InputError("the volume must hold numbers, got dtype " + std::string(py::str(values.dtype())));
    return adopt_mask(std::move(mask), g.size);
  }, py::arg("values"), py::arg("spacing"), py::arg("seeds"), py::arg("lower"), py::arg("upper"), py::arg("progress"),
     "uint8 mask [k, j, i] of the voxels in [lower, upper] face-connected to the seeds (int64 (n, 3) voxel "
     "indices i, j, k), after the edge/vertex-contact post-check.");

  m.def("remove_diagonal_contacts", [](const py::array& mask, const py::array& keep) {
    const auto n = volume_size(mask);
    auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(mask);
    std::vector<std::uint8_t> m(a.data(), a.data() + a.size());
    const auto voxels = voxel_indices(keep, "voxel to keep");
    std::size_t changed;
    {
      py::gil_scoped_release release;
      changed = image::remove_diagonal_contacts(m, n, voxels);
    }
    return py::make_tuple(adopt_mask(std::move(m), n), changed);
  }, py::arg("mask"), py::arg("keep"),
     "(uint8 mask [k, j, i] copy, voxels changed): the post-check alone on a 0/1 mask; keep is int64 (n, 3) (i, j, k).");
}

}  // namespace meshloom::bindings
