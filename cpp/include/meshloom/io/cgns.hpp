#pragma once
// CGNS files of multi-block structured grids (the CGNS library stays behind the scenes).
//
// One base of structured zones: GridCoordinates (CoordinateX/Y[/Z]), ZoneGridConnectivity with
// GridConnectivity1to1 records (both directions are written, as SIDS asks; the one written as given
// holds an Ordinal, its position in `connections` + 1, so that reading gives the same list back),
// ZoneBC with BC_t point ranges (and a Descriptor "PatchLabel" holding a label), and a Family per
// boundary family name. Indices here are 0-based and inclusive; the file
// stores them 1-based. A planar grid is CellDimension 2, PhysicalDimension 2; a surface grid
// CellDimension 2, PhysicalDimension 3; a volume grid 3 and 3.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace meshloom::io {

// A box of point indices of one zone, 0-based and inclusive; the first cell_dim entries are used.
// A face range has begin == end along one index direction (the face normal).
struct CgnsRange {
  std::array<std::int64_t, 3> begin{};
  std::array<std::int64_t, 3> end{};
};

// One structured zone: `shape` points per index direction (cell_dim entries) and the coordinates
// in row-major order with the component fastest, i.e. numpy's C order of (ni, nj[, nk], phys_dim),
// exactly as structured::Grid2 / Grid3 store them.
struct CgnsZone {
  std::string name;
  std::vector<std::size_t> shape;
  std::vector<double> xyz;
};

// Points `range` of zone `zone` coincide with `donor_range` of zone `donor` (possibly the same
// zone). donor_range.begin is the image of range.begin, so the donor range may run backwards.
// transform[n] = +-(m + 1) when index direction n of the zone runs along direction m of the donor,
// as in CGNS. `translation` makes the connection periodic: donor point = point + translation
// (phys_dim entries used). The file lists every connection from both sides; in memory it is once,
// seen from the side it was written from when the file says which (the record with an Ordinal).
struct CgnsConnection {
  std::string name;
  std::size_t zone = 0, donor = 0;
  CgnsRange range, donor_range;
  std::array<int, 3> transform{1, 2, 3};
  std::optional<std::array<double, 3>> translation;
};

// A boundary condition on a face range of a zone. `type` is the CGNS BCType name ("BCWall",
// "BCFarfield", "BCInflow", "BCOutflow", "BCSymmetryPlane", "UserDefined", ...); `family`
// (may be empty) names the Family_t the condition belongs to. `label` (may be empty: none) is the
// caller's own name for the patch, of any length, stored as the text of a Descriptor_t "PatchLabel"
// under the BC_t: node names hold 32 characters and families are shared, a label is the patch's.
struct CgnsBoundary {
  std::string name;
  std::size_t zone = 0;
  CgnsRange range;
  std::string type = "BCWall";
  std::string family;
  std::string label;
};

// A whole file: one base. Every zone has cell_dim index directions and phys_dim coordinates.
struct CgnsGrid {
  int cell_dim = 2;
  int phys_dim = 2;
  std::vector<CgnsZone> zones;
  std::vector<CgnsConnection> connections;
  std::vector<CgnsBoundary> boundaries;
};

// Throws InputError naming the first problem: dimensions, zone sizes and names (unique, at most
// 32 characters, no '/'), non-finite coordinates, ranges that are not on a face of their zone,
// transforms that are not signed permutations, donor ranges that do not match the range under the
// transform, connected points that do not coincide (relative gap above 1e-9 of the grid size),
// unknown BC types, boundary names used with two different types, and labels holding a NUL.
void validate(const CgnsGrid& grid);

// Validates, then writes `grid` to `path` through a temporary file in the same folder that is
// renamed when complete. InputError (with the CGNS library's message) when the file cannot be
// written.
void write_cgns(const std::string& path, const CgnsGrid& grid);

// The first base of the CGNS file at `path`: structured zones (in the order of their Ordinal, which
// write_cgns records, else in the library's order), 1-to-1 connections (each interface once: of
// its two records the one with an Ordinal, else the first read; in the order of their ordinals
// when all have one, as write_cgns writes them) and boundary conditions given by point ranges,
// with their PatchLabel descriptors as labels. Periodic
// translations, stored as float32 by CGNS, are refined in double from the matched points.
// InputError (with the CGNS library's message) for a missing or non-CGNS file, unstructured zones
// or contents that do not pass validate().
CgnsGrid read_cgns(const std::string& path);

}  // namespace meshloom::io
