#pragma once
// Fuzzy connectedness (Udupa & Samarasekera 1996), the fuzzy form of connected-threshold region
// growing (chapter 7.2.2). Face neighbours c, d have an affinity in [0, 1] that is high when the
// pair looks like the object and changes little between them:
//   mu(c, d) = exp(-((f(c) + f(d)) / 2 - mean)^2 / (2 sigma^2))      object feature
//            * exp(-(f(c) - f(d))^2 / (2 homogeneity_sigma^2))        homogeneity
// (the product form of their combination: with the average form a uniform background has affinity
// 1/2 everywhere, so no threshold at 1/2 separates it). A path's strength is its weakest affinity,
// and a voxel's connectedness to the seeds the strength of its strongest path (seeds have 1). Only
// face neighbours are adjacent, so {connectedness >= t} is 6-connected to the seeds for every t.
#include <cstdint>
#include <vector>

#include "meshloom/image/voxels.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::image {

struct FuzzyAffinity {
  double mean = 0;               // the object's typical intensity
  double sigma = 1;              // spread of the object feature (> 0), intensity units
  double homogeneity_sigma = 1;  // spread of intensity steps between face neighbours (> 0)
  // +1: pair means above `mean` count as the mean (a bright object, whose core is brighter than its
  // average because the average includes the partial-volume rim); -1: below (a dark object); 0: both
  // sides fall off (the original, symmetric feature).
  int side = 0;
};

// The affinity of face neighbours with values a and b (formula above). InputError for a
// non-positive or non-finite sigma, a non-finite mean or value, a side other than -1, 0, +1.
double fuzzy_affinity(double a, double b, const FuzzyAffinity& affinity);

// Connectedness to the seeds, one float per voxel (i fastest, a [k, j, i] array), by the
// Dijkstra-like max-min propagation: a voxel leaves a max-heap with its final strength and offers
// min(strength, affinity) to its face neighbours. Voxels whose connectedness is below `floor`
// (in [0, 1]) are not propagated and come out 0: with floor = the threshold later applied, only the
// object and its rim are visited. InputError for an empty volume, no seeds, a seed outside the
// volume, non-finite voxels, bad affinity parameters or a floor outside [0, 1].
std::vector<float> fuzzy_connectedness(const float* values, const VoxelGeometry& geometry,
                                       const std::vector<VoxelIndex>& seeds, const FuzzyAffinity& affinity,
                                       double floor = 0, const ProgressCallback& progress = {});
std::vector<float> fuzzy_connectedness(const double* values, const VoxelGeometry& geometry,
                                       const std::vector<VoxelIndex>& seeds, const FuzzyAffinity& affinity,
                                       double floor = 0, const ProgressCallback& progress = {});
std::vector<float> fuzzy_connectedness(const std::uint8_t* values, const VoxelGeometry& geometry,
                                       const std::vector<VoxelIndex>& seeds, const FuzzyAffinity& affinity,
                                       double floor = 0, const ProgressCallback& progress = {});

}  // namespace meshloom::image
