// Curve skeletons by topology-preserving thinning (chapter 7.2.2).
#include "convert.hpp"
#include "image/voxels.hpp"
#include "meshloom/image/skeleton.hpp"

namespace meshloom::bindings {

void bind_image_skeleton(py::module_& m) {
  m.def("is_simple_point", &image::is_simple_point, py::arg("neighbourhood"),
        "Whether the centre of a 3x3x3 neighbourhood (bit (di+1) + 3 (dj+1) + 9 (dk+1) set for object) is a "
        "(6, 26) simple point.");

  m.def("skeletonize", [](const py::array& mask, py::object progress) {
    image::VoxelIndex n;
    auto bytes = mask_bytes(mask, n);
    auto cb = python_progress(progress);
    std::vector<std::uint8_t> out;
    {
      py::gil_scoped_release release;
      out = image::skeletonize(bytes, n, cb);
    }
    return adopt_mask(std::move(out), n);
  }, py::arg("mask"), py::arg("progress"),
     "uint8 [k, j, i] curve skeleton (0/1) of the nonzero voxels of a uint8 [k, j, i] mask, (6, 26) topology kept.");
}

}  // namespace meshloom::bindings
