#include "centerline/extract/face_field.hpp"

#include <cmath>

#include "centerline/extract/vec.hpp"

namespace meshloom::centerline::extraction {

namespace {
struct V2 {
  double x, y;
};
double cross2(V2 u, V2 v) { return u.x * v.y - u.y * v.x; }
}  // namespace

bool solve_face_field(const std::array<Point, 3>& corners, const std::array<Point, 3>& vectors, FaceSingularity& out) {
  out = FaceSingularity{};
  const Point ab = corners[1] - corners[0], ac = corners[2] - corners[0];
  const Point normal = ab ^ ac;
  const double twice_area = length(normal), lab = length(ab);
  if (!(twice_area > 1e-12 * ((ab | ab) + (ac | ac))) || !(lab > 0)) return false;
  // Face coordinates: e1 along ab, e2 in the plane, corners q0 = 0, q1 = (lab, 0), q2 = (q2x, q2y > 0).
  const Point e1 = (1.0 / lab) * ab, e2 = ((1.0 / twice_area) * normal) ^ e1;
  const double q1x = lab, q2x = ac | e1, q2y = ac | e2, det_q = q1x * q2y;
  V2 w[3];
  for (int k = 0; k < 3; ++k) w[k] = {vectors[std::size_t(k)] | e1, vectors[std::size_t(k)] | e2};
  // J = W Q^-1 with W = [w1 - w0, w2 - w0] and Q = [q1 - q0, q2 - q0] as columns.
  const double w00 = w[1].x - w[0].x, w10 = w[1].y - w[0].y, w01 = w[2].x - w[0].x, w11 = w[2].y - w[0].y;
  const double j00 = w00 * q2y / det_q, j01 = (w01 * q1x - w00 * q2x) / det_q;
  const double j10 = w10 * q2y / det_q, j11 = (w11 * q1x - w10 * q2x) / det_q;
  const double trace = j00 + j11, det = j00 * j11 - j01 * j10;
  const double frobenius2 = j00 * j00 + j01 * j01 + j10 * j10 + j11 * j11;
  out.isotropy = frobenius2 > 0 ? 2 * det / frobenius2 : 0;
  if (!(frobenius2 > 0) || std::abs(det) <= 1e-12 * frobenius2) return true;  // degenerate
  // The zero: l_k proportional to the cross products of the other two w; they sum to det W.
  const double l0 = cross2(w[1], w[2]), l1 = cross2(w[2], w[0]), l2 = cross2(w[0], w[1]);
  const double sum = l0 + l1 + l2;
  out.barycentric = {l0 / sum, l1 / sum, l2 / sum};
  out.position = out.barycentric[0] * corners[0] + out.barycentric[1] * corners[1] + out.barycentric[2] * corners[2];
  out.inside = out.barycentric[0] >= 0 && out.barycentric[1] >= 0 && out.barycentric[2] >= 0;
  const double half = 0.5 * trace, disc = half * half - det;
  if (disc >= 0) {
    const double root = std::sqrt(disc);
    out.eigenvalues_real = {half - root, half + root};
    out.type = det < 0 ? SingularityType::saddle : SingularityType::node;
  } else {
    const double root = std::sqrt(-disc);
    out.eigenvalues_real = {half, half};
    out.eigenvalues_imag = {-root, root};
    out.type = std::abs(trace) <= 1e-9 * std::sqrt(det) ? SingularityType::centre : SingularityType::focus;
  }
  out.attracting = trace < 0 && out.type != SingularityType::saddle;
  return true;
}

}  // namespace meshloom::centerline::extraction
