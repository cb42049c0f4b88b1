#pragma once
// Centerlines with radii and the branch graph of a vessel from points on its wall with unit
// vectors pointing into it (chapter 7.3.2, after Wischgoll et al.): image boundary points with
// their gradient directions, or a surface's vertices with inward normals.
//
// 1. Wall test: of the points within 2.5 median spacings of a point and within 30 degrees of its
//    tangent plane, at least two, and at least half, must have vectors within 60 degrees of its
//    own; the others (a stray point in the lumen, the few points of a noise voxel, whose vectors
//    turn too fast) are left out. Delaunay tetrahedrization of the points kept (CGAL). A
//    tetrahedron is inside the vessel when the vector of each of its corners points to the side of
//    its circumcentre: (c - p_i) . v_i > 0.
//    The circumcentre of a Delaunay tetrahedron of wall samples is a Voronoi vertex, near the
//    medial axis inside or the outer one outside, and c - p_i then runs nearly along the wall
//    normal, so the sign is a firm vote even with noisy vectors. Tetrahedra bridging a small gap
//    in the wall keep corners whose vectors point inward and a circumcentre inside, so they stay.
// 2. The vector field inside a tetrahedron is the linear interpolation of its corners' vectors.
//    A face of an inside tetrahedron is a cross-section candidate when |n . v| <
//    cross_section_threshold at its three corners (n the face normal). The corner vectors are
//    projected onto the face, interpolated linearly, and the zero of that 2-D field (at most one:
//    face_singularity) is a center point when it lies in the face and is an attracting node or
//    focus of the face's 2x2 Jacobian, not a saddle, with isotropy >= min_isotropy (the Jacobian
//    of a cross-section tilted by t from the axis has eigenvalues in the ratio cos^2 t: a face
//    along the axis has a line of zeros, not a point).
//    Noise rule: a center point counts when the wall points around it point at it from at least
//    min_directions different directions: its face's three corners (which surround it, as it
//    lies in the face) and the wall points in its slice (within slice_thickness of the face's
//    plane, at 0.5 to 1.6 face radii), each within max_vector_angle of the direction to it,
//    occupy at least min_directions of `sectors` equal angular sectors around the face normal,
//    and no half circle is empty. A noise point or an outlier has nobody pointing at it.
// 3. Center points are connected through the tetrahedra: two center points on faces of one
//    tetrahedron are neighbours along the line, and so are a center point and its three nearest
//    closer than half their radii (where the axis crosses an edge, two faces see it). The shortest
//    spanning forest of these links is the raw line graph. Spurs shorter than spur_length radii
//    are removed, the shortest first (the hairs of a line before its ends); line ends that face a
//    line within gap_distance radii and gap_angle of the end's direction are joined to it (the
//    gaps the thresholds leave, and the junctions, where the cross-sections stop being discs).
//    Branch points closer than spur_length radii merge (a trifurcation seen as two bifurcations);
//    each branch point moves to the least-squares meeting point of its branches' axes, fitted to
//    their center points 0.75 to 2 radii from it, and the center points nearer than 0.75 radii
//    give way to straight pieces.
// 4. Each branch is smoothed by local quadratic regression over `smoothing` radii (no shrinkage on
//    curved vessels; no point moves more than max_shift radii) and resampled at `spacing`.
// 5. Radius at each output point: the mean over angular sectors of the distance, across the line,
//    of the wall points in its slice (within slice_thickness of the plane normal to the line) that
//    point at it (within max_vector_angle) and lie within 30 % of the slice's median distance: the
//    nearest ring of this vessel, not a neighbour's. Near a branch point the slices cut through
//    several vessels, so the radii of the first spur_length radii of a daughter are those just
//    past it.
// 6. The branch graph is rooted at the end nearest the root point, or else at the end with the
//    largest radius; branches run from the root outward. Loops (a ring) are cut where the spanning
//    forest cut them; of several disconnected pieces the one nearest the root point, or else the
//    longest, is kept (ExtractResult counts the others).
// Deterministic: the same input gives the same tree, whatever the number of cores.
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "meshloom/centerline/tree.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::centerline {

struct ExtractOptions {
  // Where the tree starts (mm): the end nearest it becomes the root. Unset: the thickest end.
  std::optional<Point> root;
  // Cross-section test: a face is a candidate when |n_face . v| is below this at all three corners
  // (a cosine, 0 < t <= 1; 0.3 admits faces tilted up to ~17 degrees from the cross-section plane of
  // a cylinder at any corner, more where the tilt runs along the corner's vector).
  double cross_section_threshold = 0.3;
  // Least isotropy 2 det(J) / |J|^2 of the face field's Jacobian (0 < value <= 1; 1 for a circle's
  // vectors pointing at its centre, cos-squared-like in the tilt from the cross-section).
  double min_isotropy = 0.3;
  // Noise rule and radii: a wall point supports a center point when its vector points at it within
  // this angle (degrees, 0 < angle < 90).
  double max_vector_angle = 35;
  int sectors = 8;         // angular sectors of the noise rule (4..32; the radii use twice as many)
  int min_directions = 3;  // sectors that must hold a supporting wall point (1..sectors)
  // Half-thickness of a slice (mm) for the noise rule and the radii; 0: 0.75 x the median spacing
  // of the wall points.
  double slice_thickness = 0;
  // Line ends are joined to lines within this many local radii (> 0) ...
  double gap_distance = 3;
  // ... that lie within this angle (degrees, 0 < angle < 90) of the end's direction.
  double gap_angle = 45;
  // Spurs shorter than this many local radii are removed, branch points closer merge (>= 0).
  double spur_length = 1.5;
  // Width (standard deviation) of the smoothing kernel along the line, in local radii (>= 0; 0: none).
  double smoothing = 0.5;
  // Largest move of a point by the smoothing, in local radii (>= 0).
  double max_shift = 0.25;
  // Spacing of the output points along each branch (mm); 0: the median spacing of the wall points.
  double spacing = 0;
};

// What extract_centerlines did, for reports and tuning.
struct ExtractStats {
  std::size_t points = 0;             // wall points given
  std::size_t outliers_removed = 0;   // points that failed the wall test, left out
  std::size_t duplicate_points = 0;   // repeated positions, used once
  double point_spacing = 0;           // median distance of a wall point to its nearest neighbour (mm)
  std::size_t tetrahedra = 0;         // finite Delaunay tetrahedra
  std::size_t inside_tetrahedra = 0;  // kept by the vector test
  std::size_t faces = 0;              // faces of inside tetrahedra
  std::size_t cross_section_faces = 0;  // passing the |n . v| threshold
  std::size_t singular_faces = 0;     // with an attracting node or focus inside the face
  std::size_t center_points = 0;      // singular faces that pass the noise rule
  std::size_t noise_rejected = 0;     // singular faces the noise rule rejected
  std::size_t links = 0;              // center point links (tetrahedra and proximity)
  std::size_t gaps_closed = 0;
  std::size_t spurs_removed = 0;
  std::size_t branch_points_merged = 0;
  std::size_t pieces_dropped = 0;     // disconnected line pieces not in the tree
  double length_dropped = 0;          // their total length (mm)
  // Seconds per stage: wall test, tetrahedrization, inside test and face tests, noise rule, line
  // graph, smoothing and radii, and the whole call.
  double seconds_wall = 0, seconds_delaunay = 0, seconds_faces = 0, seconds_noise = 0, seconds_graph = 0,
         seconds_lines = 0, seconds_total = 0;
};

struct ExtractResult {
  CenterlineTree tree;  // passes validate()
  ExtractStats stats;
};

// The centerline tree of the vessel whose wall carries `points` (mm) with unit `inward` vectors.
// InputError: fewer than 20 points, counts that differ, non-finite values, vectors whose length is
// not 1 within 1e-3, options out of range, a root point farther than the points' bounding-box
// diagonal from the box, points that span no volume. MeshingError naming the stage when no
// centerline is found (fewer than 20 points pass the wall test; no tetrahedron inside; no
// cross-section face; no attracting zero; the noise rule rejects all; no line longer than
// spur_length radii), with a hint when the vectors seem to point outward. The progress callback
// may stop the call (Cancelled).
ExtractResult extract_centerlines(const std::vector<Point>& points, const std::vector<Point>& inward,
                                  const ExtractOptions& options = {}, const ProgressCallback& progress = {});

// The kernel of step 2: the zero of the linear field that takes `vectors` at the face's `corners`,
// after projecting them onto the face's plane.
enum class SingularityType {
  degenerate,  // det J = 0: a line of zeros or none (a face along the axis)
  saddle,      // real eigenvalues of opposite signs
  node,        // real eigenvalues of one sign
  focus,       // complex eigenvalues with a real part: a spiral
  centre,      // purely imaginary eigenvalues: closed orbits
};

struct FaceSingularity {
  SingularityType type = SingularityType::degenerate;
  bool attracting = false;  // trace J < 0: the vectors converge on the zero, as inward vectors do
  bool inside = false;      // the zero lies in the face (all barycentric coordinates >= 0)
  Point position{};         // the zero in the face's plane (mm); meaningless when degenerate
  std::array<double, 3> barycentric{};  // of position with respect to the corners (sum 1)
  // Eigenvalues of the 2x2 Jacobian of the projected field in the face (1/mm): real and imaginary parts.
  std::array<double, 2> eigenvalues_real{}, eigenvalues_imag{};
  double isotropy = 0;  // 2 det J / |J|_F^2, in [-1, 1]
};

// InputError for non-finite input or a face of (nearly) zero area.
FaceSingularity face_singularity(const std::array<Point, 3>& corners, const std::array<Point, 3>& vectors);

}  // namespace meshloom::centerline
