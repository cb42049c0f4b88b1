#pragma once
// Morphometry and geometric reconstruction of a centerline tree (chapter 7.3.3): a table of the
// segments (one per branch), the directions and angles at every branch point, and the tree as one
// closed surface built from truncated cones.
//
// Every branch is a chain of conic frusta, one per pair of consecutive points, whose end discs
// have the points' radii. The table sums them exactly: a piece of length h between radii r1 and r2
// has volume pi h (r1^2 + r1 r2 + r2^2) / 3 and lateral area pi (r1 + r2) sqrt(h^2 + (r1 - r2)^2).
//
// The reconstruction is the union of those frusta and of a ball at every inner point and branch
// point (radius the point's radius: it fills the wedge that two frusta leave open at a bend and
// joins the branches of a branch point), with flat ends at the tree's ends (EndShape::Flat, the
// default: the end disc of the last frustum, the balls that would reach past it cut off by its
// plane) or half-balls there (EndShape::Round). Its surface is the zero level of the union's
// signed distance sampled on a lattice of spacing `resolution` and contoured by Marching
// Tetrahedra (image/marching_tetrahedra.hpp), so it is closed, 2-manifold and oriented outward for
// any tree: overlapping branches, sharp bends and trifurcations need no special case, which a swept
// surface made watertight at the branch points would. The lattice is worked through in blocks of
// 64^3 cells, only those that some primitive's bounding box (grown by two cells) touches, each
// primitive evaluated over that box only: memory is one block of samples per thread (1 MB) plus
// about twice the output while the blocks are stitched, and the work is bounded by
// `max_evaluations`, checked before any is done.
//
// Measured (Release, this 2-core machine): a straight tube of radius r comes out 5.7 % small in
// volume at r / 2, 1.5 % at r / 4 (the default for the thinnest vessel), 0.4 % at r / 8 and 0.1 %
// at r / 16 (the faces are chords of the round section; the error falls as the square of the
// spacing), its area 1.5 % small at r / 4 (the flat ends' rims are bevelled). A tree of 49 curved
// branches (1039 points, radii 0.37 to 3 mm) takes 1.2 s at the default 0.093 mm (4.6e7
// evaluations, 2.9 million triangles) and 4.4 s at half that (2.8e8, 11.6 million).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meshloom/centerline/tree.hpp"
#include "meshloom/mesh_types.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::centerline {

// One segment: a branch between its branch points or ends.
struct Segment {
  std::int64_t branch = -1;       // index in tree.branches
  std::int64_t parent = -1;       // parent branch, -1 for the root
  std::int64_t first_point = -1;  // point indices of its two ends (first on the root side)
  std::int64_t last_point = -1;
  std::size_t points = 0;         // points on it, both ends included
  double length = 0;              // along the polyline, mm
  double chord = 0;               // straight distance between its end points, mm
  double tortuosity = 1;          // length / chord (1 = straight); +inf when chord = 0
  double mean_radius = 0;         // length-weighted over the polyline (radius linear on each piece),
                                  // mm; the plain mean of the point radii for a branch of length 0
  double min_radius = 0;          // over its points, mm
  double max_radius = 0;
  double volume = 0;              // sum of its frusta, mm^3
  double lateral_area = 0;        // sum of the frusta's lateral areas, mm^2 (no end discs)
};

// The segment table of a tree, in branch order. InputError for a malformed tree (validate()).
std::vector<Segment> segment_table(const CenterlineTree& tree);

// Where the directions at a branch point are fitted: along each branch, from fit_from to fit_to
// times the radius at the branch point (the parent's last radius, which every branch there shares),
// measured along the branch from the branch point (in the manner of VMTK's bifurcation vectors).
// The defaults, 1 to 3 radii, leave out the junction itself, where the centerline bends toward the
// branch point, and stay near it.
struct BranchFitOptions {
  double fit_from = 1.0;  // radii; >= 0
  double fit_to = 3.0;    // radii; > fit_from
};

// The direction of one branch at a branch point: the least-squares line through the branch's
// polyline between distances a and b from the branch point, taken as a continuous curve (so the
// spacing of its points does not weight the fit), oriented along the flow: a daughter's points
// away from the branch point, the parent's toward it. A branch shorter than b (length L) is fitted
// over [a L / b, L], the same share of its length, and marked `shortened`; a branch of length 0
// has direction (0, 0, 0) and its angles are NaN.
struct BranchDirection {
  std::int64_t branch = -1;
  Point direction{0, 0, 0};  // unit vector
  double fit_begin = 0;      // the window used, mm along the branch from the branch point
  double fit_end = 0;
  bool shortened = false;    // the branch was shorter than fit_to radii
  double radius = 0;         // mean radius over the window (length-weighted), mm
};

// A pair of daughters and the angle between their directions (degrees, 0..180).
struct DaughterPair {
  std::size_t first = 0;  // positions in BranchPointAngles::daughters
  std::size_t second = 0;
  double angle = 0;
};

struct BranchPointAngles {
  std::int64_t point = -1;  // the shared point index
  Point position{0, 0, 0};  // mm
  double radius = 0;        // at the branch point, mm
  double fit_from = 0;      // the fit window asked for, mm (options times `radius`)
  double fit_to = 0;
  BranchDirection parent;                  // its direction arriving at the branch point
  std::vector<BranchDirection> daughters;  // in branch order
  // Per daughter: the angle (degrees) between its direction and the parent's continued direction
  // (0 = straight on, 90 = at right angles, up to 180).
  std::vector<double> parent_angles;
  std::vector<DaughterPair> daughter_angles;  // every pair (first < second): 1 for a bifurcation,
                                              // 3 for a trifurcation, n (n - 1) / 2 for n daughters
};

// The branch points of the tree (in branch_points() order) with their directions and angles.
// InputError for a malformed tree or fit_from < 0, fit_to <= fit_from, or either not finite.
std::vector<BranchPointAngles> branch_point_angles(const CenterlineTree& tree, const BranchFitOptions& options = {});

enum class EndShape {
  Flat,   // the tree's ends are the flat end discs of their frusta (what a solver caps and cuts)
  Round,  // a half-ball on each end
};

struct ReconstructOptions {
  // Lattice spacing, mm; 0 picks the smallest radius / 4. At most the smallest radius (coarser
  // loses the thinnest vessels). The volume error falls as its square (the figures above).
  double resolution = 0;
  EndShape ends = EndShape::Flat;
  // Bound on the work: the lattice samples in the bounding boxes of the primitives (frusta and
  // balls), summed over the primitives. InputError, before any work, when the tree needs more at
  // this resolution. The default is of the order of 20 million triangles and 10 s here.
  double max_evaluations = 5e8;
};

struct Reconstruction {
  TriangleSurface surface;   // mm, closed, 2-manifold, triangles facing outward
  double volume = 0;         // enclosed by the surface, mm^3
  double area = 0;           // of the surface, mm^2
  double resolution = 0;     // the lattice spacing used, mm
  std::size_t blocks = 0;    // lattice blocks that held a part of the surface
  double evaluations = 0;    // primitive evaluations the bounding boxes allowed (the bounded work)
};

// The surface of the tree's frusta, balls and ends (see the top of this header). InputError for a
// malformed tree, a resolution that is negative, not finite or above the smallest radius, a
// max_evaluations that is not positive, a tree that needs more evaluations than that or spans more
// than 2^26 cells along an axis, and a tree of length 0 with flat ends (it encloses nothing);
// Cancelled when the progress callback says stop.
Reconstruction reconstruct_tree(const CenterlineTree& tree, const ReconstructOptions& options = {},
                                const ProgressCallback& progress = {});

}  // namespace meshloom::centerline
