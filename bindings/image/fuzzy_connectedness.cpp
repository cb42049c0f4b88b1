#include <pybind11/stl.h>

#include "convert.hpp"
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

void bind_fuzzy_connectedness(py::module_& m) {
  m.def("fuzzy_connectedness", [](const py::array& values, const py::array& seeds, double mean, double sigma,
                                  double homogeneity_sigma, int side, double floor, py::object progress) {
    if (values.ndim() != 3) throw InputError("the volume must be a 3-D array indexed [k, j, i], got " + shape_text(values));
    image::VoxelGeometry g;
    g.size = {std::size_t(values.shape(2)), std::size_t(values.shape(1)), std::size_t(values.shape(0))};
    auto s = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(seeds);
    if (!s || s.ndim() != 2 || s.shape(1) != 3)
      throw InputError("seeds must be an (n, 3) array of voxel indices (i, j, k), got " + shape_text(seeds));
    std::vector<image::VoxelIndex> voxels(std::size_t(s.shape(0)));
    for (std::size_t q = 0; q < voxels.size(); ++q)
      for (int c = 0; c < 3; ++c) {
        const std::int64_t v = s.at(py::ssize_t(q), c);
        if (v < 0) throw InputError("seed " + std::to_string(q) + " has a negative voxel index: it is outside the volume");
        voxels[q][c] = std::size_t(v);
      }
    const image::FuzzyAffinity affinity{mean, sigma, homogeneity_sigma, side};
    auto cb = python_progress(progress);
    const char kind = values.dtype().kind();
    std::vector<float> out;
    // uint8 and float32 images are read in place; other numbers as float64 (a copy).
    if (kind == 'b' || (kind == 'u' && values.itemsize() == 1)) out = connect<std::uint8_t>(values, g, voxels, affinity, floor, cb);
    else if (kind == 'f' && values.itemsize() == 4) out = connect<float>(values, g, voxels, affinity, floor, cb);
    else if (kind == 'f' || kind == 'i' || kind == 'u') out = connect<double>(values, g, voxels, affinity, floor, cb);
    else throw InputError("the volume must hold numbers, got dtype " + std::string(py::str(values.dtype())));
    auto* owned = new std::vector<float>(std::move(out));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<float>*>(p); });
    return py::array_t<float>({py::ssize_t(g.size[2]), py::ssize_t(g.size[1]), py::ssize_t(g.size[0])}, owned->data(),
                              free_when_done);
  }, py::arg("values"), py::arg("seeds"), py::arg("mean"), py::arg("sigma"), py::arg("homogeneity_sigma"), py::arg("side"),
     py::arg("floor"), py::arg("progress"),
     "float32 [k, j, i] fuzzy connectedness to the seeds (int64 (n, 3) voxel indices i, j, k); 0 below floor.");
}

}  // namespace meshloom::bindings
