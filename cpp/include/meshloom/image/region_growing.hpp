#pragma once
// Connected-threshold region growing under topological control (chapter 7.2.2). The object grows
// from the seeds through faces only (6-connectivity), then a post-check removes the contacts by an
// edge or a vertex that the Marching Tetrahedra split would join: that split (see
// marching_tetrahedra.hpp) links voxel centres along the faces, the face diagonals +-(1,1,0),
// +-(1,0,1), +-(0,1,1) and the main diagonal +-(1,1,1). A diagonal link between two object voxels is
// harmless when a face path through the same square (or cube) joins them too; otherwise one of
// the two is reassigned to the background. Afterwards every link of the split is backed by a face
// path, so the object's 6-connected components are exactly the components Marching Tetrahedra
// sees, and its surface has one component per 6-connected component (plus one per enclosed cavity).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshloom/image/voxels.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::image {

// The mask (size[0] * size[1] * size[2] bytes, i fastest, 1 = object) of the voxels with
// lower <= value <= upper that a face path inside that range joins to a seed, after the post-check
// below (seed voxels are never removed) and with only the components holding a seed kept.
// Memory: the mask plus a queue of voxel indices. InputError for an empty volume, no seeds, a seed
// outside the volume, a seed whose value lies outside [lower, upper] (the segmentation would be
// empty), every voxel inside [lower, upper] (the whole volume would be selected), non-finite
// voxels or thresholds, lower > upper.
std::vector<std::uint8_t> connected_threshold(const float* values, const VoxelGeometry& geometry,
                                              const std::vector<VoxelIndex>& seeds, double lower, double upper,
                                              const ProgressCallback& progress = {});
std::vector<std::uint8_t> connected_threshold(const double* values, const VoxelGeometry& geometry,
                                              const std::vector<VoxelIndex>& seeds, double lower, double upper,
                                              const ProgressCallback& progress = {});
std::vector<std::uint8_t> connected_threshold(const std::uint8_t* values, const VoxelGeometry& geometry,
                                              const std::vector<VoxelIndex>& seeds, double lower, double upper,
                                              const ProgressCallback& progress = {});

// The post-check alone, in place on a 0/1 mask of `size` voxels: every object voxel pair linked by
// a face or main diagonal of the Marching Tetrahedra split without a face path through their
// square (cube) loses one voxel (the one with fewer face neighbours in the object, never a
// `keep` voxel; when both are kept, the square or cube is filled instead). Repeats until no such
// pair is left; returns the number of voxels changed. InputError for an empty size, a mask size
// that does not match, or a `keep` voxel outside the volume.
std::size_t remove_diagonal_contacts(std::vector<std::uint8_t>& mask, const VoxelIndex& size,
                                     const std::vector<VoxelIndex>& keep = {});

}  // namespace meshloom::image
