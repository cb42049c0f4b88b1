#include "voxel_box.hpp"

#include <algorithm>
#include <cstring>

namespace meshloom::image::detail {

bool object_box(const std::vector<std::uint8_t>& mask, const VoxelIndex& size, std::size_t margin, Box& box) {
  std::size_t lo[3] = {size[0], size[1], size[2]}, hi[3] = {0, 0, 0};
  bool any = false;
  for (std::size_t k = 0, q = 0; k < size[2]; ++k)
    for (std::size_t j = 0; j < size[1]; ++j, q += size[0]) {
      const std::uint8_t* row = mask.data() + q;
      // Rows are mostly empty: find the first and last object voxel by memchr-like scans.
      std::size_t a = 0;
      while (a < size[0] && !row[a]) ++a;
      if (a == size[0]) continue;
      std::size_t b = size[0];
      while (!row[b - 1]) --b;
      any = true;
      lo[0] = std::min(lo[0], a), hi[0] = std::max(hi[0], b);
      lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j + 1);
      lo[2] = std::min(lo[2], k), hi[2] = std::max(hi[2], k + 1);
    }
  if (!any) return false;
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = std::ptrdiff_t(lo[a]) - std::ptrdiff_t(margin);
    box.n[a] = hi[a] - lo[a] + 2 * margin;
  }
  box.sy = box.n[0];
  box.sz = box.n[0] * box.n[1];
  return true;
}

namespace {

// Calls f(volume row start, box row start, length) for every box row's part inside the volume.
template <class F>
void for_rows(const Box& box, const VoxelIndex& size, F&& f) {
  const std::ptrdiff_t i0 = std::max<std::ptrdiff_t>(box.lo[0], 0);
  const std::ptrdiff_t i1 = std::min<std::ptrdiff_t>(box.lo[0] + std::ptrdiff_t(box.n[0]), std::ptrdiff_t(size[0]));
  if (i1 <= i0) return;
  for (std::size_t k = 0; k < box.n[2]; ++k) {
    const std::ptrdiff_t vk = std::ptrdiff_t(k) + box.lo[2];
    if (vk < 0 || vk >= std::ptrdiff_t(size[2])) continue;
    for (std::size_t j = 0; j < box.n[1]; ++j) {
      const std::ptrdiff_t vj = std::ptrdiff_t(j) + box.lo[1];
      if (vj < 0 || vj >= std::ptrdiff_t(size[1])) continue;
      f(std::size_t(i0) + size[0] * (std::size_t(vj) + size[1] * std::size_t(vk)),
        box.flat(std::size_t(i0 - box.lo[0]), j, k), std::size_t(i1 - i0));
    }
  }
}

}  // namespace

std::vector<std::uint8_t> crop(const std::vector<std::uint8_t>& mask, const VoxelIndex& size, const Box& box) {
  std::vector<std::uint8_t> part(box.count(), 0);
  for_rows(box, size, [&](std::size_t v, std::size_t b, std::size_t len) {
    for (std::size_t t = 0; t < len; ++t) part[b + t] = mask[v + t] ? 1 : 0;
  });
  return part;
}

void uncrop(const std::vector<std::uint8_t>& part, const Box& box, std::vector<std::uint8_t>& mask,
            const VoxelIndex& size) {
  for_rows(box, size, [&](std::size_t v, std::size_t b, std::size_t len) {
    std::memcpy(mask.data() + v, part.data() + b, len);
  });
}

Neighbourhood::Neighbourhood(const Box& box) {
  for (int n = 0; n < 27; ++n) {
    d[n][0] = n % 3 - 1, d[n][1] = (n / 3) % 3 - 1, d[n][2] = n / 9 - 1;
    offset[n] = d[n][0] + std::ptrdiff_t(box.sy) * d[n][1] + std::ptrdiff_t(box.sz) * d[n][2];
  }
}

}  // namespace meshloom::image::detail
