#include "centerline/extract/slices.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "centerline/extract/vec.hpp"

namespace meshloom::centerline::extraction {

namespace {

// Two unit vectors across the unit vector `axis`, and perpendicular to each other.
void plane_basis(const Point& axis, Point& u, Point& w) {
  const int least = std::abs(axis[0]) <= std::abs(axis[1]) && std::abs(axis[0]) <= std::abs(axis[2]) ? 0
                    : std::abs(axis[1]) <= std::abs(axis[2])                                         ? 1
                                                                                                      : 2;
  Point pick{0, 0, 0};
  pick[std::size_t(least)] = 1;
  u = unit(across(pick, axis));
  w = axis ^ u;
}

// Calls visit(index, distance across the axis, sector) for each wall point of the slice at `near`
// to `far` radii whose vector points at the centre.
template <class Visit>
void visit_support(const Wall& wall, const Slice& s, double near, double far, int sectors, Visit&& visit) {
  Point u, w;
  plane_basis(s.axis, u, w);
  const double lo = near * s.radius, hi = far * s.radius;
  wall.grid.visit_slab(s.centre, s.axis, hi, wall.half_thickness, [&](std::uint32_t i) {
    const Point d = wall.points[i] - s.centre;
    const double along = d | s.axis;
    if (std::abs(along) > wall.half_thickness) return;
    const Point side = d - along * s.axis;
    const double rho = length(side);
    if (rho < lo || rho > hi) return;
    if (-(d | wall.inward[i]) < wall.cos_angle * length(d)) return;  // does not point at the centre
    const double angle = std::atan2(side | w, side | u);             // -pi..pi
    const int sector = std::min(sectors - 1, int((angle + M_PI) / (2 * M_PI) * sectors));
    visit(i, rho, sector);
  });
}

// Whether `occupied` has at least `least` sectors and no empty run of sectors / 2.
bool surround_mask(std::uint64_t occupied, int sectors, int least) {
  int count = 0, run = 0, longest = 0;
  for (int k = 0; k < sectors; ++k) count += int((occupied >> k) & 1u);
  if (count < least || count == 0) return false;
  for (int k = 0; k < 2 * sectors; ++k) {  // twice round: runs that wrap
    run = ((occupied >> (k % sectors)) & 1u) ? 0 : run + 1;
    longest = std::max(longest, run);
  }
  return longest < (sectors + 1) / 2;
}

}  // namespace

bool surrounded(const Wall& wall, const Slice& slice, int sectors, int min_directions) {
  std::uint64_t occupied = 0;
  visit_support(wall, slice, 0.5, 1.6, sectors,
                [&](std::uint32_t, double, int sector) { occupied |= std::uint64_t(1) << sector; });
  return surround_mask(occupied, sectors, min_directions);
}

std::vector<Support> slice_support(const Wall& wall, const Slice& slice, int sectors, int min_directions) {
  std::vector<Support> support;
  visit_support(wall, slice, 0.4, 2.0, sectors,
                [&](std::uint32_t i, double rho, int sector) { support.push_back({i, rho, sector}); });
  if (support.empty()) return support;
  std::vector<double> rhos(support.size());
  for (std::size_t k = 0; k < support.size(); ++k) rhos[k] = support[k].distance;
  const double median = median_of(std::move(rhos));
  support.erase(std::remove_if(support.begin(), support.end(),
                               [&](const Support& s) { return std::abs(s.distance - median) > 0.3 * median; }),
                support.end());
  std::uint64_t occupied = 0;
  for (const Support& s : support) occupied |= std::uint64_t(1) << s.sector;
  if (!surround_mask(occupied, sectors, min_directions)) support.clear();
  return support;
}

std::optional<double> slice_radius(const std::vector<Support>& support, int sectors) {
  if (support.empty()) return std::nullopt;
  std::vector<double> sum(std::size_t(sectors), 0.0);
  std::vector<int> count(std::size_t(sectors), 0);
  for (const Support& s : support) {
    sum[std::size_t(s.sector)] += s.distance;
    ++count[std::size_t(s.sector)];
  }
  double total = 0;
  int used = 0;
  for (int k = 0; k < sectors; ++k)
    if (count[std::size_t(k)] > 0) {
      total += sum[std::size_t(k)] / count[std::size_t(k)];
      ++used;
    }
  return total / used;
}

}  // namespace meshloom::centerline::extraction
