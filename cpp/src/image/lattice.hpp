#pragma once
// Flat indices of a voxel lattice and its face (6-) neighbours, shared by the image algorithms.
// Index is 32-bit when the volume allows (a 512 x 512 x 200 CT does): half the queues' memory and
// much cheaper divisions when a flat index is split into (i, j, k).
#include <cstddef>

#include "meshloom/image/voxels.hpp"

namespace meshloom::image {

template <class Index>
struct Lattice {
  Index nx, ny, nz, sy, sz;
  explicit Lattice(const VoxelIndex& n) : nx(Index(n[0])), ny(Index(n[1])), nz(Index(n[2])), sy(nx), sz(nx * ny) {}
  Index flat(std::size_t i, std::size_t j, std::size_t k) const { return Index(i + sy * j + sz * k); }
  // Calls f on each of the (up to six) face neighbours of q inside the lattice.
  template <class F>
  void for_face_neighbours(Index q, F&& f) const {
    const Index i = q % nx, j = (q / nx) % ny, k = q / sz;
    if (i > 0) f(q - 1);
    if (i + 1 < nx) f(q + 1);
    if (j > 0) f(q - sy);
    if (j + 1 < ny) f(q + sy);
    if (k > 0) f(q - sz);
    if (k + 1 < nz) f(q + sz);
  }
};

}  // namespace meshloom::image
