#include "meshloom/centerline/reconstruct.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "centerline/blockwise_contour.hpp"
#include "centerline/tube_primitives.hpp"
#include "internal/format.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::centerline {
namespace {

using internal::fmt;

constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kBlockCells = 64;

double distance(const Point& p, const Point& q) {
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

double degrees_between(const Point& u, const Point& v) {
  const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double cross = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  const double dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  if (cross == 0 && dot == 0) return std::numeric_limits<double>::quiet_NaN();  // a zero vector
  return std::atan2(cross, dot) * 180.0 / kPi;
}

// The moments of a polyline (points P[walk(k)], k = 0 .. count - 1) over the arc-length window
// [a, b]: its length there, the integrals of x and x x^T and of the radius (linear on every piece),
// and its points at a and at b; x relative to its first point (no cancellation far from the origin).
struct WindowMoments {
  double length = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  double radius = 0;
  Eigen::Vector3d at_begin = Eigen::Vector3d::Zero(), at_end = Eigen::Vector3d::Zero();
};

template <class Walk>
WindowMoments window_moments(const CenterlineTree& tree, std::size_t count, const Walk& walk, double a, double b) {
  WindowMoments m;
  const auto& origin = tree.points[std::size_t(walk(0))];
  auto point = [&](std::size_t k) {
    const auto& p = tree.points[std::size_t(walk(k))];
    return Eigen::Vector3d(p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]);
  };
  auto radius = [&](std::size_t k) { return tree.radius[std::size_t(walk(k))]; };
  m.at_begin = m.at_end = point(0);
  double s = 0;
  for (std::size_t k = 0; k + 1 < count; ++k) {
    const Eigen::Vector3d p = point(k), q = point(k + 1);
    const double h = (q - p).norm();
    const double lo = std::max(a, s), hi = std::min(b, s + h);
    if (h > 0 && hi > lo) {
      const double t0 = (lo - s) / h, t1 = (hi - s) / h;
      const Eigen::Vector3d u = p + t0 * (q - p), v = p + t1 * (q - p), d = v - u;
      const double len = hi - lo;
      if (m.length == 0) m.at_begin = u;
      m.at_end = v;
      // x(t) = u + t d on t in [0, 1]: the integral of x is (u + v) / 2, of x x^T it is
      // u u^T + (u d^T + d u^T) / 2 + d d^T / 3 (each times the length).
      m.length += len;
      m.first += len * 0.5 * (u + v);
      m.second += len * (u * u.transpose() + 0.5 * (u * d.transpose() + d * u.transpose()) + d * d.transpose() / 3.0);
      const double ru = radius(k) + t0 * (radius(k + 1) - radius(k)), rv = radius(k) + t1 * (radius(k + 1) - radius(k));
      m.radius += len * 0.5 * (ru + rv);
    }
    s += h;
    if (s >= b) break;
  }
  return m;
}

double branch_length(const CenterlineTree& tree, const std::vector<std::int64_t>& run) {
  double length = 0;
  for (std::size_t k = 0; k + 1 < run.size(); ++k)
    length += distance(tree.points[std::size_t(run[k])], tree.points[std::size_t(run[k + 1])]);
  return length;
}

// The direction of `branch` at its branch point: its points walked from the branch point
// (`from_end`: the parent, walked backward from its last point).
BranchDirection fit_direction(const CenterlineTree& tree, std::int64_t branch, bool from_end, double a, double b) {
  const auto& run = tree.branches[std::size_t(branch)];
  const std::size_t m = run.size();
  BranchDirection out;
  out.branch = branch;
  const double length = branch_length(tree, run);
  if (length < b) {
    out.shortened = true;
    a *= length / b;
    b = length;
  }
  out.fit_begin = a, out.fit_end = b;
  auto walk = [&](std::size_t k) { return run[from_end ? m - 1 - k : k]; };
  const WindowMoments w = window_moments(tree, m, walk, a, b);
  if (!(w.length > 0)) {
    out.radius = tree.radius[std::size_t(walk(0))];
    return out;  // direction (0, 0, 0): a branch of length 0
  }
  const Eigen::Vector3d centroid = w.first / w.length;
  const Eigen::Matrix3d covariance = w.second / w.length - centroid * centroid.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Eigen::Vector3d d = eigen.eigenvectors().col(2);  // the largest eigenvalue's: the fitted line
  const Eigen::Vector3d chord = w.at_end - w.at_begin;  // away from the branch point
  if (d.dot(chord) < 0) d = -d;
  if (from_end) d = -d;  // the parent arrives at the branch point
  d.normalize();
  out.direction = {d[0], d[1], d[2]};
  out.radius = w.radius / w.length;
  return out;
}

void check_options(const BranchFitOptions& o) {
  require(std::isfinite(o.fit_from) && o.fit_from >= 0,
          "branch_point_angles: fit_from must be finite and >= 0 (radii), got " + fmt(o.fit_from));
  require(std::isfinite(o.fit_to) && o.fit_to > o.fit_from,
          "branch_point_angles: fit_to must be finite and larger than fit_from (" + fmt(o.fit_from) + " radii), got " +
              fmt(o.fit_to));
}

}  // namespace

std::vector<Segment> segment_table(const CenterlineTree& tree) {
  validate(tree);
  std::vector<Segment> out;
  for (std::size_t b = 0; b < tree.branches.size(); ++b) {
    const auto& run = tree.branches[b];
    Segment s;
    s.branch = std::int64_t(b);
    s.parent = tree.parent[b];
    s.first_point = run.front(), s.last_point = run.back();
    s.points = run.size();
    s.min_radius = std::numeric_limits<double>::infinity(), s.max_radius = 0;
    double radius_sum = 0, radius_integral = 0;
    for (std::size_t k = 0; k < run.size(); ++k) {
      const double r = tree.radius[std::size_t(run[k])];
      s.min_radius = std::min(s.min_radius, r), s.max_radius = std::max(s.max_radius, r);
      radius_sum += r;
      if (k + 1 == run.size()) break;
      const double r2 = tree.radius[std::size_t(run[k + 1])];
      const double h = distance(tree.points[std::size_t(run[k])], tree.points[std::size_t(run[k + 1])]);
      s.length += h;
      radius_integral += h * 0.5 * (r + r2);
      s.volume += kPi * h * (r * r + r * r2 + r2 * r2) / 3.0;
      s.lateral_area += kPi * (r + r2) * std::hypot(h, r - r2);
    }
    s.chord = distance(tree.points[std::size_t(run.front())], tree.points[std::size_t(run.back())]);
    s.tortuosity = s.chord > 0 ? s.length / s.chord : std::numeric_limits<double>::infinity();
    s.mean_radius = s.length > 0 ? radius_integral / s.length : radius_sum / double(run.size());
    out.push_back(s);
  }
  return out;
}

std::vector<BranchPointAngles> branch_point_angles(const CenterlineTree& tree, const BranchFitOptions& options) {
  validate(tree);
  check_options(options);
  std::vector<BranchPointAngles> out;
  for (const auto& bp : branch_points(tree)) {
    BranchPointAngles r;
    r.point = bp.point;
    r.position = tree.points[std::size_t(bp.point)];
    r.radius = tree.radius[std::size_t(bp.point)];
    r.fit_from = options.fit_from * r.radius, r.fit_to = options.fit_to * r.radius;
    r.parent = fit_direction(tree, bp.parent, true, r.fit_from, r.fit_to);
    for (auto d : bp.daughters) {
      r.daughters.push_back(fit_direction(tree, d, false, r.fit_from, r.fit_to));
      r.parent_angles.push_back(degrees_between(r.parent.direction, r.daughters.back().direction));
    }
    for (std::size_t i = 0; i < r.daughters.size(); ++i)
      for (std::size_t j = i + 1; j < r.daughters.size(); ++j)
        r.daughter_angles.push_back({i, j, degrees_between(r.daughters[i].direction, r.daughters[j].direction)});
    out.push_back(std::move(r));
  }
  return out;
}

Reconstruction reconstruct_tree(const CenterlineTree& tree, const ReconstructOptions& options,
                                const ProgressCallback& progress) {
  validate(tree);
  const double smallest = *std::min_element(tree.radius.begin(), tree.radius.end());
  require(std::isfinite(options.resolution) && options.resolution >= 0,
          "reconstruct_tree: resolution must be finite and >= 0 (0: the smallest radius / 4), got " +
              fmt(options.resolution));
  require(options.resolution <= smallest,
          "reconstruct_tree: resolution " + fmt(options.resolution) + " mm is coarser than the smallest radius " +
              fmt(smallest) + " mm, which would lose the thinnest vessels");
  require(std::isfinite(options.max_evaluations) && options.max_evaluations > 0,
          "reconstruct_tree: max_evaluations must be positive, got " + fmt(options.max_evaluations));
  require(options.ends == EndShape::Flat || options.ends == EndShape::Round, "reconstruct_tree: unknown end shape");
  Reconstruction out;
  const double h = options.resolution > 0 ? options.resolution : smallest / 4.0;
  out.resolution = h;

  const auto primitives = detail::tube_primitives(tree, options.ends);
  require(!primitives.empty(), "reconstruct_tree: the tree has length 0, so with flat ends it encloses nothing "
                               "(round ends give the balls at its points)");
  // The lattice: the primitives' boxes with three cells to spare, so its outer layer is outside.
  std::vector<std::array<Point, 2>> boxes;
  Point lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& p : primitives) {
    boxes.push_back(detail::bounding_box(p));
    for (int a = 0; a < 3; ++a)
      lo[a] = std::min(lo[a], boxes.back()[0][a]), hi[a] = std::max(hi[a], boxes.back()[1][a]);
  }
  detail::Lattice lattice;
  lattice.spacing = h;
  for (int a = 0; a < 3; ++a) {
    lattice.origin[a] = lo[a] - 3 * h;
    const double cells = std::ceil((hi[a] - lo[a]) / h) + 6;
    // (2^26 cells a side keeps the blocks' numbers, 2^20 a side, within 64 bits)
    require(cells <= double(1 << 26), "reconstruct_tree: the tree spans " + fmt(cells) + " lattice cells along axis " +
                                          std::to_string(a) + " at resolution " + fmt(h) + " mm, more than 2^26");
    lattice.size[a] = std::int64_t(cells) + 1;
  }
  // Each primitive is evaluated over its box grown by two cells: every lattice point within two
  // cells of the surface gets its exact value, and every lattice edge (at most sqrt(3) cells
  // long) with an inside end has its other end there too, so clamping the rest to -2 cells changes
  // no vertex.
  const double band = 2 * h;
  std::vector<detail::LatticeBox> item_boxes;
  double evaluations = 0;
  for (const auto& box : boxes) {
    detail::LatticeBox b;
    double samples = 1;
    for (int a = 0; a < 3; ++a) {
      const double from = (box[0][a] - band - lattice.origin[a]) / h, to = (box[1][a] + band - lattice.origin[a]) / h;
      b.lo[a] = std::max<std::int64_t>(0, std::int64_t(std::floor(from)));
      b.hi[a] = std::min<std::int64_t>(lattice.size[a] - 1, std::int64_t(std::ceil(to)));
      samples *= double(b.hi[a] - b.lo[a] + 1);
    }
    evaluations += samples;
    item_boxes.push_back(b);
  }
  out.evaluations = evaluations;
  require(evaluations <= options.max_evaluations,
          "reconstruct_tree: the tree needs " + fmt(evaluations) + " evaluations at resolution " + fmt(h) +
              " mm, more than max_evaluations = " + fmt(options.max_evaluations) +
              ": choose a coarser resolution (up to the smallest radius, " + fmt(smallest) +
              " mm) or raise max_evaluations");

  // The field is the depth inside the union (minus the signed distance), clamped to +-2 cells: a
  // point deeper than that inside stays inside whatever else covers it, so it is not evaluated again.
  const float fband = float(band);
  auto fill = [&](const detail::LatticeBox& block, const std::vector<std::size_t>& items, float* values) {
    const std::int64_t sx = block.hi[0] - block.lo[0] + 1, sy = block.hi[1] - block.lo[1] + 1;
    for (auto item : items) {
      const auto& prim = primitives[item];
      const auto& box = item_boxes[item];
      detail::LatticeIndex from, to;
      for (int a = 0; a < 3; ++a) from[a] = std::max(box.lo[a], block.lo[a]), to[a] = std::min(box.hi[a], block.hi[a]);
      for (std::int64_t k = from[2]; k <= to[2]; ++k)
        for (std::int64_t j = from[1]; j <= to[1]; ++j) {
          float* row = values + ((k - block.lo[2]) * sy + (j - block.lo[1])) * sx;
          const double y = lattice.origin[1] + h * double(j), z = lattice.origin[2] + h * double(k);
          for (std::int64_t i = from[0]; i <= to[0]; ++i) {
            float& value = row[i - block.lo[0]];
            if (value >= fband) continue;
            const double depth = -detail::signed_distance(prim, {lattice.origin[0] + h * double(i), y, z});
            value = std::max(value, float(std::min(depth, band)));
          }
        }
    }
  };
  auto contoured = detail::contour_blockwise(lattice, item_boxes, -fband, fill, kBlockCells, progress);
  out.surface = std::move(contoured.surface);
  out.blocks = contoured.blocks;
  const auto& P = out.surface.points;
  for (const auto& t : out.surface.triangles) {
    const auto &a = P[std::size_t(t[0])], &b = P[std::size_t(t[1])], &c = P[std::size_t(t[2])];
    const Eigen::Vector3d u(b[0] - a[0], b[1] - a[1], b[2] - a[2]), v(c[0] - a[0], c[1] - a[1], c[2] - a[2]);
    out.area += 0.5 * u.cross(v).norm();
    // The enclosed volume by the divergence theorem, about the lattice origin (fewer cancelling digits).
    const Eigen::Vector3d pa(a[0] - lattice.origin[0], a[1] - lattice.origin[1], a[2] - lattice.origin[2]);
    const Eigen::Vector3d pb = pa + u, pc = pa + v;
    out.volume += pa.dot(pb.cross(pc)) / 6.0;
  }
  return out;
}

}  // namespace meshloom::centerline
