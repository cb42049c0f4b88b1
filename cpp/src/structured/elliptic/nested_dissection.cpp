#include "structured/elliptic/nested_dissection.hpp"

#include <algorithm>
#include <utility>

namespace meshloom::structured::internal {
namespace {

// Boxes of at most this many unknowns are ordered as they come: a dense front of this size
// costs less than the bookkeeping of splitting it further.
constexpr std::size_t leaf_size = 64;

void dissect(const std::vector<std::pair<long, long>>& position, std::vector<long> ids, std::vector<long>& order) {
  if (ids.size() <= leaf_size) {
    order.insert(order.end(), ids.begin(), ids.end());
    return;
  }
  long i0 = position[ids[0]].first, i1 = i0, j0 = position[ids[0]].second, j1 = j0;
  for (long k : ids) {
    i0 = std::min(i0, position[k].first);
    i1 = std::max(i1, position[k].first);
    j0 = std::min(j0, position[k].second);
    j1 = std::max(j1, position[k].second);
  }
  const bool along_i = i1 - i0 >= j1 - j0;
  const long mid = along_i ? (i0 + i1) / 2 : (j0 + j1) / 2;
  std::vector<long> low, high, separator;
  for (long k : ids) {
    const long c = along_i ? position[k].first : position[k].second;
    (c < mid ? low : c > mid ? high : separator).push_back(k);
  }
  ids.clear();
  ids.shrink_to_fit();
  dissect(position, std::move(low), order);
  dissect(position, std::move(high), order);
  order.insert(order.end(), separator.begin(), separator.end());
}

}  // namespace

std::vector<long> nested_dissection(const std::vector<std::pair<long, long>>& position, const std::vector<char>& first) {
  std::vector<long> rest, last, order;
  order.reserve(position.size());
  for (long k = 0; k < long(position.size()); ++k) (first[std::size_t(k)] ? last : rest).push_back(k);
  dissect(position, std::move(rest), order);
  order.insert(order.end(), last.begin(), last.end());
  return order;
}

}  // namespace meshloom::structured::internal
