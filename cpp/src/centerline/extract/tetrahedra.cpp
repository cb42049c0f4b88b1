#include "centerline/extract/tetrahedra.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "centerline/extract/face_field.hpp"
#include "centerline/extract/vec.hpp"
#include "meshloom/errors.hpp"

namespace meshloom::centerline::extraction {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<std::int32_t, Kernel>;
using CellBase = CGAL::Triangulation_cell_base_with_info_3<std::int32_t, Kernel,
                                                           CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The inside test of step 1 on the corners sorted by index (so that rounding does not depend on
// CGAL's vertex order): every corner's vector points to the circumcentre's side of it. A flat
// tetrahedron without a finite circumcentre is outside.
bool inside_tetrahedron(std::array<std::int32_t, 4> v, const std::vector<Point>& points, const std::vector<Point>& inward) {
  std::sort(v.begin(), v.end());
  const Point& p0 = points[std::size_t(v[0])];
  const Point a = points[std::size_t(v[1])] - p0, b = points[std::size_t(v[2])] - p0, c = points[std::size_t(v[3])] - p0;
  const Point bc = b ^ c, ca = c ^ a, ab = a ^ b;
  const double det = a | bc;
  const double scale = (a | a) * std::sqrt((b | b) * (c | c));
  if (!(std::abs(det) > 1e-12 * scale)) return false;
  // The circumcentre relative to p0: (|a|^2 (b x c) + |b|^2 (c x a) + |c|^2 (a x b)) / (2 det).
  const Point centre = p0 + (0.5 / det) * ((a | a) * bc + (b | b) * ca + (c | c) * ab);
  for (std::int32_t k : v)
    if (!(((centre - points[std::size_t(k)]) | inward[std::size_t(k)]) > 0)) return false;
  return true;
}

}  // namespace

FaceScan scan_faces(const std::vector<Point>& input_points, const std::vector<Point>& input_inward,
                    const std::vector<char>& use, const ExtractOptions& options, ExtractStats& stats,
                    const ProgressCallback& callback) {
  FaceScan scan;
  auto started = std::chrono::steady_clock::now();
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < input_points.size(); ++i)
    if (use[i]) order.push_back(i);
  const std::size_t n = order.size();
  // Spatially sorted insertion (as CGAL's range insert does), point by point so that progress
  // and cancellation reach the longest stage. The points are renumbered in that order, so that
  // the passes over the tetrahedra read nearby points from nearby memory.
  std::vector<Kernel::Point_3> cgal_points;
  cgal_points.reserve(input_points.size());
  for (const Point& p : input_points) cgal_points.emplace_back(p[0], p[1], p[2]);
  using SortTraits = CGAL::Spatial_sort_traits_adapter_3<Kernel, CGAL::Pointer_property_map<Kernel::Point_3>::type>;
  CGAL::spatial_sort(order.begin(), order.end(), SortTraits(CGAL::make_property_map(cgal_points)));
  std::vector<Point> points(n), inward(n);
  for (std::size_t k = 0; k < n; ++k) {
    points[k] = input_points[order[k]];
    inward[k] = input_inward[order[k]];
  }
  std::vector<Kernel::Point_3> sorted(n);
  for (std::size_t k = 0; k < n; ++k) sorted[k] = cgal_points[order[k]];
  cgal_points.swap(sorted);
  std::vector<Kernel::Point_3>().swap(sorted);
  Delaunay dt;
  {
    Progress progress(callback, "centerlines: tetrahedra", n);
    Delaunay::Vertex_handle hint;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t before = dt.number_of_vertices();
      const auto vertex = dt.insert(cgal_points[k], hint);
      if (dt.number_of_vertices() > before) vertex->info() = std::int32_t(k);
      else ++stats.duplicate_points;
      hint = vertex;
      progress.update(k + 1);
    }
    progress.finish();
  }
  std::vector<Kernel::Point_3>().swap(cgal_points);
  require(dt.dimension() == 3, "the points that pass the wall test span no volume (their Delaunay triangulation "
                               "has dimension " + std::to_string(dt.dimension()) + "): they lie on one plane or line");
  stats.seconds_delaunay = seconds_since(started);
  started = std::chrono::steady_clock::now();

  Progress progress(callback, "centerlines: faces", 2 * dt.number_of_finite_cells());
  std::size_t done = 0;
  // Inside test per tetrahedron (its info: an index if inside, -1 outside).
  for (auto cell = dt.finite_cells_begin(); cell != dt.finite_cells_end(); ++cell) {
    std::array<std::int32_t, 4> v;
    for (int k = 0; k < 4; ++k) v[std::size_t(k)] = cell->vertex(k)->info();
    const bool in = inside_tetrahedron(v, points, inward);
    cell->info() = in ? std::int32_t(stats.inside_tetrahedra++) : -1;
    ++stats.tetrahedra;
    progress.update(++done);
  }

  // Faces of inside tetrahedra: the cross-section test, the field's zero and its type, and the
  // first part of the noise rule (each corner's vector points at the zero).
  const double cos_vector = std::cos(options.max_vector_angle * M_PI / 180);
  std::size_t facets = 0;  // about twice the cells: the last quarter of the stage's progress
  for (auto facet = dt.finite_facets_begin(); facet != dt.finite_facets_end(); ++facet) {
    progress.update(done + ++facets / 2);
    const auto cell = facet->first;
    const auto mirror = cell->neighbor(facet->second);
    const std::int32_t c0 = dt.is_infinite(cell) ? -1 : cell->info(), c1 = dt.is_infinite(mirror) ? -1 : mirror->info();
    if (c0 < 0 && c1 < 0) continue;
    ++stats.faces;
    std::array<std::int32_t, 3> ids;
    for (int k = 0, m = 0; k < 4; ++k)
      if (k != facet->second) ids[std::size_t(m++)] = cell->vertex(k)->info();
    std::sort(ids.begin(), ids.end());
    std::array<Point, 3> corners, vectors;
    for (int k = 0; k < 3; ++k) {
      corners[std::size_t(k)] = points[std::size_t(ids[std::size_t(k)])];
      vectors[std::size_t(k)] = inward[std::size_t(ids[std::size_t(k)])];
    }
    const Point normal = unit((corners[1] - corners[0]) ^ (corners[2] - corners[0]));
    bool cross_section = length(normal) > 0;
    for (int k = 0; k < 3 && cross_section; ++k)
      cross_section = std::abs(normal | vectors[std::size_t(k)]) < options.cross_section_threshold;
    if (!cross_section) continue;
    ++stats.cross_section_faces;
    FaceSingularity zero;
    if (!solve_face_field(corners, vectors, zero)) continue;
    const auto& l = zero.barycentric;
    const bool in_face = l[0] >= -kInFaceTolerance && l[1] >= -kInFaceTolerance && l[2] >= -kInFaceTolerance;
    if (!in_face || !zero.attracting || (zero.type != SingularityType::node && zero.type != SingularityType::focus) ||
        zero.isotropy < options.min_isotropy)
      continue;
    ++stats.singular_faces;
    CenterPoint centre;
    centre.position = zero.position;
    centre.normal = normal;
    centre.corners = ids;
    centre.cells = {std::min(c0, c1), std::max(c0, c1)};
    bool pointed_at = true;
    for (int k = 0; k < 3; ++k) {
      const Point to = zero.position - corners[std::size_t(k)];
      pointed_at = pointed_at && (unit(to) | vectors[std::size_t(k)]) >= cos_vector;
      centre.radius += length(across(to, normal)) / 3;
    }
    if (!pointed_at) {
      ++stats.noise_rejected;
      continue;
    }
    scan.centers.push_back(centre);
  }
  progress.finish();
  std::sort(scan.centers.begin(), scan.centers.end(),
            [](const CenterPoint& a, const CenterPoint& b) { return a.corners < b.corners; });
  stats.seconds_faces = seconds_since(started);
  return scan;
}

}  // namespace meshloom::centerline::extraction
