#pragma once
// A block edge's points as a polyline in 3-D, parametrized by the continuous edge index t: point a
// of the edge sits at t = a and between two points the curve is their chord. The 3-D elliptic
// solver's sliding edges keep their points on their initial edge this way (a straight edge's
// points stay on its line to round-off; a curved edge is followed to its chords' sag). Internal to
// the library.
#include <array>
#include <cstddef>
#include <vector>

namespace meshloom::structured::internal {

class EdgeCurve {
 public:
  using Vec3 = std::array<double, 3>;
  // n points; a periodic edge (a closed curve) has its last point equal to its first (t wraps with
  // period n - 1). InputError for fewer than 2 points (3 if periodic) or non-finite coordinates.
  explicit EdgeCurve(std::vector<Vec3> points, bool periodic = false);

  std::size_t size() const { return p_.size(); }
  // The curve point at t; a non-periodic t is clamped to [0, n - 1].
  Vec3 point(double t) const;
  // The foot of the perpendicular from q: the nearest curve point found by descent from the chord
  // holding t, moving to a neighbouring chord while the foot lies on the shared point and the
  // neighbour is nearer, within `window` chords of the start and clamped to the ends. Updates t
  // (unwrapped if periodic, so it moves continuously) and returns the foot.
  Vec3 project(const Vec3& q, double& t, int window = 3) const;

 private:
  bool periodic_;
  std::vector<Vec3> p_;
  long chord(double t) const;  // the (unwrapped) chord index holding t
  const Vec3& at(long a) const;
  // Nearest point of chord a to q as its local parameter s in [0, 1]; returns the squared distance.
  double project_chord(long a, const Vec3& q, double& s) const;
};

}  // namespace meshloom::structured::internal
