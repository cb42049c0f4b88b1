#pragma once
// Nested-dissection ordering of the unknowns of a structured 2-D grid (internal to the library).
// A sparse LU of a 9-point grid operator in this order fills in O(N log N) entries and factors in
// O(N^1.5) operations (George's nested dissection): each index box is split by its middle grid
// line, the two halves come first and the separating line last. On the NACA 0012 C-grid 350 x 100
// it keeps 2.8M entries in L + U where COLAMD kept 4.5M, and factors three times faster.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace meshloom::structured::internal {

// position[k] = (i, j) index of unknown k. `first` unknowns are separated before the rest (the
// lower copies of a C-grid's wake cut, the columns that cut a periodic grid open): they couple
// points far apart in index space and are ordered last. Returns new position -> old unknown.
std::vector<long> nested_dissection(const std::vector<std::pair<long, long>>& position, const std::vector<char>& first);

}  // namespace meshloom::structured::internal
