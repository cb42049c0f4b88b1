#pragma once
// Hyperbolic grid generation in 3-D (Steger & Rizk 1985, with the smoothing of Chan & Steger
// 1992): marching from a structured surface patch r(xi, eta), each new layer solves the two
// orthogonality conditions and the cell-volume condition
//     r_zeta . r_xi = 0,      r_zeta . r_eta = 0,      (r_xi x r_eta) . r_zeta = dV
// linearized about the previous layer, A r_xi + B r_eta + C r_zeta = f. In delta form with the
// local (uncoupled) solution s = dV n / |n|^2, n = r_xi x r_eta, this is
//     (I + C^-1 A d_xi + C^-1 B d_eta) dr = s,
// solved by approximate factorization: a 3x3 block-tridiagonal sweep along xi, then one along eta
// (cyclic where the patch is periodic). Explicit and implicit second-difference smoothing with the
// grid-convergence sensor, volume smoothing and distance targeting follow the 2-D solver
// (hyperbolic.hpp). The first layer is the local solution s itself: orthogonal to the surface and
// exactly distances[0] from it.
//
// The grid marches along r_xi x r_eta (right-handed (i, j, k)): for the outside of a closed body,
// order the surface so that this normal points away from it.
//
// Edges of the patch that are not periodic are Free (the edge point steps as far as its inner
// neighbour, along its own surface normal at the wall, turning linearly with the layer index to
// the inner neighbour's direction at the outer layer), lie on a symmetry plane x, y or z = const
// (the point marches in the plane; its off-plane neighbour is the mirror image of the inner one),
// or are a pole: an edge collapsed to one point across a periodic direction (a sphere's or a body
// of revolution's axis, the surface in longitude-latitude order). A pole has no surface normal of
// its own: it marches along the area-weighted mean normal of its ring (the next line) by the layer
// distances, a fixed end of the implicit sweeps across it; where its ring lags (around a sharp tip)
// it falls back, further out, toward the layer's smooth continuation through the ring. A free edge
// whose points coincide across a periodic direction is taken as a pole; any other zero surface
// normal is an InputError.
#include <vector>

#include "meshloom/progress.hpp"
#include "meshloom/structured/grid.hpp"

namespace meshloom::structured {

// What a non-periodic edge of the surface patch does while marching.
enum class PatchEdge {
  Free,       // as far as the inner line: along its own normal at the wall, then parallel to it
  ConstantX,  // stay on the plane x = const (a symmetry plane)
  ConstantY,
  ConstantZ,
  Pole,       // collapsed to one point; the other direction must be periodic
};

struct Hyperbolic3dOptions {
  // Distance of each layer from the surface, strictly increasing: distances[l] for layers
  // l = 1..nk-1 (the first being the first-cell height).
  std::vector<double> distances;
  // Closed in i and/or j: the first line is not repeated at the end (the output repeats it).
  bool periodic_i = false, periodic_j = false;
  PatchEdge i_min = PatchEdge::Free, i_max = PatchEdge::Free, j_min = PatchEdge::Free, j_max = PatchEdge::Free;
  // Chan-Steger smoothing coefficient eps_c, as in 2-D: per direction, eps_c x (layer scaling) x
  // (step-to-spacing ratio) x (grid-convergence sensor), the implicit coefficient twice the
  // explicit one; 0 disables smoothing.
  double dissipation = 0.4;
  // Passes of neighbour averaging of the cell volumes in each layer; weight 0 at the wall growing
  // to 1/2 at the outer layer.
  int volume_smoothing = 10;
  ProgressCallback progress;
};

// Returns a grid of (ni [+1 periodic]) x (nj [+1 periodic]) x (distances.size() + 1) points whose
// k = 0 layer is the surface (ni x nj points of 3 coordinates). InputError for bad surfaces,
// edges or distances; MeshingError naming the layer and point where a cell folds.
Grid3 hyperbolic_3d(const Grid2& surface, const Hyperbolic3dOptions& options);

}  // namespace meshloom::structured
