#pragma once
// Loop removal (chapter 7.2.2): brings a face-connected segmentation to the topology of a vessel
// tree (genus 0, one component per seed, no cavities) by cutting the false contacts where two
// vessels touch.
//
// Each round: skeletonize the mask (skeleton.hpp), search the skeleton breadth-first from the
// skeleton voxel nearest the seed (the ostium), and take every edge of the skeleton that the
// search did not use as one loop: the edge plus the two search paths back to where they meet.
// For each loop, every skeleton voxel on it gets a test cut: the mask's cross-section through that
// voxel perpendicular to the local skeleton direction (the mask voxels connected to it within a
// slab as thick as a voxel's extent along that direction, so that no path through faces, edges or
// corners jumps the slab; the direction from the skeleton voxels 1 to 4 steps behind and ahead,
// keeping the smallest section). The loop is cut where the cross-section is smallest and the path
// from the ostium longest, in that order: the score is the section's area times the square of
// its neck ratio (the area over the smaller of the widest sections within 2 steps behind and
// ahead, at most 1), so that a neck between wider parts, such as the blurred contact of two
// vessels that pass closer than a voxel (whose patch can be larger than a vessel's own section),
// counts as far narrower than a uniform tube; only straight stretches of the skeleton compete
// when the loop has any (at a corner the section is ill-defined); every test cut within
// 20 % (or two voxels) of the lowest score counts as equal, which absorbs the digitisation noise,
// and among those the farthest from the ostium along the skeleton wins: both search fronts reach
// a false contact last, while a cut near the ostium would sever a trunk. The cross-section voxels
// are removed; then the clean-up: the region-growing post-check (remove_diagonal_contacts) so that
// Marching Tetrahedra cannot bridge the cut, only the seeds' components kept, cavities filled, and
// the loops counted again by Euler characteristic (topology.hpp). Rounds repeat until no loop is
// left but the rings the caller keeps.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshloom/image/topology.hpp"  // MaskTopology
#include "meshloom/image/voxels.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::image {

struct LoopRemovalOptions {
  bool keep_all_rings = false;        // report the loops but cut none
  std::vector<VoxelIndex> keep_rings;  // each keeps the loop whose skeleton passes nearest to it
  bool skeleton = false;              // return the first round's skeleton
  std::size_t max_rounds = 10;
};

// One loop found on the skeleton and where it was cut.
struct LoopCut {
  std::size_t index = 0;            // 0, 1, ... in the order found
  std::size_t round = 0;            // the skeletonize-and-cut round that found it
  bool kept = false;                // a ring kept on request: not cut (the cut fields then describe
                                    // the test cut that would have been made)
  std::size_t skeleton_voxels = 0;  // voxels of the loop's skeleton cycle
  double length_mm = 0;             // length of that cycle
  VoxelIndex cut_voxel{0, 0, 0};    // the skeleton voxel the cut passes through (i, j, k)
  std::array<double, 3> cut_normal{0, 0, 0};  // unit skeleton direction there, in mm (i, j, k axes)
  std::size_t cut_voxels = 0;       // voxels the cut removes (unless kept): the section and its rim
  double cut_area_mm2 = 0;          // section area: its voxels' volume / the slab thickness
  double neck_ratio = 1;            // that area / the wider sections on both sides of it (<= 1)
  double ostium_distance_mm = 0;    // along the skeleton from the ostium to the cut voxel
};

struct LoopRemovalResult {
  std::vector<std::uint8_t> mask;      // the tree (0/1, the input's layout)
  std::vector<std::uint8_t> skeleton;  // the first round's skeleton when asked for (else empty)
  std::vector<LoopCut> loops;
  MaskTopology before, after;          // of the input mask and of the result
  std::size_t detached_voxels = 0;     // voxels of components without a seed, removed
  std::size_t cavities_filled = 0;     // enclosed background voxels set to the object
  std::size_t contacts_removed = 0;    // voxels changed by the post-check after the cuts
  std::size_t rounds = 0;              // skeletonizations done
};

// The mask (size[0] * size[1] * size[2] bytes of 0/1, i fastest) without its loops; only
// geometry.size and geometry.spacing (mm) are used. The first seed is the ostium. InputError for
// an empty volume or mask, values other than 0 and 1, a mask size that does not match, bad
// spacing, no seeds, a seed outside the volume or on a background voxel, a ring to keep outside
// the volume. MeshingError when loops are left after max_rounds (or the skeleton shows none while
// the Euler characteristic still counts some).
LoopRemovalResult remove_loops(const std::vector<std::uint8_t>& mask, const VoxelGeometry& geometry,
                               const std::vector<VoxelIndex>& seeds, const LoopRemovalOptions& options = {},
                               const ProgressCallback& progress = {});

}  // namespace meshloom::image
