// Mask topology in the (6, 26) pairing (chapter 7.2.2).
#include "image/topology.hpp"

#include "image/voxels.hpp"

namespace meshloom::bindings {

py::dict topology_dict(const image::MaskTopology& t) {
  py::dict d;
  d["voxels"] = t.voxels;
  d["components"] = t.components;
  d["loops"] = t.loops;
  d["cavities"] = t.cavities;
  d["euler"] = t.euler;
  return d;
}

void bind_image_topology(py::module_& m) {
  m.def("mask_topology", [](const py::array& mask) {
    image::VoxelIndex n;
    auto bytes = mask_bytes(mask, n);
    image::MaskTopology t;
    {
      py::gil_scoped_release release;
      t = image::mask_topology(bytes, n);
    }
    return topology_dict(t);
  }, py::arg("mask"), "dict voxels, components, loops, cavities, euler of a uint8 [k, j, i] mask ((6, 26) topology).");
}

}  // namespace meshloom::bindings
