#include "centerline/blockwise_contour.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "internal/parallel.hpp"
#include "meshloom/image/marching_tetrahedra.hpp"

namespace meshloom::centerline::detail {
namespace {

// A surface vertex on a block's face plane, named by the lattice edge it lies on: the edge's lower
// corner and the axes it runs along (Marching Tetrahedra's edges all run from a corner toward
// higher indices, along one, two or three axes).
struct EdgeKey {
  LatticeIndex corner{0, 0, 0};
  int axes = 0;
  bool operator==(const EdgeKey& o) const { return corner == o.corner && axes == o.axes; }
};

struct EdgeKeyHash {
  std::size_t operator()(const EdgeKey& k) const {
    std::size_t h = std::size_t(k.axes);
    for (auto c : k.corner) h = h * 0x9E3779B97F4A7C15ull + std::size_t(c) + (h >> 29);
    return h;
  }
};

struct BlockPart {
  std::vector<std::array<double, 3>> points;  // lattice coordinates
  std::vector<std::array<std::int64_t, 3>> triangles;
  std::vector<std::pair<std::size_t, EdgeKey>> on_faces;  // vertices on the block's face planes
};

}  // namespace

BlockwiseSurface contour_blockwise(const Lattice& lattice, const std::vector<LatticeBox>& item_boxes, float outside,
                                   const FillBlock& fill, std::int64_t block_cells, const ProgressCallback& callback) {
  const std::int64_t B = block_cells;
  LatticeIndex blocks;
  for (int a = 0; a < 3; ++a) blocks[a] = std::max<std::int64_t>(1, (lattice.size[a] - 2 + B) / B);
  // (block, item) for every block an item's box touches; a lattice point on a face plane belongs to
  // the blocks on both sides.
  std::vector<std::pair<std::int64_t, std::size_t>> touches;
  for (std::size_t item = 0; item < item_boxes.size(); ++item) {
    const auto& box = item_boxes[item];
    LatticeIndex first, last;
    for (int a = 0; a < 3; ++a) {
      first[a] = box.lo[a] > 0 ? (box.lo[a] - 1) / B : 0;
      last[a] = std::min(box.hi[a] / B, blocks[a] - 1);
    }
    for (std::int64_t z = first[2]; z <= last[2]; ++z)
      for (std::int64_t y = first[1]; y <= last[1]; ++y)
        for (std::int64_t x = first[0]; x <= last[0]; ++x)
          touches.emplace_back(x + blocks[0] * (y + blocks[1] * z), item);
  }
  std::sort(touches.begin(), touches.end());
  std::vector<std::pair<std::size_t, std::size_t>> active;  // runs of `touches`, one per block
  for (std::size_t t = 0; t < touches.size();) {
    std::size_t end = t;
    while (end < touches.size() && touches[end].first == touches[t].first) ++end;
    active.emplace_back(t, end);
    t = end;
  }

  std::vector<BlockPart> parts(active.size());
  Progress progress(callback, "reconstruction", active.size());
  internal::parallel_for(active.size(), [&](std::size_t n) {
    const std::int64_t linear = touches[active[n].first].first;
    const LatticeIndex at{linear % blocks[0], (linear / blocks[0]) % blocks[1], linear / (blocks[0] * blocks[1])};
    LatticeBox box;
    image::VoxelGeometry g;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = at[a] * B;
      box.hi[a] = std::min(box.lo[a] + B, lattice.size[a] - 1);
      g.size[a] = std::size_t(box.hi[a] - box.lo[a] + 1);
      g.origin[a] = double(box.lo[a]);  // lattice coordinates: integral on the lattice, exactly
    }
    std::vector<std::size_t> items;
    for (std::size_t t = active[n].first; t < active[n].second; ++t) items.push_back(touches[t].second);
    std::vector<float> values(g.size[0] * g.size[1] * g.size[2], outside);
    fill(box, items, values.data());
    const auto [lowest, highest] = std::minmax_element(values.begin(), values.end());
    if (*lowest >= 0 || *highest < 0) return;  // wholly inside or outside: no surface here
    const TriangleSurface s = image::marching_tetrahedra(values.data(), g, 0.0);
    values = {};

    auto in_block = [&](const std::array<double, 3>& p) {
      for (int a = 0; a < 3; ++a)
        if (p[a] < double(box.lo[a]) || p[a] > double(box.hi[a])) return false;
      return true;
    };
    BlockPart& part = parts[n];
    std::vector<std::int64_t> renumber(s.points.size(), -1);
    for (const auto& t : s.triangles) {
      if (!in_block(s.points[std::size_t(t[0])]) || !in_block(s.points[std::size_t(t[1])]) ||
          !in_block(s.points[std::size_t(t[2])]))
        continue;  // a cube beyond the block: Marching Tetrahedra's closure, or the neighbour's
      std::array<std::int64_t, 3> kept;
      for (int c = 0; c < 3; ++c) {
        std::int64_t& id = renumber[std::size_t(t[c])];
        if (id < 0) {
          id = std::int64_t(part.points.size());
          const auto& p = s.points[std::size_t(t[c])];
          part.points.push_back(p);
          bool on_face = false;
          EdgeKey key;
          for (int a = 0; a < 3; ++a) {
            on_face |= p[a] == double(box.lo[a]) || p[a] == double(box.hi[a]);
            key.corner[a] = std::int64_t(std::floor(p[a]));
            if (p[a] != std::floor(p[a])) key.axes |= 1 << a;
          }
          if (on_face) part.on_faces.emplace_back(std::size_t(id), key);
        }
        kept[c] = id;
      }
      part.triangles.push_back(kept);
    }
  }, progress);

  // Stitch in block order: the vertices on face planes once, by their lattice edge.
  BlockwiseSurface out;
  std::size_t points = 0, triangles = 0;
  for (const auto& part : parts) points += part.points.size(), triangles += part.triangles.size();
  out.surface.points.reserve(points);  // (an upper bound: the face vertices count twice)
  out.surface.triangles.reserve(triangles);
  std::unordered_map<EdgeKey, std::int64_t, EdgeKeyHash> shared;
  for (auto& part : parts) {
    if (part.triangles.empty()) continue;
    ++out.blocks;
    std::vector<std::int64_t> global(part.points.size(), -1);
    for (const auto& [local, key] : part.on_faces) {
      auto [it, added] = shared.emplace(key, std::int64_t(out.surface.points.size()));
      if (added) out.surface.points.push_back(part.points[local]);
      global[local] = it->second;
    }
    for (std::size_t v = 0; v < part.points.size(); ++v)
      if (global[v] < 0) {
        global[v] = std::int64_t(out.surface.points.size());
        out.surface.points.push_back(part.points[v]);
      }
    for (const auto& t : part.triangles)
      out.surface.triangles.push_back(
          {global[std::size_t(t[0])], global[std::size_t(t[1])], global[std::size_t(t[2])]});
    part = {};
  }
  for (auto& p : out.surface.points)
    for (int a = 0; a < 3; ++a) p[a] = lattice.origin[a] + lattice.spacing * p[a];
  return out;
}

}  // namespace meshloom::centerline::detail
