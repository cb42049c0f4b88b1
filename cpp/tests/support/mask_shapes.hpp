#pragma once
// Binary test masks for the topology, skeleton and loop-removal tests.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshloom/image/voxels.hpp"

namespace meshloom::test {

struct Mask {
  image::VoxelIndex n;
  std::vector<std::uint8_t> v;
  Mask(std::size_t nx, std::size_t ny, std::size_t nz) : n{nx, ny, nz}, v(nx * ny * nz, 0) {}
  std::size_t flat(std::size_t i, std::size_t j, std::size_t k) const { return i + n[0] * (j + n[1] * k); }
  std::uint8_t& at(std::size_t i, std::size_t j, std::size_t k) { return v[flat(i, j, k)]; }
  // Sets the voxels of [lo, hi) to `value`.
  Mask& box(std::array<std::size_t, 3> lo, std::array<std::size_t, 3> hi, std::uint8_t value = 1) {
    for (std::size_t k = lo[2]; k < hi[2]; ++k)
      for (std::size_t j = lo[1]; j < hi[1]; ++j)
        for (std::size_t i = lo[0]; i < hi[0]; ++i) at(i, j, k) = value;
    return *this;
  }
  // A digital torus: voxels within `minor` of the circle of radius `major` about (ci, cj, ck) in the i-j plane.
  Mask& torus(double ci, double cj, double ck, double major, double minor) {
    for (std::size_t k = 0; k < n[2]; ++k)
      for (std::size_t j = 0; j < n[1]; ++j)
        for (std::size_t i = 0; i < n[0]; ++i) {
          const double x = double(i) - ci, y = double(j) - cj, z = double(k) - ck;
          const double rho = std::sqrt(x * x + y * y) - major;
          if (rho * rho + z * z <= minor * minor) at(i, j, k) = 1;
        }
    return *this;
  }
  std::size_t count() const {
    std::size_t c = 0;
    for (auto x : v) c += x;
    return c;
  }
};

}  // namespace meshloom::test
