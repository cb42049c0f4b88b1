#include "meshloom/image/topology.hpp"

#include <algorithm>
#include <string>

#include "meshloom/errors.hpp"
#include "voxel_box.hpp"

namespace meshloom::image {
namespace {

using detail::Box;

void check_mask(const std::vector<std::uint8_t>& mask, const VoxelIndex& size, const char* name) {
  for (int a = 0; a < 3; ++a)
    require(size[a] >= 1, std::string(name) + ": the volume is empty along axis " + std::to_string(a));
  require(mask.size() == size[0] * size[1] * size[2],
          std::string(name) + ": the mask has " + std::to_string(mask.size()) + " voxels, the volume " +
              std::to_string(size[0] * size[1] * size[2]));
}

// Face-connected components of the object in a box of 0/1 voxels (`part` is restored afterwards).
std::size_t count_components(std::vector<std::uint8_t>& part, const Box& box) {
  const std::size_t step[3] = {1, box.sy, box.sz};
  std::vector<std::size_t> stack;
  std::size_t components = 0;
  for (std::size_t q = 0; q < part.size(); ++q) {
    if (part[q] != 1) continue;
    ++components;
    part[q] = 2;
    stack.push_back(q);
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      for (int a = 0; a < 3; ++a)
        for (std::size_t r : {p - step[a], p + step[a]})  // the margin keeps r inside the box
          if (part[r] == 1) part[r] = 2, stack.push_back(r);
    }
  }
  for (auto& v : part) v = v ? 1 : 0;
  return components;
}

// Background voxels of the box enclosed by the object: 1 in the returned array. The outside is
// flooded through faces row by row from the margin (cheap: whole rows at a time), then background
// voxels only corner- or edge-connected to the outside join it by a 26-connected pass over the few
// voxels the face flood missed.
std::vector<std::uint8_t> enclosed(const std::vector<std::uint8_t>& part, const Box& box, std::size_t& pockets) {
  constexpr std::uint8_t kOutside = 1, kPocket = 2;
  std::vector<std::uint8_t> state(part.size(), 0);
  const std::size_t nx = box.n[0];
  std::vector<std::size_t> stack{0};  // voxel 0 is margin, and the margin shell is face-connected
  auto push_runs = [&](std::size_t row, std::size_t a, std::size_t b) {  // unvisited runs of row [a, b]
    for (std::size_t i = a; i <= b; ++i) {
      const std::size_t q = row + i;
      if (part[q] || state[q]) continue;
      stack.push_back(q);
      while (i + 1 <= b && !part[row + i + 1] && !state[row + i + 1]) ++i;
    }
  };
  while (!stack.empty()) {
    const std::size_t q = stack.back();
    stack.pop_back();
    if (state[q] || part[q]) continue;
    const std::size_t row = q - q % nx, j = (q / box.sy) % box.n[1], k = q / box.sz;
    std::size_t a = q % nx, b = a;
    while (a > 0 && !part[row + a - 1] && !state[row + a - 1]) --a;
    while (b + 1 < nx && !part[row + b + 1] && !state[row + b + 1]) ++b;
    for (std::size_t i = a; i <= b; ++i) state[row + i] = kOutside;
    if (j > 0) push_runs(row - box.sy, a, b);
    if (j + 1 < box.n[1]) push_runs(row + box.sy, a, b);
    if (k > 0) push_runs(row - box.sz, a, b);
    if (k + 1 < box.n[2]) push_runs(row + box.sz, a, b);
  }
  // The voxels the face flood missed; those touching the outside by an edge or corner are outside.
  const detail::Neighbourhood nb(box);
  std::vector<std::size_t> missed;
  for (std::size_t q = 0; q < part.size(); ++q)
    if (!part[q] && !state[q]) missed.push_back(q), state[q] = kPocket;
  std::vector<std::size_t> front;
  for (std::size_t q : missed)
    for (int n = 0; n < 27; ++n)
      if (state[q + nb.offset[n]] == kOutside) {  // missed voxels are never on the margin
        state[q] = kOutside, front.push_back(q);
        break;
      }
  while (!front.empty()) {
    const std::size_t q = front.back();
    front.pop_back();
    for (int n = 0; n < 27; ++n) {
      const std::size_t r = q + nb.offset[n];
      if (state[r] == kPocket) state[r] = kOutside, front.push_back(r);
    }
  }
  // What is left are the cavities; count them as 26-connected pockets.
  std::vector<std::uint8_t> out(part.size(), 0);
  pockets = 0;
  for (std::size_t q : missed) {
    if (state[q] != kPocket) continue;
    ++pockets;
    state[q] = 0, out[q] = 1, front.push_back(q);
    while (!front.empty()) {
      const std::size_t p = front.back();
      front.pop_back();
      for (int n = 0; n < 27; ++n) {
        const std::size_t r = p + nb.offset[n];
        if (state[r] == kPocket) state[r] = 0, out[r] = 1, front.push_back(r);
      }
    }
  }
  return out;
}

}  // namespace

MaskTopology mask_topology(const std::vector<std::uint8_t>& mask, const VoxelIndex& size) {
  check_mask(mask, size, "mask_topology");
  MaskTopology t;
  Box box;
  if (!detail::object_box(mask, size, 1, box)) return t;
  std::vector<std::uint8_t> part = detail::crop(mask, size, box);
  const std::size_t sx = 1, sy = box.sy, sz = box.sz;
  long long v = 0, e = 0, s = 0, c = 0;
  for (std::size_t q = 0; q < part.size(); ++q) {
    if (!part[q]) continue;
    // The margin: q + steps stay inside the box for every object voxel.
    const bool x = part[q + sx], y = part[q + sy], z = part[q + sz];
    const bool xy = part[q + sx + sy], xz = part[q + sx + sz], yz = part[q + sy + sz], xyz = part[q + sx + sy + sz];
    ++v;
    e += x + y + z;
    s += (x && y && xy) + (x && z && xz) + (y && z && yz);
    c += x && y && z && xy && xz && yz && xyz;
  }
  t.voxels = std::size_t(v);
  t.euler = v - e + s - c;
  t.components = count_components(part, box);
  enclosed(part, box, t.cavities);
  t.loops = std::size_t(std::max<long long>(0, (long long)(t.components + t.cavities) - t.euler));
  return t;
}

std::size_t fill_cavities(std::vector<std::uint8_t>& mask, const VoxelIndex& size) {
  check_mask(mask, size, "fill_cavities");
  Box box;
  if (!detail::object_box(mask, size, 1, box)) return 0;
  std::vector<std::uint8_t> part = detail::crop(mask, size, box);
  std::size_t pockets = 0, filled = 0;
  const std::vector<std::uint8_t> inside = enclosed(part, box, pockets);
  if (pockets == 0) return 0;
  for (std::size_t q = 0; q < part.size(); ++q)
    if (inside[q]) part[q] = 1, ++filled;
  detail::uncrop(part, box, mask, size);
  return filled;
}

std::size_t keep_seed_components(std::vector<std::uint8_t>& mask, const VoxelIndex& size,
                                 const std::vector<VoxelIndex>& seeds) {
  check_mask(mask, size, "keep_seed_components");
  for (std::size_t s = 0; s < seeds.size(); ++s)
    for (int a = 0; a < 3; ++a)
      require(seeds[s][a] < size[a], "keep_seed_components: seed " + std::to_string(s) + " is outside the volume");
  const std::size_t sy = size[0], sz = size[0] * size[1];
  for (auto& v : mask) v = v ? 1 : 0;
  // Bit 2 marks reached voxels; the walk checks bounds since the mask is not padded.
  std::vector<std::size_t> stack;
  for (const auto& v : seeds) {
    const std::size_t q = v[0] + sy * v[1] + sz * v[2];
    if (mask[q] && !(mask[q] & 2)) mask[q] |= 2, stack.push_back(q);
  }
  while (!stack.empty()) {
    const std::size_t q = stack.back();
    stack.pop_back();
    const std::size_t i = q % sy, j = (q / sy) % size[1], k = q / sz;
    auto visit = [&](std::size_t r) {
      if (mask[r] && !(mask[r] & 2)) mask[r] |= 2, stack.push_back(r);
    };
    if (i > 0) visit(q - 1);
    if (i + 1 < size[0]) visit(q + 1);
    if (j > 0) visit(q - sy);
    if (j + 1 < size[1]) visit(q + sy);
    if (k > 0) visit(q - sz);
    if (k + 1 < size[2]) visit(q + sz);
  }
  std::size_t cleared = 0;
  for (auto& v : mask) {
    if (v && !(v & 2)) ++cleared;
    v = (v & 2) ? 1 : 0;
  }
  return cleared;
}

}  // namespace meshloom::image
