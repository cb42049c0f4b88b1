#pragma once
// Topology of a binary mask in the (6, 26) pairing: the object is connected through voxel faces,
// the background through faces, edges and corners. After the region-growing post-check (see
// region_growing.hpp) every link of the Marching Tetrahedra split is backed by a face path, so
// these are also the numbers of the mask's surface: one surface per component and per cavity,
// of total genus `loops`.
//
// The counts come from the Euler characteristic of the cubical complex spanned by the object's
// voxel centres (vertices, face links, unit squares and unit cubes whose corners are all object):
// euler = V - E + S - C = components - loops + cavities, with components and cavities counted by
// flood fill. Only the box around the object is visited.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshloom/image/voxels.hpp"

namespace meshloom::image {

struct MaskTopology {
  std::size_t voxels = 0;      // object voxels
  std::size_t components = 0;  // face-connected object components (b0)
  std::size_t loops = 0;       // independent loops: tunnels and handles, the surfaces' total genus (b1)
  std::size_t cavities = 0;    // background pockets enclosed by the object (b2)
  long long euler = 0;         // components - loops + cavities
};

// The topology of a mask of size[0] * size[1] * size[2] bytes (i fastest, nonzero = object).
// InputError for an empty size or a mask size that does not match.
MaskTopology mask_topology(const std::vector<std::uint8_t>& mask, const VoxelIndex& size);

// Sets every background voxel enclosed by the object (not 26-connected to the volume's border or
// beyond) to 1; returns the number of voxels filled. Afterwards mask_topology(...).cavities == 0.
std::size_t fill_cavities(std::vector<std::uint8_t>& mask, const VoxelIndex& size);

// Clears every object voxel that no face path joins to a seed; returns the number cleared.
// InputError for a seed outside the volume.
std::size_t keep_seed_components(std::vector<std::uint8_t>& mask, const VoxelIndex& size,
                                 const std::vector<VoxelIndex>& seeds);

}  // namespace meshloom::image
