#include <pybind11/stl.h>

#include "convert.hpp"
#include "image/voxels.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/image/fuzzy_connectedness.hpp"

namespace meshloom::bindings {
namespace {

template <class T>
std::vector<float> connect(const py::array& values, const image::VoxelGeometry& g, const std::vector<image::VoxelIndex>& seeds,
                           const image::FuzzyAffinity& affinity, double floor, const ProgressCallback& cb) {
  auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(values);
  const T* data = a.data();
  py::gil_scoped_release release;
  return image::fuzzy_connectedness(data, g, seeds, affinity, floor, cb);
}

}  // namespace

void bind_image_fuzzy_connectedness(py::module_& m) {
  m.def("fuzzy_connectedness", [](const py::array& values, const py::array& seeds, double mean, double sigma,
                                  double homogeneity_sigma, int side, double floor, py::object progress) {
    image::VoxelGeometry g;
    g.size = volume_size(values);
    const auto voxels = voxel_indices(seeds, "seed");
    const image::FuzzyAffinity affinity{mean, sigma, homogeneity_sigma, side};
    auto cb = python_progress(progress);
    const char kind = values.dtype().kind();
    std::vector<float> out;
    // uint8 and float32 images are read in place; other numbers as float64 (a copy).
    if (kind == 'b' || (kind == 'u' && values.itemsize() == 1)) out = connect<std::uint8_t>(values, g, voxels, affinity, floor, cb);
    else if (kind == 'f' && values.itemsize() == 4) out = connect<float>(values, g, voxels, affinity, floor, cb);
    else if (kind == 'f' || kind == 'i' || kind == 'u') out = connect<double>(values, g, voxels, affinity, floor, cb);
    else throw InputError("the volume must hold numbers, got dtype " + std::string(py::str(values.dtype())));
    return adopt_volume(std::move(out), g.size);
  }, py::arg("values"), py::arg("seeds"), py::arg("mean"), py::arg("sigma"), py::arg("homogeneity_sigma"), py::arg("side"),
     py::arg("floor"), py::arg("progress"),
     "float32 [k, j, i] fuzzy connectedness to the seeds (int64 (n, 3) voxel indices i, j, k); 0 below floor.");
}

}  // namespace meshloom::bindings
