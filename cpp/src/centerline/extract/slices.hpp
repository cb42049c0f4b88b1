#pragma once
// The wall points of a slice through a center point (steps 2 and 5 of extract.hpp): the noise
// rule's count of directions, and the radius.
#include <cstdint>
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

// A wall point of a slice that points at its centre: its index, its distance across the axis (mm)
// and its angular sector.
struct Support {
  std::uint32_t index;
  double distance;
  int sector;
};

// The wall points of the slice at 0.4 to 2 radii that point at its centre, those within 30 % of
// their median distance across the axis: the nearest ring of this vessel, not a neighbour's. Empty
// when fewer than min_directions of `sectors` sectors are occupied or a half circle is empty.
std::vector<Support> slice_support(const Wall& wall, const Slice& slice, int sectors, int min_directions);

// The radius: the support's distances across the axis, averaged per sector and then over the
// occupied sectors (so that unevenly sampled walls weigh each direction alike).
std::optional<double> slice_radius(const std::vector<Support>& support, int sectors);

}  // namespace meshloom::centerline::extraction
