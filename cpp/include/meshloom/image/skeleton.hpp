#pragma once
// Curve skeletons of binary masks by topology-preserving thinning (chapter 7.2.2, the first step
// of loop removal), in the (6, 26) topology of the segmentation: object voxels connect through
// faces, background voxels through faces, edges and corners (see topology.hpp).
//
// The thinning is Lee, Kashyap and Chu's (1994) scheme with the simple-point test of Bertrand and
// Malandain (1994) for the (6, 26) pair: six directional sub-iterations (-i, +i, -j, +j, -k, +k);
// each collects the border voxels open in that direction that are simple and are not curve ends,
// then deletes them one by one, testing each again just before, so that every single deletion
// keeps the topology (deleting simple points one at a time never changes components, loops or
// cavities). Repeats until a whole round deletes nothing. Curve ends (one face neighbour) stay,
// so a tube thins to its centre curve and a ring to a closed curve: the skeleton has the mask's
// components, loops and cavities, and its voxels are face-connected.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshloom/image/voxels.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::image {

// Whether the centre of a 3 x 3 x 3 neighbourhood is a simple point for the (6, 26) topology:
// deleting it changes no component, loop or cavity of either the object or the background. Bit
// (di + 1) + 3 (dj + 1) + 9 (dk + 1) of `neighbourhood` is set for an object voxel at offset
// (di, dj, dk); the centre bit (13) is ignored. Holds when the object voxels of the 18-neighbourhood
// that are face-connected to the centre form one face-connected set there (T6 = 1) and the
// background voxels of the 26-neighbourhood form one 26-connected set (T26 = 1).
bool is_simple_point(std::uint32_t neighbourhood);

// The curve skeleton (0/1, same layout as the mask: size[0] * size[1] * size[2] bytes, i fastest)
// of the nonzero voxels of `mask`. Only the box around the object is visited. InputError for an
// empty size or a mask size that does not match; an all-zero mask gives an all-zero skeleton.
std::vector<std::uint8_t> skeletonize(const std::vector<std::uint8_t>& mask, const VoxelIndex& size,
                                      const ProgressCallback& progress = {});

}  // namespace meshloom::image
