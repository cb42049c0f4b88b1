// Centerlines from boundary points with inward vectors (chapter 7.3.2): the stages of
// meshloom/centerline/extract.hpp, one private file each under centerline/extract/.
#include "meshloom/centerline/extract.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "centerline/extract/face_field.hpp"
#include "centerline/extract/graph.hpp"
#include "centerline/extract/lines.hpp"
#include "centerline/extract/point_grid.hpp"
#include "centerline/extract/slices.hpp"
#include "centerline/extract/tetrahedra.hpp"
#include "centerline/extract/vec.hpp"
#include "centerline/extract/wall.hpp"
#include "internal/format.hpp"
#include "internal/parallel.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::centerline {

namespace {

using namespace extraction;
using internal::fmt;

constexpr std::size_t kMinPoints = 20;
constexpr double kUnitTolerance = 1e-3;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void check_options(const ExtractOptions& o) {
  auto within = [](double v, double lo, double hi, bool open_lo, bool open_hi, const std::string& what) {
    const bool ok = std::isfinite(v) && (open_lo ? v > lo : v >= lo) && (open_hi ? v < hi : v <= hi);
    require(ok, "extract_centerlines: " + what + " must be in " + (open_lo ? "(" : "[") + fmt(lo) + ", " + fmt(hi) +
                    (open_hi ? ")" : "]") + ", got " + fmt(v));
  };
  const double inf = std::numeric_limits<double>::max();
  within(o.cross_section_threshold, 0, 1, true, false, "cross_section_threshold");
  within(o.min_isotropy, 0, 1, true, false, "min_isotropy");
  within(o.max_vector_angle, 0, 90, true, true, "max_vector_angle (degrees)");
  within(o.gap_angle, 0, 90, true, true, "gap_angle (degrees)");
  within(o.gap_distance, 0, inf, true, false, "gap_distance (radii)");
  within(o.spur_length, 0, inf, false, false, "spur_length (radii)");
  within(o.smoothing, 0, inf, false, false, "smoothing (radii)");
  within(o.max_shift, 0, inf, false, false, "max_shift (radii)");
  within(o.slice_thickness, 0, inf, false, false, "slice_thickness (mm)");
  within(o.spacing, 0, inf, false, false, "spacing (mm)");
  require(o.sectors >= 4 && o.sectors <= 32, "extract_centerlines: sectors must be in 4..32, got " + std::to_string(o.sectors));
  require(o.min_directions >= 1 && o.min_directions <= o.sectors,
          "extract_centerlines: min_directions must be in 1..sectors (" + std::to_string(o.sectors) + "), got " +
              std::to_string(o.min_directions));
}

void check_input(const std::vector<Point>& points, const std::vector<Point>& inward, const ExtractOptions& options) {
  require(points.size() >= kMinPoints, "extract_centerlines needs at least " + std::to_string(kMinPoints) +
                                           " boundary points, got " + std::to_string(points.size()));
  require(inward.size() == points.size(), "extract_centerlines: " + std::to_string(points.size()) + " points but " +
                                              std::to_string(inward.size()) + " vectors");
  require(points.size() < std::size_t(std::numeric_limits<std::int32_t>::max()),
          "extract_centerlines: more than 2^31 points");
  require_finite(points.front().data(), 3 * points.size(), "the boundary points");
  require_finite(inward.front().data(), 3 * inward.size(), "the inward vectors");
  for (std::size_t i = 0; i < inward.size(); ++i) {
    const double l = length(inward[i]);
    require(std::abs(l - 1) <= kUnitTolerance, "extract_centerlines: inward vector " + std::to_string(i) +
                                                   " has length " + fmt(l) + ", not 1 (normalize the vectors)");
  }
  check_options(options);
  if (options.root) {
    const Point& r = *options.root;
    require_finite(r.data(), 3, "the root point");
    Point lo = points.front(), hi = points.front();
    for (const Point& p : points)
      for (std::size_t a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], p[a]);
        hi[a] = std::max(hi[a], p[a]);
      }
    Point outside{0, 0, 0};
    for (std::size_t a = 0; a < 3; ++a) outside[a] = std::max({lo[a] - r[a], 0.0, r[a] - hi[a]});
    const double diagonal = distance(lo, hi);
    require(length(outside) <= diagonal, "extract_centerlines: the root point is " + fmt(length(outside)) +
                                             " mm outside the points' bounding box (diagonal " + fmt(diagonal) +
                                             " mm): wrong units or coordinates?");
  }
}

}  // namespace

FaceSingularity face_singularity(const std::array<Point, 3>& corners, const std::array<Point, 3>& vectors) {
  require_finite(corners[0].data(), 3, "face corner 0");
  require_finite(corners[1].data(), 3, "face corner 1");
  require_finite(corners[2].data(), 3, "face corner 2");
  for (std::size_t k = 0; k < 3; ++k) require_finite(vectors[k].data(), 3, "face vector " + std::to_string(k));
  FaceSingularity out;
  require(solve_face_field(corners, vectors, out), "face_singularity: the face has (nearly) zero area");
  return out;
}

ExtractResult extract_centerlines(const std::vector<Point>& points, const std::vector<Point>& inward,
                                  const ExtractOptions& options, const ProgressCallback& progress) {
  const auto started = std::chrono::steady_clock::now();
  check_input(points, inward, options);
  ExtractResult result;
  ExtractStats& st = result.stats;
  st.points = points.size();

  // Step 1: the wall test, then tetrahedra, inside test, cross-section faces and their zeros.
  const double spacing = median_spacing(points);
  require(spacing > 0, "extract_centerlines: the points have no near neighbours (all in one place?)");
  st.point_spacing = spacing;
  const PointGrid grid(points, kWallReach * spacing);
  const WallTest wall_points = wall_test(points, inward, grid, spacing, progress);
  const std::vector<char>& use = wall_points.keep;
  st.outliers_removed = std::size_t(std::count(use.begin(), use.end(), 0));
  // When nothing is found, say so if the wall curves away from the vectors at most points.
  const std::size_t votes = wall_points.curving_towards + wall_points.curving_away;
  const std::string outward = 2 * wall_points.curving_away > votes && votes > 0
                                  ? "; the wall curves away from the vectors at " +
                                        std::to_string(100 * wall_points.curving_away / votes) +
                                        " % of the points: outward normals need negating"
                                  : "";
  if (points.size() - st.outliers_removed < kMinPoints)
    throw MeshingError("centerlines: only " + std::to_string(points.size() - st.outliers_removed) + " of the " +
                       std::to_string(points.size()) + " points pass the wall test (vectors that agree with their "
                       "neighbours along the wall); are the vectors normals of the wall?" + outward);
  st.seconds_wall = seconds_since(started);
  FaceScan scan = scan_faces(points, inward, use, options, st, progress);
  if (st.inside_tetrahedra == 0)
    throw MeshingError("centerlines: no tetrahedron lies inside the vessel (of " + std::to_string(st.tetrahedra) +
                       "): the vectors must point into the vessel; outward normals need negating");
  if (st.cross_section_faces == 0)
    throw MeshingError("centerlines: no face of the " + std::to_string(st.inside_tetrahedra) +
                       " inside tetrahedra is a cross-section (|n . v| < cross_section_threshold = " +
                       fmt(options.cross_section_threshold) + " at its corners)" + outward);
  if (st.singular_faces == 0)
    throw MeshingError("centerlines: none of the " + std::to_string(st.cross_section_faces) +
                       " cross-section faces holds an attracting node or focus of the vector field with isotropy >= "
                       "min_isotropy = " + fmt(options.min_isotropy) + outward);

  // Step 2, the noise rule's slice part.
  auto stage = std::chrono::steady_clock::now();
  const double half = options.slice_thickness > 0 ? options.slice_thickness : 0.75 * spacing;
  const Wall wall{points, inward, grid, half, std::cos(options.max_vector_angle * M_PI / 180)};
  std::vector<char> keep(scan.centers.size(), 0);
  {
    Progress noise(progress, "centerlines: noise rule", scan.centers.size());
    internal::parallel_for(scan.centers.size(), [&](std::size_t i) {
      const CenterPoint& c = scan.centers[i];
      keep[i] = surrounded(wall, Slice{c.position, c.normal, c.radius}, options.sectors, options.min_directions);
    }, noise);
  }
  std::vector<GraphNode> nodes;
  for (std::size_t i = 0; i < scan.centers.size(); ++i)
    if (keep[i]) nodes.push_back({scan.centers[i].position, scan.centers[i].radius, scan.centers[i].cells});
  st.center_points = nodes.size();
  st.noise_rejected += scan.centers.size() - nodes.size();
  std::vector<CenterPoint>().swap(scan.centers);
  if (nodes.empty())
    throw MeshingError("centerlines: the noise rule rejected all " + std::to_string(st.noise_rejected) +
                       " center points (wall points pointing at them from fewer than " +
                       std::to_string(options.min_directions) + " directions)" + outward);
  st.seconds_noise = seconds_since(stage);

  // Step 3: the line graph.
  stage = std::chrono::steady_clock::now();
  const RawTree raw = build_tree(nodes, options, st);
  st.seconds_graph = seconds_since(stage);

  // Steps 4-5: smoothing, resampling, radii; then the tree with shared branch points.
  stage = std::chrono::steady_clock::now();
  const double step = options.spacing > 0 ? options.spacing : spacing;
  const auto lines = finish_lines(raw, wall, step, options, progress);
  CenterlineTree& tree = result.tree;
  for (std::size_t b = 0; b < lines.size(); ++b) {
    const std::int64_t parent = raw.branches[b].parent;
    std::vector<std::int64_t> run;
    for (std::size_t k = 0; k < lines[b].points.size(); ++k) {
      if (k == 0 && parent >= 0) {
        run.push_back(tree.branches[std::size_t(parent)].back());
        continue;
      }
      run.push_back(std::int64_t(tree.points.size()));
      tree.points.push_back(lines[b].points[k]);
      tree.radius.push_back(lines[b].radius[k]);
    }
    tree.branches.push_back(std::move(run));
    tree.parent.push_back(parent);
  }
  st.seconds_lines = seconds_since(stage);
  validate(tree);
  st.seconds_total = seconds_since(started);
  return result;
}

}  // namespace meshloom::centerline
