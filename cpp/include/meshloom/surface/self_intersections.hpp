#pragma once
// Self-intersections of a triangle surface: the pairs of triangles that meet anywhere but in the
// edge or vertex they share. Candidate pairs are those whose bounding boxes overlap (CGAL's box
// intersection, a streamed segment tree); each is decided with exact predicates (CGAL's Epick
// kernel), so no tolerance decides a near touch:
// - no shared vertex: the triangles intersect at all (touching counts: a vertex on another
//   triangle is a defect of a vessel surface too);
// - one shared vertex v: the edge opposite v of either triangle meets the other triangle, or, when
//   the two lie in one plane, an edge from v of one points strictly into the other's corner at v;
// - a shared edge: the two lie in one plane on the same side of it (a fold);
// - three shared vertices: the same triangle twice.
// Vertices at the same position count as one (the two sides of a crack touch, they do not cross:
// the open ends' check names cracks). Degenerate triangles (zero area) are left to the
// degenerate-triangle check and never reported.
#include <array>
#include <cstdint>
#include <vector>

#include "meshloom/progress.hpp"

namespace meshloom::surface {

// The pairs (i < j) of triangles that intersect, sorted. InputError for a vertex index out of range
// or a non-finite coordinate.
std::vector<std::array<std::int64_t, 2>> self_intersections(const std::vector<std::array<double, 3>>& points,
                                                           const std::vector<std::array<std::int64_t, 3>>& triangles,
                                                           const ProgressCallback& progress = {});

}  // namespace meshloom::surface
