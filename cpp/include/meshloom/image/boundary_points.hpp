#pragma once
// Boundary points with sub-voxel precision (chapter 7.2.1): Canny's non-maximum suppression in 3-D.
// A voxel is a boundary point when its gradient magnitude reaches the threshold and is a local
// maximum along its own gradient line; the magnitudes where that line leaves the voxel's 3x3x3
// neighbourhood cube are interpolated linearly on the cube's face (nearest-neighbour picks, enough
// in 2-D, give wrong neighbours in 3-D), and the parabola through the three magnitudes puts the
// maximum between voxels. Two additions, both on by default and both switchable off for the method
// as written: the parabola through the log-magnitudes, and a correction of the inward shift of the
// magnitude peak on curved walls (see BoundaryOptions).
#include <array>
#include <vector>

#include "meshloom/image/voxels.hpp"
#include "meshloom/progress.hpp"

namespace meshloom::image {

struct BoundaryPoints {
  std::vector<std::array<double, 3>> points;   // patient space (mm)
  std::vector<std::array<double, 3>> normals;  // unit, against the gradient: bright -> dark
  std::vector<double> magnitude;               // gradient magnitude at the fitted maximum (per mm)
  std::vector<double> mean_curvature;          // (k1 + k2) / 2 of the isophote (1/mm), > 0 where convex
  std::vector<double> width;                   // standard deviation of the magnitude profile (mm)
};

struct BoundaryOptions {
  double threshold = 0;  // least gradient magnitude of a boundary point (intensity per mm)
  // parabola: the chapter's parabola through the three magnitudes. gaussian: the same parabola
  // through their logarithms, exact for the Gaussian profile of a blurred edge, so the peak position
  // has no interpolation bias when the step along the gradient is a voxel diagonal.
  enum class Fit { parabola, gaussian } fit = Fit::gaussian;
  // The magnitude peak of a blurred curved wall sits sigma^2 * H inside it (H the mean curvature,
  // sigma the total blur: scanner plus filter), a quarter voxel on a 3-voxel tube. When set, every
  // point moves out along its normal by median(width)^2 * H, with H from the divergence of the unit
  // normal field at the voxel, but by at most the first-order shift of the cylinder whose true
  // shift is largest (max_cylinder_peak_shift(), R near 2 sigma): 0.26 sigma. Below that radius the
  // first-order shift keeps growing as 1 / R while the true one falls to zero (R = 1.2 sigma) and
  // turns outward for thinner vessels; the cap sits above the true shifts of all radii so that the
  // scatter of H on wider vessels is not clipped. Off (and Fit::parabola) is the method as written.
  bool correct_curvature = true;
};

// The curvature correction of BoundaryOptions::correct_curvature, on points found without it: each
// point moves out along its normal by median(width)^2 * H, capped as described there. InputError
// when the arrays differ in length.
void correct_for_curvature(BoundaryPoints& points);

// The blur model of the curvature correction: a solid cylinder of radius R blurred by a Gaussian of
// standard deviation sigma has the gradient magnitude
//   |grad I|(r) = (R / sigma^2) exp(-(r^2 + R^2) / (2 sigma^2)) I1(r R / sigma^2)
// (I1 the modified Bessel function), which peaks at r* (in units of sigma) where
// rho I1'(r rho) / I1(r rho) = r, rho = R / sigma. Returns r* / sigma for rho = radius_over_sigma:
// 1 as rho -> 0 (the peak of a thin line's blur), rho - 1 / (2 rho) for large rho. InputError for a
// negative or non-finite rho.
double cylinder_peak_radius(double radius_over_sigma);

// The inverse of cylinder_peak_radius: the radius (in units of sigma) of the solid cylinder whose
// blurred magnitude peaks at `peak_over_sigma`. The peak of a blurred cylinder never lies closer
// than one sigma to its axis, so a peak at or under 1 gives 0 (a line thinner than the blur
// resolves). A table of the forward map (steps of 0.005, increasing), inverted by linear interpolation:
// within 1e-5 sigma of the exact inverse above rho = 0.1; the asymptotic series beyond 20 sigma. Near a peak of 1 the map is flat (dr*/drho
// ~ 0.3 at rho = 1): radii well under the blur come out with their peak's error magnified.
// InputError for a negative or non-finite peak.
double cylinder_radius_from_peak(double peak_over_sigma);

// The largest inward shift of a blurred cylinder's magnitude peak: max over rho of
// (rho - cylinder_peak_radius(rho)), in units of sigma (about 0.19), and the rho where it occurs (~2).
struct CylinderPeakShift {
  double radius_over_sigma;
  double shift;
};
CylinderPeakShift max_cylinder_peak_shift();

// gradient_i/j/k: the image gradient's components along the i, j and k axes (intensity per mm,
// i.e. derivatives by physical length along each axis), each geometry.size[0] * size[1] * size[2]
// samples, i fastest (a C-order numpy array indexed [k, j, i]). Voxels on the volume's border have
// no full neighbourhood and are never boundary points. Points come in voxel order (k, j, i), so the
// result does not depend on the number of threads. InputError for empty or non-finite input, bad
// geometry or a negative or non-finite threshold.
BoundaryPoints boundary_points(const float* gradient_i, const float* gradient_j, const float* gradient_k,
                               const VoxelGeometry& geometry, const BoundaryOptions& options,
                               const ProgressCallback& progress = {});

}  // namespace meshloom::image
