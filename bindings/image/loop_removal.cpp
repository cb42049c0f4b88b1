// Loop removal (chapter 7.2.2).
#include <pybind11/stl.h>

#include "convert.hpp"
#include "image/topology.hpp"
#include "image/voxels.hpp"
#include "meshloom/image/loop_removal.hpp"

namespace meshloom::bindings {

void bind_image_loop_removal(py::module_& m) {
  m.def("remove_loops", [](const py::array& mask, std::array<double, 3> spacing, const py::array& seeds,
                           bool keep_all_rings, const py::array& keep_rings, bool skeleton, py::object progress) {
    image::VoxelGeometry g;
    auto bytes = mask_bytes(mask, g.size);
    g.spacing = spacing;
    const auto seed_voxels = voxel_indices(seeds, "seed");
    image::LoopRemovalOptions options;
    options.keep_all_rings = keep_all_rings;
    options.keep_rings = voxel_indices(keep_rings, "ring to keep");
    options.skeleton = skeleton;
    auto cb = python_progress(progress);
    image::LoopRemovalResult r;
    {
      py::gil_scoped_release release;
      r = image::remove_loops(bytes, g, seed_voxels, options, cb);
    }
    py::list loops;
    for (const auto& c : r.loops) {
      py::dict d;
      d["index"] = c.index;
      d["round"] = c.round;
      d["kept"] = c.kept;
      d["skeleton_voxels"] = c.skeleton_voxels;
      d["length_mm"] = c.length_mm;
      d["cut_voxel"] = py::make_tuple(c.cut_voxel[0], c.cut_voxel[1], c.cut_voxel[2]);
      d["cut_normal"] = py::make_tuple(c.cut_normal[0], c.cut_normal[1], c.cut_normal[2]);
      d["cut_voxels"] = c.cut_voxels;
      d["cut_area_mm2"] = c.cut_area_mm2;
      d["neck_ratio"] = c.neck_ratio;
      d["ostium_distance_mm"] = c.ostium_distance_mm;
      loops.append(d);
    }
    py::dict out;
    out["mask"] = adopt_mask(std::move(r.mask), g.size);
    out["skeleton"] = r.skeleton.empty() ? py::object(py::none()) : py::object(adopt_mask(std::move(r.skeleton), g.size));
    out["loops"] = loops;
    out["before"] = topology_dict(r.before);
    out["after"] = topology_dict(r.after);
    out["detached_voxels"] = r.detached_voxels;
    out["cavities_filled"] = r.cavities_filled;
    out["contacts_removed"] = r.contacts_removed;
    out["rounds"] = r.rounds;
    return out;
  }, py::arg("mask"), py::arg("spacing"), py::arg("seeds"), py::arg("keep_all_rings"), py::arg("keep_rings"),
     py::arg("skeleton"), py::arg("progress"),
     "Loop removal on a 0/1 uint8 [k, j, i] mask; seeds and keep_rings are int64 (n, 3) voxel indices (i, j, k). "
     "Returns a dict: mask, skeleton (or None), loops (list of dicts), before/after topology, clean-up counts.");
}

}  // namespace meshloom::bindings
