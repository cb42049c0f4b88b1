#include "meshloom/image/fuzzy_connectedness.hpp"

#include <cmath>
#include <queue>
#include <string>
#include <utility>

#include "image/lattice.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::image {
namespace {

void check_affinity(const FuzzyAffinity& a) {
  require(std::isfinite(a.mean), "fuzzy_connectedness: the object mean must be finite");
  require(std::isfinite(a.sigma) && a.sigma > 0, "fuzzy_connectedness: sigma must be positive and finite");
  require(std::isfinite(a.homogeneity_sigma) && a.homogeneity_sigma > 0,
          "fuzzy_connectedness: homogeneity_sigma must be positive and finite");
  require(a.side >= -1 && a.side <= 1, "fuzzy_connectedness: side must be -1, 0 or +1");
}

// The pair mean's offset from the object mean that the object feature penalises.
double feature_offset(double pair_mean, const FuzzyAffinity& a) {
  const double m = pair_mean - a.mean;
  return a.side * m > 0 ? 0.0 : m;
}

std::string voxel_text(const VoxelIndex& v) {
  return "(" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) + ")";
}

template <class Index, class T>
std::vector<float> propagate(const T* values, const VoxelGeometry& g, const std::vector<VoxelIndex>& seeds,
                             const FuzzyAffinity& affinity, double floor, const ProgressCallback& callback) {
  check_affinity(affinity);
  for (int a = 0; a < 3; ++a) require(g.size[a] >= 1, "fuzzy_connectedness: the volume is empty along axis " + std::to_string(a));
  require(std::isfinite(floor) && floor >= 0 && floor <= 1, "fuzzy_connectedness: the floor must lie in [0, 1]");
  require(!seeds.empty(), "fuzzy_connectedness: at least one seed is needed");
  const Lattice<Index> L(g.size);
  for (std::size_t s = 0; s < seeds.size(); ++s)
    for (int a = 0; a < 3; ++a)
      require(seeds[s][a] < g.size[a], "fuzzy_connectedness: seed " + std::to_string(s) + " at voxel " +
                                           voxel_text(seeds[s]) + " is outside the volume");
  const std::size_t count = std::size_t(L.sz) * std::size_t(L.nz);
  for (std::size_t q = 0; q < count; ++q)
    if (!std::isfinite(double(values[q])))
      throw InputError("fuzzy_connectedness: voxel " +
                       voxel_text({q % g.size[0], (q / g.size[0]) % g.size[1], q / (g.size[0] * g.size[1])}) +
                       " is not finite");

  // The affinity with its constants folded, evaluated on every edge the propagation crosses.
  const double object = -0.5 / (affinity.sigma * affinity.sigma),
               homogeneity = -0.5 / (affinity.homogeneity_sigma * affinity.homogeneity_sigma);
  auto mu = [&](double a, double b) {
    const double m = feature_offset(0.5 * (a + b), affinity), d = a - b;
    return std::exp(object * m * m + homogeneity * d * d);
  };
  std::vector<float> strength(count, 0.0f);
  // Max-heap of (offered strength, voxel); an entry is stale when the voxel got more since.
  std::priority_queue<std::pair<float, Index>> heap;
  for (const auto& s : seeds) {
    const Index q = L.flat(s[0], s[1], s[2]);
    strength[q] = 1.0f;
    heap.emplace(1.0f, q);
  }
  Progress progress(callback, "fuzzy connectedness", count);
  std::size_t settled = 0;
  const float least = float(floor);
  while (!heap.empty()) {
    const auto [s, q] = heap.top();
    heap.pop();
    if (s < strength[q]) continue;
    progress.update(++settled);
    const double vq = double(values[q]);
    auto offer = [&](Index p) {
      const float t = std::min(s, float(mu(vq, double(values[p]))));
      if (t > strength[p] && t >= least) {
        strength[p] = t;
        heap.emplace(t, p);
      }
    };
    L.for_face_neighbours(q, offer);
  }
  progress.finish();
  return strength;
}

template <class T>
std::vector<float> run(const T* values, const VoxelGeometry& g, const std::vector<VoxelIndex>& seeds,
                       const FuzzyAffinity& affinity, double floor, const ProgressCallback& progress) {
  // 32-bit voxel indices when they fit: half the heap's memory.
  if (g.size[0] * g.size[1] * g.size[2] < (std::size_t(1) << 32))
    return propagate<std::uint32_t>(values, g, seeds, affinity, floor, progress);
  return propagate<std::uint64_t>(values, g, seeds, affinity, floor, progress);
}

}  // namespace

double fuzzy_affinity(double a, double b, const FuzzyAffinity& affinity) {
  check_affinity(affinity);
  require(std::isfinite(a) && std::isfinite(b), "fuzzy_affinity: the values must be finite");
  const double m = feature_offset(0.5 * (a + b), affinity) / affinity.sigma, d = (a - b) / affinity.homogeneity_sigma;
  return std::exp(-0.5 * (m * m + d * d));
}

std::vector<float> fuzzy_connectedness(const float* values, const VoxelGeometry& g, const std::vector<VoxelIndex>& seeds,
                                       const FuzzyAffinity& affinity, double floor, const ProgressCallback& progress) {
  return run(values, g, seeds, affinity, floor, progress);
}
std::vector<float> fuzzy_connectedness(const double* values, const VoxelGeometry& g, const std::vector<VoxelIndex>& seeds,
                                       const FuzzyAffinity& affinity, double floor, const ProgressCallback& progress) {
  return run(values, g, seeds, affinity, floor, progress);
}
std::vector<float> fuzzy_connectedness(const std::uint8_t* values, const VoxelGeometry& g,
                                       const std::vector<VoxelIndex>& seeds, const FuzzyAffinity& affinity,
                                       double floor, const ProgressCallback& progress) {
  return run(values, g, seeds, affinity, floor, progress);
}

}  // namespace meshloom::image
