#pragma once
// The wall points of a slice through a center point (steps 2 and 5 of extract.hpp): the noise
// rule's count of directions, and the radius.
#include <optional>
#include <vector>

#include "centerline/extract/wall.hpp"
#include "meshloom/centerline/tree.hpp"

namespace meshloom::centerline::extraction {

struct Slice {
  Point centre{};
  Point axis{};       // unit normal of the slice's plane
  double radius = 0;  // expected distance of the wall across the axis (mm)
};

// The noise rule: the supporting wall points of the slice at 0.5 to 1.6 radii occupy at least
// min_directions of `sectors` angular sectors around the axis, and no sectors / 2 consecutive
// sectors are empty (no empty half circle).
bool surrounded(const Wall& wall, const Slice& slice, int sectors, int min_directions);

// The radius: supporting wall points at 0.4 to 2 radii, those within 30 % of their median
// distance across the axis, averaged per sector of `sectors` and then over the occupied sectors.
// Nothing when fewer than min_directions sectors are occupied.
std::optional<double> slice_radius(const Wall& wall, const Slice& slice, int sectors, int min_directions);

}  // namespace meshloom::centerline::extraction
