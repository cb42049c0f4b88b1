#pragma once
// A block face's points as a surface of bilinear quads, parametrized by continuous face index
// coordinates (u, v): point (a, b) of the face sits at (u, v) = (a, b) and inside a quad the surface
// is the bilinear map of its four corners. The 3-D elliptic solver's sliding faces keep their
// points on their initial face this way (a planar face's quads are planar, so the points stay on
// its plane to round-off; a curved face is followed to its chords' sag). Internal to the library.
#include <array>
#include <cstddef>
#include <vector>

namespace meshloom::structured::internal {

class FaceSurface {
 public:
  using Vec3 = std::array<double, 3>;
  // nu x nv points, point (a, b) at points[a * nv + b]; a periodic direction's last row is its
  // first (u wraps with period nu - 1). InputError for fewer than 2 points in a direction (3 if
  // periodic), a size mismatch or non-finite coordinates.
  FaceSurface(std::size_t nu, std::size_t nv, std::vector<Vec3> points, std::array<bool, 2> periodic = {false, false});

  std::size_t nu() const { return n_[0]; }
  std::size_t nv() const { return n_[1]; }
  // The surface point at (u, v); a non-periodic coordinate is clamped to the face.
  Vec3 point(double u, double v) const;
  // Unit normal X_u x X_v of the quad holding (u, v), at (u, v).
  Vec3 normal(double u, double v) const;
  // The foot of the perpendicular from q: the nearest surface point found by descent from the
  // quad holding (u, v), Newton steps inside a quad and a switch to the neighbouring quad while
  // the foot lies on a quad's side and the neighbour is nearer, within `window` quads of the
  // start and clamped to the face's edges. Updates (u, v) (unwrapped in a periodic direction, so
  // they move continuously) and returns the foot.
  Vec3 project(const Vec3& q, double& u, double& v, int window = 3) const;

 private:
  std::array<std::size_t, 2> n_;
  std::array<bool, 2> periodic_;
  std::vector<Vec3> p_;
  long quad(double w, int d) const;  // the (unwrapped) quad index holding coordinate w
  const Vec3& at(long a, long b) const;
  // Nearest point of quad (a, b) to q from local (s, t) in [0, 1]^2: projected Newton with the
  // bounds as active constraints. Returns the squared distance.
  double project_quad(long a, long b, const Vec3& q, double& s, double& t) const;
};

}  // namespace meshloom::structured::internal
