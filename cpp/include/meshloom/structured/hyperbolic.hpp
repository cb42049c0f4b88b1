#pragma once
// Hyperbolic grid generation in 2-D (Steger & Chaussee 1980, with the smoothing of Chan & Steger
// 1992): marching from a curve, each new layer solves the linearized orthogonality and cell-area
// equations
//     x_xi x_eta + y_xi y_eta = 0,      x_xi y_eta - y_xi x_eta = dA
// implicitly along the layer (a 2x2 block-tridiagonal system, cyclic for closed curves), with
// explicit and implicit second-difference smoothing, a grid-convergence sensor that adds
// dissipation where neighbouring grid lines converge, and area smoothing. At a sharp convex corner
// (the curve turning away from the grid by more than 120 degrees, e.g. an O-grid's sharp trailing
// edge) the corner's line marches straight along the wall's bisector through exactly the requested
// distances, unsmoothed, and its neighbours fan out around it (Chan & Steger's corner treatment).
//
// The grid marches to the LEFT of the curve's direction (the side a counter-clockwise boundary
// has as its interior): for the outside of an airfoil pass its contour clockwise.
#include <vector>

#include "meshloom/progress.hpp"
#include "meshloom/structured/grid.hpp"

namespace meshloom::structured {

// What the two end points of an open curve do while marching.
enum class MarchEnd {
  Free,       // move with their neighbour (zeroth-order extrapolation of the step)
  ConstantX,  // stay on the line x = const (e.g. a C-grid's outflow plane)
  ConstantY,  // stay on the line y = const
};

struct HyperbolicOptions {
  // Distance of each layer from the curve, strictly increasing: distances[l] for layers l = 1..nj-1
  // (nj - 1 values, the first being the first-cell height).
  std::vector<double> distances;
  bool periodic = false;  // closed curve: the first point is not repeated at the end
  MarchEnd start = MarchEnd::Free, end = MarchEnd::Free;
  // Chan-Steger smoothing coefficient eps_c: the explicit coefficient is eps_c x (layer scaling) x
  // (step-to-spacing ratio) x (grid-convergence sensor), the implicit one twice that; 0 disables
  // smoothing.
  double dissipation = 0.4;
  // Passes of neighbour averaging of the cell areas along each layer; their weight grows from 0 at
  // the wall to 1/2 at the outer layer, and at each point with its step relative to its spacing
  // along the layer (in full from 4 spacings). It is what keeps grid lines from converging at a
  // concave corner (a C-grid's trailing edge) over many layers.
  int area_smoothing = 10;
  ProgressCallback progress;
};

// Returns a grid of (curve points [+1 when periodic]) x (distances.size() + 1) points whose first
// j-line is the curve. InputError for bad curves or distances; MeshingError naming the layer and
// point where a cell folds.
Grid2 hyperbolic_2d(const Points& curve, const HyperbolicOptions& options);

}  // namespace meshloom::structured
