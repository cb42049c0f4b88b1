#pragma once
// Marching Tetrahedra (chapter 7.2.2): the iso-surface of a volume, closed, 2-manifold and
// oriented outward, from one fixed split of every voxel cube into six tetrahedra around its main
// diagonal (Freudenthal / Kuhn). The split is the same in every cube, so neighbouring cubes cut
// their shared faces along the same diagonal and the surface has no cracks; each tetrahedron cut
// by the surface gives one triangle or two, so the surface's topology is that of the region
// {value >= iso} (voxels outside the volume count as outside, which closes the surface).
//
// The volume is streamed two z-slices at a time and only cubes that straddle the iso-value do any
// work, so memory is the output plus two slices of edge indices.
#include <cstdint>

#include "meshloom/image/voxels.hpp"
#include "meshloom/mesh_types.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::image {

// values: size[0] * size[1] * size[2] samples, i fastest (index i + size[0] * (j + size[1] * k)),
// i.e. a C-order numpy array indexed [k, j, i]. Returns triangles whose normals point out of
// {value >= iso}. InputError for empty or non-finite input, bad spacing or direction.
TriangleSurface marching_tetrahedra(const float* values, const VoxelGeometry& geometry, double iso,
                                    const ProgressCallback& progress = {});
TriangleSurface marching_tetrahedra(const double* values, const VoxelGeometry& geometry, double iso,
                                    const ProgressCallback& progress = {});
TriangleSurface marching_tetrahedra(const std::uint8_t* values, const VoxelGeometry& geometry, double iso,
                                    const ProgressCallback& progress = {});

}  // namespace meshloom::image
