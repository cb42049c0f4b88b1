#pragma once
// Internal: the solids whose union is the reconstruction of a centerline tree (reconstruct.hpp):
// a conic frustum per pair of consecutive points and a ball at every inner point and branch point
// (and at the ends for round ends), with the planes that cut flat ends. Each has an exact signed
// distance (negative inside) and a bounding box.
#include <array>
#include <vector>

#include "meshloom/centerline/reconstruct.hpp"

namespace meshloom::centerline::detail {

// Keeps the half-space (x - point) . normal <= 0 (normal a unit vector).
struct ClipPlane {
  Point point{0, 0, 0};
  Point normal{0, 0, 0};
};

struct TubePrimitive {
  enum class Kind { Frustum, Ball };
  Kind kind = Kind::Ball;
  Point a{0, 0, 0};     // frustum: the disc centres; ball: a is the centre
  Point b{0, 0, 0};
  double ra = 0, rb = 0;  // radii at a and b (ball: ra)
  Point axis{0, 0, 0};  // frustum: unit vector a -> b
  double length = 0;    // frustum: |b - a|
  std::vector<ClipPlane> clips;
};

// Signed distance from x to the primitive: exact for a frustum (the solid with flat end discs) and
// a ball; with clip planes the larger of that and the planes' distances (the sign is exact, the
// size a lower bound off the cut).
double signed_distance(const TubePrimitive& primitive, const Point& x);

// The primitive's axis-aligned bounding box (lo, hi), mm.
std::array<Point, 2> bounding_box(const TubePrimitive& primitive);

// The frusta and balls of a valid tree. A piece shorter than 1e-9 of its larger radius gets no
// frustum (the balls at its ends cover it). With flat ends each end's plane (through the end point,
// normal along its last piece of nonzero length) cuts the primitives of that branch that reach past
// it, walking inward from the end until a ball lies wholly behind the plane.
std::vector<TubePrimitive> tube_primitives(const CenterlineTree& tree, EndShape ends);

}  // namespace meshloom::centerline::detail
