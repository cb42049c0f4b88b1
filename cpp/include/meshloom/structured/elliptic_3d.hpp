#pragma once
// Elliptic grid generation in 3-D (lecture 3.4, eq. 3.4.1 transformed to computational space):
// the Winslow / Thompson-Thames-Mastin equations with P, Q, R control functions in the scaled form
//     sum_ij G_ij r_{xi^i xi^j} + sum_i G_ii P_i r_{xi^i} = 0,   (P_0, P_1, P_2) = (P, Q, R)
// where G_ij = a_i . a_j = J^2 g^ij are the metric cofactors, a_0 = r_eta x r_zeta,
// a_1 = r_zeta x r_xi, a_2 = r_xi x r_eta (J grad xi^i = a_i). Scaling P_i by G_ii keeps them
// O(ln growth ratio) per index step, independent of the grid's size, as in 2-D.
//  - Interior control: the P, Q, R that make the initial grid an exact solution (J P_i =
//    -(L r . a_i) / G_ii with L r the second-derivative part), each smoothed across its own
//    direction (P in eta and zeta...), so the grid keeps the initial point distributions while
//    its kinks are smoothed. Or Thomas-Middlecoff (`interior_source`): P_d from the d-lines'
//    point distributions on the boundary faces that contain them, blended across the block by
//    transfinite interpolation (see src/structured/elliptic_3d/thomas_middlecoff.hpp), so lines
//    off a face keep its distribution. control none: P = Q = R = 0, plain Winslow.
//  - Periodic directions: the first and last planes of that index are the same points (a
//    cylinder's or an annulus' branch cut); the cut is solved through, so lines cross it smoothly.
//  - Wall control on chosen boundary faces (Hilgenstock-White type, as in 2-D): three corrections
//    per wall point, added to the two tangential controls and the normal one, act on the first
//    interior point off the wall and decay as exp(-decay (l - 1)) with l the index off the wall.
//    Each outer iteration moves them by 0.4 of the miss of the first point (its lean off the wall
//    normal and its height error, one 3-vector) through the inverse of its response to them (the
//    grid line taken as a chain of its neighbours along the wall's index direction). The tangential
//    corrections are scaled by G_ee(first point) / G_ee, as P0 is in 2-D. The corrections are
//    frozen once every first point is within 1e-4 of its height of its target; then the grid
//    equations converge to `tolerance`. Left out: wall points whose first point is also another
//    wall's (edges where two walls meet), on a face's edge, or where the wall turns by more than
//    60 degrees (no normal to hold a line to).
//  - Hold (`Elliptic3dWallMode::Hold`): the first `hold_layers` interior layers off each held wall
//    face stay where the initial grid has them (Dirichlet), so a hyperbolic boundary layer keeps its
//    first-cell heights and its angles off the wall exactly while the rest is solved. Nothing is
//    iterated for them: the unknowns are the interior box less the held slabs (the multigrid's box
//    just shrinks). Where two held walls meet, both slabs are held (the initial grid already joins
//    them; nothing is shared or dropped, unlike under wall control). Points of sliding faces and
//    edges inside a held slab stay too, so the held cells are the initial ones; the slab's last
//    layer is then a fixed edge of the sliding face (`sliding_margin` counts from it).
//  - Mixed walls (`wall_modes`): each wall face has its own mode, e.g. a body wall held with its
//    hyperbolic boundary layer and the casing opposite under wall control. Held slabs stay as
//    they are, whatever wall they meet: a controlled wall's line whose first point lies in a held
//    slab (its rows along an edge shared with a held wall, hold_layers deep) is left out, and a
//    controlled line running into a held slab (the opposite wall held) ends there: its chain
//    response is that of its free points, its corrections reach only them.
//  - Sliding faces: a chosen face's points off its edges move on the initial face's surface (its
//    bilinear quads, face_surface.hpp) to the foot of the perpendicular from their interior
//    neighbour, so the grid lines meet the face at 90 degrees; their continuous face coordinates
//    (u, v) join the fixed-point state as the 2-D solver's arc lengths do, and they are not
//    unknowns of the linear system. Edges and corners stay unless `sliding_edges`. Converged when
//    every sliding point is also within `tolerance` of its spacing (to its interior neighbour) of
//    its foot. Works where the fixed edges leave the face's points room (a sheared box or sector,
//    a cylinder, the bump's sides); where the foot lies past a fixed edge (next to an obtuse edge
//    between two sliding faces, or a face lattice sheared by cells per layer next to a fixed edge,
//    as on the twisted shell's sides) the points pile up against the edge and a cell folds.
//  - Sliding edges (opt-in): the edges of sliding faces (edge_curve.hpp, the initial polyline)
//    slide too, corners fixed, to the foot of the perpendicular from the point diagonally into
//    the block (between two sliding faces) or one index into the sliding face (next to a wall or
//    a fixed face); their edge coordinate joins the fixed-point state. It unshears the annulus'
//    outer cylinder next to its edges (20 -> 4 degrees by central differences) and leaves the
//    box, sector and bump as they were (same angles, +-3 iterations). `sliding_margin` m clamps
//    each sliding point's target to keep m of its initial index distance from its face's edges
//    (from the corners on an edge): on the twisted shell's sides next to its kmin wall the feet
//    lie past the wall's edge and the first points would slide onto it; with edges and m = 0.2-0.5
//    that case converges unfolded (0.1 folds, 0.7 does not converge in 300 iterations), its lines
//    square to the sides except in the clamped rows next to the edges. The annulus
//    with jmin and kmin walls at their initial heights and jmax, kmax sliding converges only with
//    sliding edges. Still folding: the shell with a kmax wall (its twisted side edges meet the top
//    edges at 35 and 135 degrees, 55 and 130 at r = 1; the corners stay and the wall's lines
//    square to r = 3 next to them fold the corner cells) and the annulus asked for a
//    0.03 first cell on both walls (kmin's 0.125 -> 0.03 fights the jmin wall's fixed points 0.125
//    apart: the cells along the walls' shared edge collapse, with fixed faces too; from an initial
//    grid whose jmin wall already has 0.03 along that edge, z clustered to kmin, it converges).
//    Held walls (Hold) keep their first cells and so do not fight: the shell held at kmax converges.
//    Slow: the annulus with jmin and kmin both held and jmax, kmax sliding with edges (599 iterations
//    to 1e-8). The held kmin slab pins the outer cylinder's row k = 1 while its rows above rotate
//    2.6-4.3 index steps around with the interior's sweep (no edge bounds them in periodic i; with
//    kmin controlled its edge slides along and they rotate 1.1-1.9 steps in 160 iterations); the
//    travel converges at ~60 iterations per decade, each row crossing a vertex line of the faceted
//    cylinder has its foot jump ~0.1 index between the two facets on the way, and the cells between
//    the pinned row and the first free one end up skewed (0.90; 0.68 with kmin controlled).
//  - All other boundary points stay fixed.
// Picard iteration with Anderson acceleration: the coefficients are frozen at the current grid and
// the linear system (one operator for x, y and z) is solved by BiCGSTAB preconditioned with a
// geometric multigrid V-cycle (Galerkin coarse operators, symmetric Gauss-Seidel smoothing), so a
// solve costs about O(N) instead of the O(N^2) of a sparse LU in 3-D. The x, y, z solves share
// the operator and run on two threads.
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "meshloom/progress.hpp"
#include "meshloom/structured/grid.hpp"
#include "meshloom/structured/interior_control.hpp"

namespace meshloom::structured {

// The six boundary faces of a block: i = 0, i = ni-1, j = 0, j = nj-1, k = 0, k = nk-1.
enum class BlockFace { IMin, IMax, JMin, JMax, KMin, KMax };

// What a wall face's first layers are held to: Hilgenstock-White wall control (lines normal to the
// wall at `first_cell`), or the initial grid's layers kept as they are.
enum class Elliptic3dWallMode { HilgenstockWhite, Hold };

struct Elliptic3dOptions {
  std::array<bool, 3> periodic{false, false, false};  // index d: planes 0 and n_d - 1 coincide
  std::vector<BlockFace> walls;  // faces under wall control, or held (none by default)
  std::vector<BlockFace> sliding;  // faces whose points slide on the face (none by default)
  bool sliding_edges = false;      // also slide the edges next to a sliding face along their polyline
  double sliding_margin = 0;       // fraction of its initial index distance a sliding point keeps from its face's edges
  double wall_decay = 0.4;       // decay rate per index step of the wall corrections into the field
  double first_cell = 0;         // requested first-cell height on every controlled wall (0 keeps the initial grid's)
  Elliptic3dWallMode wall_mode = Elliptic3dWallMode::HilgenstockWhite;  // of every wall not in wall_modes
  // Per-face modes overriding wall_mode, each face one of `walls` and listed once, e.g.
  // {{BlockFace::KMin, Elliptic3dWallMode::Hold}} holds kmin while the other walls are controlled.
  std::vector<std::pair<BlockFace, Elliptic3dWallMode>> wall_modes;
  int hold_layers = 1;           // interior layers kept off each held wall face (>= 1)
  bool interior_control = true;  // false: P = Q = R = 0 (plain Winslow)
  InteriorControl interior_source = InteriorControl::InitialGrid;  // see interior_control.hpp
  int smoothing_passes = 5;      // smoothing of the interior control functions
  // Converged when every point satisfies its equations to `tolerance` of its local cell size: the
  // largest Jacobi correction divided by the smallest of the point's three spacings.
  double tolerance = 1e-8;
  int max_iterations = 200;  // outer (Picard) iterations
  ProgressCallback progress;
};

struct Elliptic3dResult {
  Grid3 grid;
  int iterations = 0;         // outer iterations (one linear solve for x, y, z each)
  int linear_iterations = 0;  // BiCGSTAB iterations over all outer iterations and components
  double residual = 0;        // relative residual at the end (see Elliptic3dOptions::tolerance)
  double initial_residual = 0;
  bool converged = false;
  // Wall figures: over the controlled walls' points when there are any (held walls add nothing:
  // their first cells are the initial grid's); with every wall held, over the held first cells
  // (their lean, and an error of 0 since each height is its own target).
  int wall_points = 0;              // wall points under control (or measured), all walls together
  double wall_angle_max_deg = 0;    // largest angle of a first cell's edge off the wall normal
  double first_cell_max_error = 0;  // largest |height / requested - 1| of the first points
  int sliding_points = 0;           // points on sliding faces, all faces together
  double sliding_angle_max_deg = 0; // largest angle of a sliding point's edge inward off the face normal
  int sliding_edge_points = 0;      // points on sliding edges, all edges together
  int held_points = 0;              // Hold: interior points kept where the initial grid has them
};

// InputError for fewer than 3 points in a direction (4 in a periodic one), non-finite
// coordinates, bad options (a wall on a periodic direction's face, a face listed twice, opposite
// walls less than 4 points apart; a sliding face listed twice, on a periodic direction or also a
// wall; Hold without walls, a first_cell with every wall held, hold_layers < 1 or leaving no free
// interior layer, hold_layers other than 1 without a held wall; a wall_modes face that is no wall,
// listed twice, or an unknown mode; Thomas-Middlecoff control on a boundary line of coincident
// points, such as a pole), periodic planes that do not coincide, or a folded initial grid (a cell
// corner with a non-positive Jacobian relative to the grid's orientation);
// MeshingError if the iteration cannot avoid folding a cell.
Elliptic3dResult elliptic_3d(const Grid3& initial, const Elliptic3dOptions& options = {});

}  // namespace meshloom::structured
