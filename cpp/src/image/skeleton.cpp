#include "meshloom/image/skeleton.hpp"

#include <string>

#include "meshloom/errors.hpp"
#include "voxel_box.hpp"

namespace meshloom::image {
namespace {

constexpr int kCentre = 13;
constexpr int kFaces[6] = {12, 14, 10, 16, 4, 22};  // -i, +i, -j, +j, -k, +k

// Bit tables of the 3 x 3 x 3 cube: each position's face and 26 neighbours inside the cube, and
// the centre's 6- and 18-neighbourhoods.
struct Cube {
  std::uint32_t face[27], any[27], n6 = 0, n18 = 0, n26 = 0;
  Cube() {
    for (int a = 0; a < 27; ++a) {
      face[a] = any[a] = 0;
      for (int b = 0; b < 27; ++b) {
        if (a == b) continue;
        int manhattan = 0, chebyshev = 0;
        for (int axis = 0, pa = a, pb = b; axis < 3; ++axis, pa /= 3, pb /= 3) {
          const int d = pa % 3 - pb % 3, m = d < 0 ? -d : d;
          manhattan += m;
          chebyshev = m > chebyshev ? m : chebyshev;
        }
        if (chebyshev == 1) any[a] |= 1u << b;
        if (manhattan == 1) face[a] |= 1u << b;
      }
    }
    for (int b = 0; b < 27; ++b) {
      if (b == kCentre) continue;
      int manhattan = 0;
      for (int axis = 0, p = b; axis < 3; ++axis, p /= 3) manhattan += p % 3 == 1 ? 0 : 1;
      n26 |= 1u << b;
      if (manhattan <= 2) n18 |= 1u << b;
      if (manhattan == 1) n6 |= 1u << b;
    }
  }
};

const Cube& cube() {
  static const Cube c;
  return c;
}

// The component of `set` holding bit `seed`, growing through `adjacency`.
std::uint32_t component(std::uint32_t set, int seed, const std::uint32_t* adjacency) {
  std::uint32_t comp = 1u << seed, front = comp;
  while (front) {
    const int b = __builtin_ctz(front);
    front &= front - 1;
    const std::uint32_t grow = adjacency[b] & set & ~comp;
    comp |= grow;
    front |= grow;
  }
  return comp;
}

int popcount(std::uint32_t v) { return __builtin_popcount(v); }

}  // namespace

bool is_simple_point(std::uint32_t neighbourhood) {
  const Cube& c = cube();
  const std::uint32_t object = neighbourhood & c.n18;
  const std::uint32_t faces = object & c.n6;
  if (!faces) return false;  // isolated (or only edge/corner contacts): deleting it removes a component
  // T6 = 1: one face-connected set of 18-neighbours holds every object face neighbour.
  if ((component(object, __builtin_ctz(faces), c.face) & faces) != faces) return false;
  // T26 = 1: the background of the 26-neighbourhood is one 26-connected set.
  const std::uint32_t background = ~neighbourhood & c.n26;
  if (!background) return false;  // interior voxel: deleting it would open a cavity
  return component(background, __builtin_ctz(background), c.any) == background;
}

std::vector<std::uint8_t> skeletonize(const std::vector<std::uint8_t>& mask, const VoxelIndex& size,
                                      const ProgressCallback& callback) {
  for (int a = 0; a < 3; ++a)
    require(size[a] >= 1, "skeletonize: the volume is empty along axis " + std::to_string(a));
  require(mask.size() == size[0] * size[1] * size[2], "skeletonize: the mask has " + std::to_string(mask.size()) +
                                                          " voxels, the volume " +
                                                          std::to_string(size[0] * size[1] * size[2]));
  std::vector<std::uint8_t> out(mask.size(), 0);
  detail::Box box;
  if (!detail::object_box(mask, size, 1, box)) return out;
  std::vector<std::uint8_t> part = detail::crop(mask, size, box);
  const detail::Neighbourhood nb(box);
  const Cube& c = cube();
  auto gather = [&](std::size_t q) {
    std::uint32_t bits = 0;
    for (int n = 0; n < 27; ++n) bits |= std::uint32_t(part[q + nb.offset[n]]) << n;
    return bits;
  };
  auto deletable = [&](std::size_t q) {
    const std::uint32_t bits = gather(q);
    return popcount(bits & c.n26) > 1 && is_simple_point(bits);  // curve ends stay
  };

  // The border: object voxels with a background face neighbour; `queued` marks list members.
  std::vector<std::uint8_t> queued(part.size(), 0);
  std::vector<std::size_t> border, candidates;
  std::size_t voxels = 0;
  for (std::size_t q = 0; q < part.size(); ++q) {
    if (!part[q]) continue;
    ++voxels;
    for (int f : kFaces)
      if (!part[q + nb.offset[f]]) {
        border.push_back(q), queued[q] = 1;
        break;
      }
  }
  Progress progress(callback, "skeleton", voxels);
  std::size_t deleted = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int f : kFaces) {
      candidates.clear();
      for (std::size_t q : border)
        if (part[q] && !part[q + nb.offset[f]] && deletable(q)) candidates.push_back(q);
      for (std::size_t q : candidates) {
        if (!deletable(q)) continue;
        part[q] = 0;
        changed = true;
        progress.update(++deleted);
        for (int g : kFaces) {
          const std::size_t r = q + nb.offset[g];
          if (part[r] && !queued[r]) queued[r] = 1, border.push_back(r);
        }
      }
      std::size_t kept = 0;
      for (std::size_t q : border)
        if (part[q]) border[kept++] = q;
        else queued[q] = 0;
      border.resize(kept);
    }
  }
  progress.finish();
  detail::uncrop(part, box, out, size);
  return out;
}

}  // namespace meshloom::image
