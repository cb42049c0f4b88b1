// Skeletons, mask topology and loop removal (chapter 7.2.2).
#include <pybind11/stl.h>

#include "convert.hpp"
#include "image/voxels.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/image/loop_removal.hpp"
#include "meshloom/image/skeleton.hpp"
#include "meshloom/image/topology.hpp"

namespace meshloom::bindings {
namespace {

// A [k, j, i] uint8 array's bytes (copied: the algorithms work on their own copy anyway) and its size (i, j, k).
std::vector<std::uint8_t> mask_bytes(const py::array& mask, image::VoxelIndex& size) {
  if (mask.ndim() != 3) throw InputError("the mask must be a 3-D array indexed [k, j, i], got " + shape_text(mask));
  auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(mask);
  if (!a) throw InputError("the mask must be a uint8 array");
  size = {std::size_t(mask.shape(2)), std::size_t(mask.shape(1)), std::size_t(mask.shape(0))};
  return std::vector<std::uint8_t>(a.data(), a.data() + a.size());
}

py::dict topology_dict(const image::MaskTopology& t) {
  py::dict d;
  d["voxels"] = t.voxels;
  d["components"] = t.components;
  d["loops"] = t.loops;
  d["cavities"] = t.cavities;
  d["euler"] = t.euler;
  return d;
}

}  // namespace

void bind_loop_removal(py::module_& m) {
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
