#include "meshloom/surface/delaunay_2d.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <string>
#include <utility>

#include "meshloom/errors.hpp"

namespace meshloom::surface {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::int64_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
}  // namespace

std::vector<std::array<std::int64_t, 3>> delaunay_2d(const std::vector<std::array<double, 2>>& points) {
  require(points.size() >= 3, "delaunay_2d needs at least 3 points, got " + std::to_string(points.size()));
  require_finite(points.front().data(), 2 * points.size(), "delaunay_2d points");
  std::vector<std::pair<Kernel::Point_2, std::int64_t>> indexed;
  indexed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    indexed.emplace_back(Kernel::Point_2(points[i][0], points[i][1]), std::int64_t(i));
  Delaunay dt(indexed.begin(), indexed.end());
  require(dt.number_of_vertices() == points.size(),
          "delaunay_2d points contain duplicates (" +
              std::to_string(points.size() - dt.number_of_vertices()) + " repeated)");
  std::vector<std::array<std::int64_t, 3>> triangles;
  triangles.reserve(dt.number_of_faces());
  for (auto face = dt.finite_faces_begin(); face != dt.finite_faces_end(); ++face)
    triangles.push_back({face->vertex(0)->info(), face->vertex(1)->info(), face->vertex(2)->info()});
  return triangles;
}

}  // namespace meshloom::surface
