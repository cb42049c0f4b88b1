#include "meshloom/image/loop_removal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

#include "meshloom/errors.hpp"
#include "meshloom/image/region_growing.hpp"
#include "meshloom/image/skeleton.hpp"
#include "meshloom/image/topology.hpp"
#include "voxel_box.hpp"

namespace meshloom::image {
namespace {

using detail::Box;
using Vec = std::array<double, 3>;

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

std::string voxel_text(const VoxelIndex& v) {
  return "(" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) + ")";
}

// The skeleton as a graph (face links between skeleton voxels) with its breadth-first search
// from the ostium: parent, depth and distance along the search tree.
struct SkeletonGraph {
  std::vector<std::size_t> voxel;  // box index of each node
  std::unordered_map<std::size_t, std::uint32_t> node;
  std::vector<std::uint32_t> parent, depth, root;
  std::vector<double> distance;  // mm from the node's root along the search tree
  std::vector<std::pair<std::uint32_t, std::uint32_t>> loops;  // edges the search did not use
};

struct Slab {
  std::vector<std::size_t> voxels;  // the cross-section (empty when capped or holding a seed)
  std::size_t count = 0;            // its voxels (a lower bound when capped)
  bool capped = false, seed = false;
  Vec normal{0, 0, 0};
  double thickness = 0;
};

class Remover {
public:
  Remover(std::vector<std::uint8_t>& part, const Box& box, const Vec& spacing, std::vector<std::size_t> seeds)
      : part_(part), box_(box), spacing_(spacing), nb_(box), mark_(part.size(), 0), seeds_(std::move(seeds)) {}

  Vec position(std::size_t q) const {
    return {double(q % box_.sy) * spacing_[0], double((q / box_.sy) % box_.n[1]) * spacing_[1],
            double(q / box_.sz) * spacing_[2]};
  }

  // The nearest skeleton voxel to `seed` through the object's faces (the seed's own if it is one).
  std::size_t nearest_skeleton(std::size_t seed, const std::vector<std::uint8_t>& skeleton) {
    std::vector<std::size_t> queue{seed};
    mark_[seed] = 1;
    std::size_t found = std::numeric_limits<std::size_t>::max();
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::size_t q = queue[head];
      if (skeleton[q]) {
        found = q;
        break;
      }
      for (int f : {4, 10, 12, 14, 16, 22}) {
        const std::size_t r = q + nb_.offset[f];
        if (part_[r] && !mark_[r]) mark_[r] = 1, queue.push_back(r);
      }
    }
    for (std::size_t q : queue) mark_[q] = 0;
    return found;
  }

  SkeletonGraph search(const std::vector<std::uint8_t>& skeleton, const std::vector<std::size_t>& seeds) {
    SkeletonGraph g;
    for (std::size_t q = 0; q < skeleton.size(); ++q)
      if (skeleton[q]) g.node.emplace(q, std::uint32_t(g.voxel.size())), g.voxel.push_back(q);
    const std::size_t n = g.voxel.size();
    g.parent.assign(n, kNone), g.depth.assign(n, 0), g.root.assign(n, kNone), g.distance.assign(n, 0);
    std::vector<std::uint32_t> order;
    for (std::size_t s : seeds) {
      const std::size_t q = nearest_skeleton(s, skeleton);
      if (q == std::numeric_limits<std::size_t>::max()) continue;
      const std::uint32_t u = g.node.at(q);
      if (g.root[u] == kNone) g.root[u] = u, order.push_back(u);
    }
    const int faces[6] = {12, 14, 10, 16, 4, 22};
    auto neighbours = [&](std::uint32_t u, auto&& f) {
      for (int face : faces) {
        auto it = g.node.find(g.voxel[u] + nb_.offset[face]);
        if (it != g.node.end()) f(it->second, face);
      }
    };
    for (std::size_t head = 0; head < order.size(); ++head) {
      const std::uint32_t u = order[head];
      neighbours(u, [&](std::uint32_t v, int face) {
        if (g.root[v] != kNone) return;
        g.root[v] = g.root[u], g.parent[v] = u, g.depth[v] = g.depth[u] + 1;
        g.distance[v] = g.distance[u] + spacing_[face == 12 || face == 14 ? 0 : face == 10 || face == 16 ? 1 : 2];
        order.push_back(v);
      });
    }
    // Edges off the search tree, each once (from its later end). The first edge between two
    // seeds' trees joins them, it closes no loop.
    std::vector<std::uint32_t> rank(n, kNone), joined(n);
    for (std::size_t t = 0; t < order.size(); ++t) rank[order[t]] = std::uint32_t(t);
    std::iota(joined.begin(), joined.end(), 0u);
    auto find = [&](std::uint32_t x) {
      while (joined[x] != x) x = joined[x] = joined[joined[x]];
      return x;
    };
    for (std::uint32_t u : order)
      neighbours(u, [&](std::uint32_t v, int) {
        if (rank[v] == kNone || rank[v] > rank[u] || g.parent[u] == v || g.parent[v] == u) return;
        const std::uint32_t a = find(g.root[u]), b = find(g.root[v]);
        if (a != b) joined[a] = b;
        else g.loops.emplace_back(u, v);
      });
    return g;
  }

  // The loop of off-tree edge (u, v): u up to the meeting node, then down to v.
  std::vector<std::uint32_t> cycle(const SkeletonGraph& g, std::uint32_t u, std::uint32_t v) const {
    std::vector<std::uint32_t> up, down;
    while (g.depth[u] > g.depth[v]) up.push_back(u), u = g.parent[u];
    while (g.depth[v] > g.depth[u]) down.push_back(v), v = g.parent[v];
    while (u != v) up.push_back(u), down.push_back(v), u = g.parent[u], v = g.parent[v];
    up.push_back(u);
    up.insert(up.end(), down.rbegin(), down.rend());
    return up;
  }

  // The cross-section through box voxel s perpendicular to `normal` (unit, mm): the object voxels
  // face-connected to s within the slab |(x - x_s) . normal| <= thickness / 2, thickness = the
  // voxel's extent along the normal (sum |n_a| spacing_a). A step between 26-neighbours moves at
  // most that far along the normal, so no object path crosses the slab without entering it. Face
  // connectivity, the object's own, keeps a vessel that only grazes this one by an edge or corner
  // out of its section. With `rim`, the slab's object voxels touching the section by an edge or
  // corner join it (for the cut itself: no path can slip past its border). Gives up (an empty
  // list) past `cap` voxels or when the section holds a seed: the ostium is never cut off.
  Slab cross_section(std::size_t s, const Vec& normal, std::size_t cap, bool rim = false) {
    Slab slab;
    slab.normal = normal;
    for (int a = 0; a < 3; ++a) slab.thickness += std::abs(normal[a]) * spacing_[a];
    const double half = 0.5 * slab.thickness * (1 + 1e-9);
    const Vec origin = position(s);
    auto in_slab = [&](std::size_t q) {
      const Vec p = position(q);
      double d = 0;
      for (int a = 0; a < 3; ++a) d += (p[a] - origin[a]) * normal[a];
      return std::abs(d) <= half;
    };
    auto& list = slab.voxels;
    list.push_back(s);
    mark_[s] = 1;
    for (std::size_t head = 0; head < list.size() && list.size() <= cap; ++head)
      for (int f : {4, 10, 12, 14, 16, 22}) {
        const std::size_t r = list[head] + nb_.offset[f];
        if (part_[r] && !mark_[r] && in_slab(r)) mark_[r] = 1, list.push_back(r);
      }
    if (rim)
      for (std::size_t head = 0, end = list.size(); head < end; ++head)
        for (int n = 0; n < 27; ++n) {
          const std::size_t r = list[head] + nb_.offset[n];
          if (part_[r] && !mark_[r] && in_slab(r)) mark_[r] = 1, list.push_back(r);
        }
    slab.seed = std::any_of(seeds_.begin(), seeds_.end(), [&](std::size_t q) { return mark_[q] != 0; });
    for (std::size_t q : list) mark_[q] = 0;
    slab.count = list.size();
    slab.capped = list.size() > cap;
    if (slab.capped || slab.seed) list.clear();
    return slab;
  }

  // The test cuts along a loop and the chosen one (see loop_removal.hpp).
  LoopCut choose_cut(const SkeletonGraph& g, const std::vector<std::uint32_t>& loop, Slab& chosen,
                     Progress& progress, std::size_t& done) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const std::size_t n = loop.size();
    const std::size_t widest = std::max<std::size_t>(1, std::min<std::size_t>(4, n / 4));
    // Per test cut: the cross-section's area in voxel volumes per mm of slab (count / thickness),
    // a lower bound where the count was capped; `usable`: exact and free of seeds.
    std::vector<double> area(n, inf), thickness(n, 1);
    std::vector<char> usable(n, 0), straight(n, 0);
    std::vector<Vec> normal(n);
    std::size_t best = std::numeric_limits<std::size_t>::max();  // fewest voxels so far
    for (std::size_t t = 0; t < n; ++t) {
      // The skeleton direction from the voxels w steps behind and ahead, for w = 1 .. 4: where the
      // skeleton turns sharply (a contact between two crossing vessels is short) the directions
      // differ, and the test cut keeps the smallest of their cross-sections.
      Vec first{0, 0, 0};
      for (std::size_t w = 1; w <= widest; ++w) {
        const Vec a = position(g.voxel[loop[(t + n - w) % n]]), b = position(g.voxel[loop[(t + w) % n]]);
        Vec d{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (len == 0) continue;  // cannot happen on a simple cycle longer than 2 w; skip if it does
        for (auto& c : d) c /= len;
        if (w == 1) first = d;
        // Straight where the nearest and the widest window agree within 35 degrees; at a corner
        // (where a contact's skeleton meets a vessel's) the section is ill-defined.
        if (w == widest) straight[t] = first[0] * d[0] + first[1] * d[1] + first[2] * d[2] >= std::cos(35.0 * M_PI / 180);
        if (w > 1 && d == normal[t]) continue;
        // Slab thickness varies at most 3x with the direction (between the smallest spacing and
        // the sum of all three): past 16x the fewest voxels so far a count cannot matter.
        const std::size_t cap =
            best == std::numeric_limits<std::size_t>::max() ? part_.size() : std::max<std::size_t>(256, 16 * best);
        const Slab slab = cross_section(g.voxel[loop[t]], d, cap);
        const double a_t = double(slab.count) / slab.thickness;
        const bool ok = !slab.capped && !slab.seed;
        if (ok) best = std::min(best, slab.count);
        if ((ok && (!usable[t] || a_t < area[t])) || (!usable[t] && a_t < area[t]))
          area[t] = a_t, normal[t] = d, thickness[t] = slab.thickness, usable[t] = ok;
      }
      progress.update(++done);
    }
    // The score: the area times the square of the neck ratio, how much narrower the section is
    // than the loop on both sides (the smaller of the widest sections within `reach` steps behind
    // and ahead). A uniform tube scores its area; a neck between wider parts, like the contact of
    // two vessels that pass close, scores far less: its patch can be larger than a vessel's own
    // section, but the sections one or two voxels on either side of it are several times larger.
    const std::size_t reach = std::max<std::size_t>(1, std::min<std::size_t>(2, n / 4));
    std::vector<double> score(n, inf), neck(n, 1);
    double lowest = inf, lowest_thickness = 1;
    // Corners compete only when the loop has no straight, usable test cut at all.
    bool any_straight = false;
    for (std::size_t t = 0; t < n; ++t) any_straight = any_straight || (usable[t] && straight[t]);
    for (std::size_t t = 0; t < n; ++t) {
      if (!usable[t] || (any_straight && !straight[t])) continue;
      double behind = 0, ahead = 0;
      for (std::size_t s = 1; s <= reach; ++s) {
        const double p = area[(t + n - s) % n], q = area[(t + s) % n];
        if (std::isfinite(p)) behind = std::max(behind, p);
        if (std::isfinite(q)) ahead = std::max(ahead, q);
      }
      neck[t] = area[t] / std::max(area[t], std::min(behind, ahead));
      score[t] = area[t] * neck[t] * neck[t];
      if (score[t] < lowest) lowest = score[t], lowest_thickness = thickness[t];
    }
    if (!std::isfinite(lowest))
      throw MeshingError("loop removal: no cross-section could be taken along a loop of " + std::to_string(n) +
                         " skeleton voxels (each holds a seed)");
    // Equal within 20 % or two voxels: then the farthest from the ostium.
    const double limit = std::max(1.2 * lowest, lowest + 2 / lowest_thickness);
    std::size_t pick = n;
    for (std::size_t t = 0; t < n; ++t)
      if (score[t] <= limit && (pick == n || g.distance[loop[t]] > g.distance[loop[pick]])) pick = t;
    chosen = cross_section(g.voxel[loop[pick]], normal[pick], part_.size(), true);
    if (chosen.voxels.empty()) chosen = cross_section(g.voxel[loop[pick]], normal[pick], part_.size());  // a seed on the rim
    LoopCut cut;
    cut.skeleton_voxels = n;
    for (std::size_t t = 0; t < n; ++t) {
      const Vec a = position(g.voxel[loop[t]]), b = position(g.voxel[loop[(t + 1) % n]]);
      cut.length_mm += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
    }
    cut.cut_voxel = box_.volume_voxel(g.voxel[loop[pick]]);
    cut.cut_normal = normal[pick];
    cut.cut_voxels = chosen.voxels.size();
    cut.cut_area_mm2 = area[pick] * spacing_[0] * spacing_[1] * spacing_[2];
    cut.neck_ratio = neck[pick];
    cut.ostium_distance_mm = g.distance[loop[pick]];
    return cut;
  }

  double distance_to(const SkeletonGraph& g, const std::vector<std::uint32_t>& loop, const Vec& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::uint32_t u : loop) {
      const Vec q = position(g.voxel[u]);
      best = std::min(best, (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]));
    }
    return best;
  }

private:
  std::vector<std::uint8_t>& part_;
  const Box& box_;
  Vec spacing_;
  detail::Neighbourhood nb_;
  std::vector<std::uint8_t> mark_;
  std::vector<std::size_t> seeds_;
};

// Post-check, seed components and cavities: the clean-up after cuts (and before the first round).
void clean_up(std::vector<std::uint8_t>& part, const Box& box, const std::vector<VoxelIndex>& seeds,
              LoopRemovalResult& result, bool after_cut) {
  if (after_cut) result.contacts_removed += remove_diagonal_contacts(part, box.n, seeds);
  result.detached_voxels += keep_seed_components(part, box.n, seeds);
  result.cavities_filled += fill_cavities(part, box.n);
}

}  // namespace

LoopRemovalResult remove_loops(const std::vector<std::uint8_t>& mask, const VoxelGeometry& geometry,
                               const std::vector<VoxelIndex>& seeds, const LoopRemovalOptions& options,
                               const ProgressCallback& callback) {
  const VoxelIndex& size = geometry.size;
  for (int a = 0; a < 3; ++a) {
    require(size[a] >= 1, "remove_loops: the volume is empty along axis " + std::to_string(a));
    require(std::isfinite(geometry.spacing[a]) && geometry.spacing[a] > 0,
            "remove_loops: spacing must be positive and finite along axis " + std::to_string(a));
  }
  require(mask.size() == size[0] * size[1] * size[2], "remove_loops: the mask has " + std::to_string(mask.size()) +
                                                          " voxels, the volume " +
                                                          std::to_string(size[0] * size[1] * size[2]));
  std::size_t voxels = 0;
  for (std::size_t q = 0; q < mask.size(); ++q) {
    if (mask[q] > 1)
      throw InputError("remove_loops: the mask must hold 0 and 1 only, voxel " +
                       voxel_text({q % size[0], (q / size[0]) % size[1], q / (size[0] * size[1])}) + " is " +
                       std::to_string(int(mask[q])));
    voxels += mask[q];
  }
  require(voxels > 0, "remove_loops: the mask is empty (no object voxel)");
  require(!seeds.empty(), "remove_loops: at least one seed (the ostium) is needed");
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    for (int a = 0; a < 3; ++a)
      require(seeds[s][a] < size[a], "remove_loops: seed " + std::to_string(s) + " at voxel " + voxel_text(seeds[s]) +
                                         " is outside the volume");
    require(mask[seeds[s][0] + size[0] * (seeds[s][1] + size[1] * seeds[s][2])] == 1,
            "remove_loops: seed " + std::to_string(s) + " at voxel " + voxel_text(seeds[s]) +
                " is outside the mask (a background voxel)");
  }
  for (std::size_t s = 0; s < options.keep_rings.size(); ++s)
    for (int a = 0; a < 3; ++a)
      require(options.keep_rings[s][a] < size[a], "remove_loops: ring to keep " + std::to_string(s) + " at voxel " +
                                                      voxel_text(options.keep_rings[s]) + " is outside the volume");

  LoopRemovalResult result;
  result.before = mask_topology(mask, size);
  Box box;
  detail::object_box(mask, size, 1, box);
  std::vector<std::uint8_t> part = detail::crop(mask, size, box);
  std::vector<VoxelIndex> box_seeds;  // the seeds in the box's indices
  std::vector<std::size_t> seed_voxels;
  for (const auto& s : seeds) {
    const std::size_t q = box.of(s);
    seed_voxels.push_back(q);
    box_seeds.push_back({q % box.sy, (q / box.sy) % box.n[1], q / box.sz});
  }
  clean_up(part, box, box_seeds, result, false);
  Remover remover(part, box, geometry.spacing, seed_voxels);
  std::vector<Vec> keep_points;
  for (const auto& v : options.keep_rings)
    keep_points.push_back({(double(v[0]) - double(box.lo[0])) * geometry.spacing[0],
                           (double(v[1]) - double(box.lo[1])) * geometry.spacing[1],
                           (double(v[2]) - double(box.lo[2])) * geometry.spacing[2]});

  std::size_t kept = 0;
  MaskTopology now = mask_topology(part, box.n);
  for (std::size_t round = 0; round < options.max_rounds; ++round) {
    if (now.loops == 0 && !(options.skeleton && round == 0)) break;
    const std::vector<std::uint8_t> skeleton = skeletonize(part, box.n, callback);
    ++result.rounds;
    if (options.skeleton && round == 0) {
      result.skeleton.assign(mask.size(), 0);
      detail::uncrop(skeleton, box, result.skeleton, size);
    }
    if (now.loops == 0) break;
    const SkeletonGraph g = remover.search(skeleton, seed_voxels);
    std::vector<std::vector<std::uint32_t>> loops;
    for (const auto& [u, v] : g.loops) {
      auto c = remover.cycle(g, u, v);
      if (c.size() > 4) loops.push_back(std::move(c));  // a unit square of skeleton voxels is no loop
    }
    std::vector<char> keep(loops.size(), options.keep_all_rings);
    for (const auto& p : keep_points) {
      std::size_t nearest = loops.size();
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t l = 0; l < loops.size(); ++l) {
        const double d = remover.distance_to(g, loops[l], p);
        if (d < best) best = d, nearest = l;
      }
      if (nearest < loops.size()) keep[nearest] = 1;
    }
    kept = std::size_t(std::count(keep.begin(), keep.end(), 1));
    std::size_t work = 0, done = 0;
    for (const auto& l : loops) work += l.size();
    Progress progress(callback, "loop cuts", work);
    // Loops sharing skeleton voxels with one cut this round wait for the next round's skeleton:
    // cuts on disjoint cycles can never disconnect the tree.
    std::vector<char> used(g.voxel.size(), 0);
    std::size_t cuts = 0;
    for (std::size_t l = 0; l < loops.size(); ++l) {
      const auto& loop = loops[l];
      if (!keep[l] && std::any_of(loop.begin(), loop.end(), [&](std::uint32_t u) { return used[u]; })) continue;
      Slab slab;
      LoopCut cut = remover.choose_cut(g, loop, slab, progress, done);
      cut.index = result.loops.size();
      cut.round = round;
      cut.kept = keep[l];
      if (!keep[l]) {
        for (std::size_t q : slab.voxels) part[q] = 0;
        for (std::uint32_t u : loop) used[u] = 1;
        ++cuts;
      }
      // A kept ring is reported once, when first found.
      if (!keep[l] || round == 0) result.loops.push_back(cut);
    }
    progress.finish();
    if (cuts == 0) break;
    clean_up(part, box, box_seeds, result, true);
    now = mask_topology(part, box.n);
    if (now.loops <= kept) break;
  }
  now = mask_topology(part, box.n);
  if (now.loops > kept)
    throw MeshingError("remove_loops: " + std::to_string(now.loops - kept) + " loop(s) left after " +
                       std::to_string(result.rounds) + " round(s) of skeletonize-and-cut (the mask counts " +
                       std::to_string(now.loops) + ", " + std::to_string(kept) + " kept)");
  result.mask.assign(mask.size(), 0);
  detail::uncrop(part, box, result.mask, size);
  result.after = now;
  return result;
}

}  // namespace meshloom::image
