#pragma once
// numpy <-> mask topology, shared by the topology and loop-removal bindings.
#include "convert.hpp"
#include "meshloom/image/topology.hpp"

namespace meshloom::bindings {

// dict voxels, components, loops, cavities, euler.
py::dict topology_dict(const image::MaskTopology& t);

}  // namespace meshloom::bindings
