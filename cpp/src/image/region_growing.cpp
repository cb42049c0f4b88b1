#include "meshloom/image/region_growing.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "image/lattice.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::image {
namespace {

// Mask bits while working: the object, a voxel the post-check may not remove (seeds and the voxels
// it filled), and "reached from a seed" for the final pass.
constexpr std::uint8_t kObject = 1, kKeep = 2, kReached = 4;

bool fits_32_bits(const VoxelIndex& n) { return n[0] * n[1] * n[2] < (std::size_t(1) << 32); }

std::string voxel_text(const VoxelIndex& v) {
  return "(" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) + ")";
}

std::string size_text(const VoxelIndex& n) {
  return std::to_string(n[0]) + " x " + std::to_string(n[1]) + " x " + std::to_string(n[2]) + " voxels";
}

// Face neighbours of q inside the object.
template <class Index>
int face_degree(const std::vector<std::uint8_t>& m, const Lattice<Index>& L, Index q) {
  int n = 0;
  L.for_face_neighbours(q, [&](Index p) { n += m[p] & kObject; });
  return n;
}

// The post-check: scans the mask in memory order (skipping empty stretches 8 bytes at a time, so a
// sparse vessel tree costs little more than reading the mask once) until a pass changes nothing.
// Every split link has a lower end, so looking in the positive directions suffices.
template <class Index>
std::size_t resolve_contacts(std::vector<std::uint8_t>& m, const Lattice<Index>& L) {
  const Index axis[3] = {1, L.sy, L.sz};
  auto in = [&](Index q) { return (m[q] & kObject) != 0; };
  std::size_t changed_total = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (Index k = 0; k < L.nz; ++k)
      for (Index j = 0; j < L.ny; ++j) {
        const Index row = j * L.sy + k * L.sz;
        for (Index i = 0; i < L.nx; ++i) {
          if (i + 8 <= L.nx) {
            std::uint64_t word;
            std::memcpy(&word, m.data() + row + i, 8);
            if (word == 0) {
              i += 7;
              continue;
            }
          }
          const Index a = row + i;
          if (!in(a)) continue;
          const bool up[3] = {i + 1 < L.nx, j + 1 < L.ny, k + 1 < L.nz};
          // Face diagonals (axes u, v) and then the main diagonal (d = 3).
          for (int d = 0; d < 4 && in(a); ++d) {
            Index fill[2];
            int nfill = 0;
            Index b;
            if (d < 3) {
              const int u = d == 2 ? 1 : 0, v = d == 0 ? 1 : 2;
              if (!up[u] || !up[v]) continue;
              b = a + axis[u] + axis[v];
              if (!in(b) || in(a + axis[u]) || in(a + axis[v])) continue;
              fill[nfill++] = a + axis[u];
            } else {
              if (!up[0] || !up[1] || !up[2]) continue;
              b = a + axis[0] + axis[1] + axis[2];
              if (!in(b)) continue;
              // The six tetrahedra around the diagonal are the face paths a -> a + e_u -> a + e_u + e_v -> b.
              bool backed = false;
              for (int u = 0; u < 3 && !backed; ++u)
                for (int v = 0; v < 3 && !backed; ++v)
                  if (u != v) backed = in(a + axis[u]) && in(a + axis[u] + axis[v]);
              if (backed) continue;
              fill[nfill++] = a + axis[0];
              fill[nfill++] = a + axis[0] + axis[1];
            }
            changed = true;
            const bool keep_a = m[a] & kKeep, keep_b = m[b] & kKeep;
            if (keep_a && keep_b) {
              for (int f = 0; f < nfill; ++f) {
                changed_total += !in(fill[f]);
                m[fill[f]] = kObject | kKeep;
              }
            } else {
              // Remove the thinner side: usually a voxel that grazes the object from outside.
              const bool drop_a = keep_b || (!keep_a && face_degree(m, L, a) < face_degree(m, L, b));
              m[drop_a ? a : b] = 0;
              ++changed_total;
            }
          }
        }
      }
  }
  return changed_total;
}

void check_size(const VoxelIndex& n, const char* what) {
  for (int a = 0; a < 3; ++a)
    require(n[a] >= 1, std::string(what) + ": the volume is empty (" + size_text(n) + ")");
}

template <class Index, class T>
std::vector<std::uint8_t> grow(const T* values, const VoxelGeometry& g, const std::vector<VoxelIndex>& seeds,
                               double lower, double upper, const ProgressCallback& callback) {
  const char* name = "connected_threshold";
  check_size(g.size, name);
  for (int a = 0; a < 3; ++a)
    require(std::isfinite(g.spacing[a]) && g.spacing[a] > 0,
            std::string(name) + ": spacing must be positive and finite along axis " + std::to_string(a));
  require(!std::isnan(lower) && !std::isnan(upper), std::string(name) + ": the thresholds must not be NaN");
  require(lower <= upper, std::string(name) + ": the lower threshold " + std::to_string(lower) +
                              " is above the upper threshold " + std::to_string(upper));
  require(!seeds.empty(), std::string(name) + ": at least one seed is needed");
  const Lattice<Index> L(g.size);
  for (std::size_t s = 0; s < seeds.size(); ++s)
    for (int a = 0; a < 3; ++a)
      require(seeds[s][a] < g.size[a], std::string(name) + ": seed " + std::to_string(s) + " at voxel " +
                                           voxel_text(seeds[s]) + " is outside the volume of " + size_text(g.size));
  const std::size_t count = std::size_t(L.sz) * L.nz;
  auto inside = [&](double v) { return v >= lower && v <= upper; };
  std::size_t selectable = 0;
  for (std::size_t q = 0; q < count; ++q) {
    const double v = double(values[q]);
    if (!std::isfinite(v))
      throw InputError(std::string(name) + ": voxel " +
                       voxel_text({q % g.size[0], (q / g.size[0]) % g.size[1], q / (g.size[0] * g.size[1])}) +
                       " is not finite (" + std::to_string(v) + ")");
    selectable += inside(v);
  }
  const std::string range = "[" + std::to_string(lower) + ", " + std::to_string(upper) + "]";
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    const double v = double(values[L.flat(seeds[s][0], seeds[s][1], seeds[s][2])]);
    require(inside(v), std::string(name) + ": seed " + std::to_string(s) + " at voxel " + voxel_text(seeds[s]) +
                           " has value " + std::to_string(v) + ", outside the thresholds " + range +
                           ", so the segmentation would be empty");
  }
  require(selectable < count, std::string(name) + ": every voxel lies within the thresholds " + range +
                                  ", so the whole volume would be selected; narrow the thresholds");

  Progress progress(callback, "region growing", selectable);
  std::vector<std::uint8_t> mask(count, 0);
  // A FIFO read forward, never popped (simpler than a ring buffer): it ends up holding every grown
  // voxel, 4 bytes each below 2^32 voxels, and is freed before the post-check.
  std::vector<Index> queue;
  for (const auto& s : seeds) {
    const Index q = L.flat(s[0], s[1], s[2]);
    if (!mask[q]) queue.push_back(q);
    mask[q] = kObject | kKeep;
  }
  auto visit = [&](Index q) {
    if (!mask[q] && inside(double(values[q]))) mask[q] = kObject, queue.push_back(q);
  };
  for (std::size_t head = 0; head < queue.size(); ++head) {
    L.for_face_neighbours(queue[head], visit);
    progress.update(head);
  }
  queue = std::vector<Index>();  // give its memory back before the post-check
  if (resolve_contacts(mask, L) == 0) {
    for (const auto& s : seeds) mask[L.flat(s[0], s[1], s[2])] = 1;
    progress.finish();
    return mask;
  }

  // The post-check may have cut pieces off; keep what a face path still joins to a seed.
  std::vector<Index> front;
  for (const auto& s : seeds) {
    const Index q = L.flat(s[0], s[1], s[2]);
    if (!(mask[q] & kReached)) mask[q] |= kReached, front.push_back(q);
  }
  auto reach = [&](Index q) {
    if ((mask[q] & kObject) && !(mask[q] & kReached)) mask[q] |= kReached, front.push_back(q);
  };
  for (std::size_t head = 0; head < front.size(); ++head) {
    L.for_face_neighbours(front[head], reach);
  }
  for (auto& v : mask) v = (v & kReached) ? 1 : 0;
  progress.finish();
  return mask;
}

}  // namespace

std::vector<std::uint8_t> connected_threshold(const float* values, const VoxelGeometry& geometry,
                                              const std::vector<VoxelIndex>& seeds, double lower, double upper,
                                              const ProgressCallback& progress) {
  return fits_32_bits(geometry.size) ? grow<std::uint32_t>(values, geometry, seeds, lower, upper, progress)
                                     : grow<std::uint64_t>(values, geometry, seeds, lower, upper, progress);
}
std::vector<std::uint8_t> connected_threshold(const double* values, const VoxelGeometry& geometry,
                                              const std::vector<VoxelIndex>& seeds, double lower, double upper,
                                              const ProgressCallback& progress) {
  return fits_32_bits(geometry.size) ? grow<std::uint32_t>(values, geometry, seeds, lower, upper, progress)
                                     : grow<std::uint64_t>(values, geometry, seeds, lower, upper, progress);
}
std::vector<std::uint8_t> connected_threshold(const std::uint8_t* values, const VoxelGeometry& geometry,
                                              const std::vector<VoxelIndex>& seeds, double lower, double upper,
                                              const ProgressCallback& progress) {
  return fits_32_bits(geometry.size) ? grow<std::uint32_t>(values, geometry, seeds, lower, upper, progress)
                                     : grow<std::uint64_t>(values, geometry, seeds, lower, upper, progress);
}

namespace {

template <class Index>
std::size_t post_check(std::vector<std::uint8_t>& mask, const VoxelIndex& size, const std::vector<VoxelIndex>& keep) {
  const Lattice<Index> L(size);
  for (auto& v : mask) v = v ? kObject : 0;
  for (const auto& v : keep) {
    const Index q = L.flat(v[0], v[1], v[2]);
    if (mask[q]) mask[q] |= kKeep;
  }
  const std::size_t changed = resolve_contacts(mask, L);
  for (auto& v : mask) v &= kObject;
  return changed;
}

}  // namespace

std::size_t remove_diagonal_contacts(std::vector<std::uint8_t>& mask, const VoxelIndex& size,
                                     const std::vector<VoxelIndex>& keep) {
  check_size(size, "remove_diagonal_contacts");
  require(mask.size() == size[0] * size[1] * size[2], "remove_diagonal_contacts: the mask has " +
                                                          std::to_string(mask.size()) + " bytes, the volume " +
                                                          size_text(size));
  for (std::size_t s = 0; s < keep.size(); ++s)
    for (int a = 0; a < 3; ++a)
      require(keep[s][a] < size[a], "remove_diagonal_contacts: voxel " + std::to_string(s) + " to keep, " +
                                        voxel_text(keep[s]) + ", is outside the volume of " + size_text(size));
  return fits_32_bits(size) ? post_check<std::uint32_t>(mask, size, keep) : post_check<std::uint64_t>(mask, size, keep);
}

}  // namespace meshloom::image
