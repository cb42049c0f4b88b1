#pragma once
// Internal: the zero level {value >= 0} of a field on a large lattice, contoured by Marching
// Tetrahedra (image/marching_tetrahedra.hpp) one block at a time and stitched into one surface.
//
// The lattice is cut into blocks of `block_cells` cells a side that share their face planes. Only
// blocks that some item's box touches are sampled (the field is taken as negative elsewhere), and
// only blocks with values of both signs are contoured. Marching Tetrahedra closes each block's
// surface at its border through the cubes beyond it; every triangle of such a cube has a vertex
// strictly outside the block (a vertex on an edge that leaves the block, at least 1e-4 cell from
// its end), so keeping the triangles whose vertices all lie in the block keeps exactly the
// triangles of the block's own cubes. The lattice's split of cubes into tetrahedra is the same in
// every cube and the values on a shared face plane are the same in both blocks, so the kept
// triangles are those of one Marching Tetrahedra pass over the whole lattice: the vertices on the
// face planes are merged by their lattice edge, and the surface is closed, 2-manifold and
// outward whenever the field is negative on the lattice's outer layer.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "meshloom/mesh_types.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::centerline::detail {

using LatticeIndex = std::array<std::int64_t, 3>;

// A box of lattice points, both ends included.
struct LatticeBox {
  LatticeIndex lo{0, 0, 0};
  LatticeIndex hi{0, 0, 0};
};

// Lattice point (i, j, k) sits at origin + spacing * (i, j, k), mm.
struct Lattice {
  std::array<double, 3> origin{0, 0, 0};
  double spacing = 1;
  LatticeIndex size{0, 0, 0};  // points along each axis (>= 2)
};

// Writes the field at the block's points into values (i fastest over the block's box, initialised
// to `outside`), from the items (indices into the boxes given) whose boxes touch the block.
using FillBlock = std::function<void(const LatticeBox& block, const std::vector<std::size_t>& items, float* values)>;

struct BlockwiseSurface {
  TriangleSurface surface;  // mm
  std::size_t blocks = 0;   // blocks that held a part of it
};

// The contour of the field that `fill` gives. `item_boxes` (inside the lattice) say where each item
// can make the field non-negative; `outside` (< 0) is the field's value away from every item.
// Blocks run in parallel; the result does not depend on the number of threads.
BlockwiseSurface contour_blockwise(const Lattice& lattice, const std::vector<LatticeBox>& item_boxes, float outside,
                                   const FillBlock& fill, std::int64_t block_cells, const ProgressCallback& progress);

}  // namespace meshloom::centerline::detail
