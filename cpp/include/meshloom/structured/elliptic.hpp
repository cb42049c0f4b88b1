#pragma once
// Elliptic grid generation in 2-D (lecture 3.4, eqs. 3.4.7-3.4.8): the Winslow / Thompson-Thames-
// Mastin equations in the scaled form of Thompson, Warsi & Mastin
//     alpha (x_xixi + P x_xi) - 2 beta x_xieta + gamma (x_etaeta + Q x_eta) = 0   (and for y)
//     alpha = x_eta^2 + y_eta^2, beta = x_xi x_eta + y_xi y_eta, gamma = x_xi^2 + y_xi^2
// solved from an initial grid (TFI, hyperbolic...) by Picard iteration: the coefficients are frozen
// at the current grid, and the linear system, one operator shared by x and y, is solved by
// multigrid-preconditioned BiCGSTAB (see LinearSolver) or a sparse LU; the multigrid hierarchy or
// the factorization is reused while it still reduces the residual fast.
//  - Interior control: either the P, Q that make the initial grid an exact solution (the 2x2
//    "inverse" control), smoothed P along eta and Q along xi, so the grid keeps the initial point
//    distributions while its kinks are smoothed out; or Thomas-Middlecoff: P from the point
//    distributions of the j boundaries, Q from those of the i boundaries, each the 1-D value
//    -(r_s . r_ss) / |r_s|^2 that the scaled form needs, interpolated across by arc length (a
//    C-grid's wake-cut points, not on a boundary, take Q from the distribution across the cut).
//    Its derivation drops the crossing lines' curvature: around a strongly curved body (an
//    airfoil, at any first cell tried from 1e-2 down) that term is as large as Q itself and the
//    solve folds. Plain Winslow (no interior control) folds around airfoils too.
//  - Wall control on j = 0 (its wall part for a C-grid; not at corners of the wall, where the
//    wall turns by more than 60 degrees, nor at a held branch cut), Hilgenstock-White type: corrections
//    P0(i), Q0(i) act on the first interior line and decay as exp(-decay (j - 1)) into the field;
//    each outer iteration moves them by 0.4 of the lean of the first line off the wall normal and
//    of its height error, divided by the first line's response to P0 and Q0 (the grid line taken as
//    a chain of its eta neighbours; full steps overshoot); a step of the corrections that reverses the last one may move
//    the first line by at most half its height, or by its initial error where that is larger,
//    since the response steepens with the move (full steps around NACA 0006's nose, radius 0.004
//    chord, overshot, alternated and folded the leading-edge cell). P0 is scaled by alpha(first
//    line) / alpha so that its push, not its value, decays (alpha grows by orders of magnitude off
//    a wall). The corrections are part of the accelerated fixed-point state until the first line
//    is within 1e-4 of its height of the targets; then they are frozen and the grid equations
//    converge to `tolerance`.
//    `WallControl::Hold` instead places the first line on the normals and keeps it there.
//  - Cuts: an O-grid's branch cut (i periodic) and a C-grid's wake cut (the first and last
//    `wake_points` points of j = 0 coincide) are solved through as periodic conditions, so grid
//    lines cross them smoothly (lecture 3.4: Dirichlet cuts give kinks). Cut points slide.
//    `periodic_cut = false` holds them instead (an O-grid's cut from a sharp trailing edge).
//  - Translated periodic pairs (a cascade passage's periodic lines): j = 0 points i in [first, last]
//    are the j = nj - 1 points i + offset moved back by `translation`, point for point. The j = 0
//    points strictly inside a range are unknowns whose stencil crosses to the partner line (the
//    j = nj - 2 points i + offset - 1 .. + 1, moved back), the j = nj - 1 points are their copies
//    moved by the translation, so grid lines run smoothly through the periodic boundary, which
//    floats (its points move in both directions).
//  - Wall control on j = nj - 1 too (`wall_range_top`, a cascade passage's second blade): the same
//    corrections, acting from that side (Q's sign turned, decay counted from j = nj - 2).
//  - Sliding boundaries: points of the chosen sides move along the initial side's polyline to the
//    foot of the perpendicular from their interior neighbour, so grid lines meet those sides at
//    90 degrees; their arc-length positions are part of the fixed-point state. Corners stay.
// All other boundary points stay fixed.
#include <array>
#include <cstddef>
#include <vector>

#include "meshloom/progress.hpp"
#include "meshloom/structured/grid.hpp"
#include "meshloom/structured/interior_control.hpp"

namespace meshloom::structured {

enum class WallControl { HilgenstockWhite, Hold };
// Linear solver of each outer iteration: BiCGSTAB preconditioned by geometric multigrid with
// alternating line relaxation (the default: cost ~N per solve, iterations independent of the grid
// size), or a sparse LU in nested-dissection order (~N^1.5 per factorization). Multigrid falls
// back to the LU for the rest of the run if a solve does not reduce its residual to 1e-2 in 30
// iterations or its step folds a cell.
enum class LinearSolver { Direct, Multigrid };
enum class Side { IMin, IMax, JMin, JMax };  // the grid lines i = 0, i = ni-1, j = 0, j = nj-1

struct EllipticOptions {
  bool periodic_i = false;       // O-grid: the i = 0 and i = ni-1 lines are the same points
  std::size_t wake_points = 0;   // C-grid: points per wake half on j = 0 (0 = no wake cut)
  bool wall_control = true;      // 90-degree lines and the first-cell height at j = 0
  WallControl wall_mode = WallControl::HilgenstockWhite;
  double wall_decay = 0.4;       // decay rate per index step of the wall corrections into the field
  double first_cell = 0;         // requested first-cell height (0 keeps the initial grid's)
  // The wall part of j = 0 as an inclusive i range, the rest of j = 0 fixed (an airfoil H block:
  // its surface between the two cuts); its ends are corners, left out (so i0 + 2 <= i1); {0, 0}:
  // all of j = 0 but its end points and a wake cut.
  std::array<std::size_t, 2> wall_range{0, 0};
  bool periodic_cut = true;      // false: cut points stay where they are (a Dirichlet cut)
  bool interior_control = true;  // false: P = Q = 0 away from the wall (plain Winslow)
  InteriorControl interior_source = InteriorControl::InitialGrid;
  std::vector<Side> sliding;     // sides whose points slide along their initial polyline
  int smoothing_passes = 5;      // smoothing of the interior control functions (P along eta)
  // Passes of Q along xi; -1: as many as smoothing_passes. Where the initial grid's lines all
  // carry the same layer distances (a hyperbolic grid), Q varies along xi only by the wall's
  // curvature, a real term: smoothing it moved thin noses' first lines (see python/meshloom/airfoil/elliptic_smoothing.py).
  int smoothing_passes_q = -1;
  // Converged when every point satisfies its equations to `tolerance` of its local cell size (the
  // largest Jacobi correction divided by the smaller of the point's two spacings) and every
  // sliding point is within `tolerance` of its spacing of the foot of its perpendicular.
  double tolerance = 1e-8;
  int max_iterations = 200;      // outer (Picard) iterations
  LinearSolver linear_solver = LinearSolver::Multigrid;
  ProgressCallback progress;
  // Added last so that brace-initialized callers keep their meaning.
  struct TranslatedPair {
    std::size_t first = 0, last = 0;  // inclusive i range on j = 0
    long offset = 0;                  // its partner of point i is point i + offset on j = nj - 1
  };
  std::vector<TranslatedPair> translated_pairs;
  std::array<double, 2> translation{0, 0};  // from a j = 0 point to its partner on j = nj - 1
  // The wall part of j = nj - 1 under wall control, inclusive, its end points corners (left out);
  // {0, 0}: none.
  std::array<std::size_t, 2> wall_range_top{0, 0};
};

struct EllipticResult {
  Grid2 grid;
  int iterations = 0;             // outer iterations (linear solves)
  int factorizations = 0;         // LU factorizations or multigrid set-ups
  bool multigrid = false;         // the linear solves ended with multigrid (no fallback to LU)
  int krylov_iterations = 0;      // BiCGSTAB iterations over all solves (multigrid only)
  double residual = 0;            // relative residual at the end (see EllipticOptions::tolerance)
  double initial_residual = 0;
  bool converged = false;
  double wall_angle_max_deg = 0;    // largest deviation from 90 degrees of the first line at the wall
  double first_cell_max_error = 0;  // largest |height / requested - 1| of the first line
};

// InputError for a non-planar grid, fewer than 3 x 3 points, bad options (a sliding side that is a
// cut, or j = 0 under wall control), a wake cut whose halves do not coincide, a periodic grid
// whose first and last i-lines differ, translated pairs that are not one translation apart (or
// overlap, or leave the grid, or hold points of a wall range), or a folded initial grid; MeshingError if the iteration
// cannot avoid folding a cell.
EllipticResult elliptic_2d(const Grid2& initial, const EllipticOptions& options = {});

}  // namespace meshloom::structured
