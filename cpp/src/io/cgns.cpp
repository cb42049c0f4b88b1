// CGNS files through the CGNS mid-level library (Debian's libcgns: 3.4 on Debian 12, 4.x on 13).
// The calls used here have the same signatures in both; enums go through CGNS_ENUMV/CGNS_ENUMT,
// which follow the library's scoped-enum setting.
#include <cgnslib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <set>

#include "meshloom/errors.hpp"
#include "meshloom/io/cgns.hpp"

namespace meshloom::io {
namespace {

// The CGNS library keeps its open files and last error in globals.
std::mutex& library_mutex() {
  static std::mutex m;
  return m;
}

void check(int status, const std::string& what) {
  if (status != CG_OK) throw InputError(what + ": " + cg_get_error());
}

const char* const kCoordinateNames[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
constexpr std::size_t kMaxName = 32;  // CGNS node names
const char* const kBaseName = "Base";
const char* const kLabelDescriptor = "PatchLabel";  // a BC_t's Descriptor_t holding the patch's label

// An open CGNS file that is closed however the scope is left.
class OpenFile {
public:
  OpenFile(const std::string& path, int mode, const std::string& what) {
    check(cg_open(path.c_str(), mode, &fn_), what);
  }
  ~OpenFile() {
    if (fn_ >= 0) cg_close(fn_);
  }
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
  int fn() const { return fn_; }
  void close(const std::string& what) {
    const int fn = fn_;
    fn_ = -1;
    check(cg_close(fn), what);
  }

private:
  int fn_ = -1;
};

std::string zone_label(const CgnsGrid& grid, std::size_t z) { return "zone '" + grid.zones[z].name + "'"; }

std::string range_text(const CgnsRange& r, int cell_dim) {
  std::string s = "(";
  for (int n = 0; n < cell_dim; ++n) s += (n ? ", " : "") + std::to_string(r.begin[n]) + ":" + std::to_string(r.end[n]);
  return s + ")";
}

void check_name(const std::string& name, const std::string& what) {
  require(!name.empty(), what + " has an empty name");
  require(name.size() <= kMaxName, what + " name '" + name + "' is longer than " + std::to_string(kMaxName) +
                                       " characters (the CGNS limit)");
  require(name.find('/') == std::string::npos, what + " name '" + name + "' contains '/'");
}

// The ascending form of a range (donor ranges may run backwards).
CgnsRange ascending(const CgnsRange& r) {
  CgnsRange out;
  for (int n = 0; n < 3; ++n) {
    out.begin[n] = std::min(r.begin[n], r.end[n]);
    out.end[n] = std::max(r.begin[n], r.end[n]);
  }
  return out;
}

bool same(const CgnsRange& a, const CgnsRange& b, int cell_dim) {
  for (int n = 0; n < cell_dim; ++n)
    if (a.begin[n] != b.begin[n] || a.end[n] != b.end[n]) return false;
  return true;
}

// InputError unless `r` (taken ascending) lies in the zone and on one of its faces.
void check_face_range(const CgnsRange& r, const CgnsZone& zone, int cell_dim, const std::string& what) {
  const CgnsRange a = ascending(r);
  int flat = 0, normal = -1;
  for (int n = 0; n < cell_dim; ++n) {
    const auto size = std::int64_t(zone.shape[n]);
    require(a.begin[n] >= 0 && a.end[n] < size,
            what + ": point range " + range_text(r, cell_dim) + " leaves zone '" + zone.name + "' (index " +
                std::to_string(n) + " runs 0.." + std::to_string(size - 1) + ")");
    if (a.begin[n] == a.end[n]) ++flat, normal = n;
  }
  require(flat == 1, what + ": point range " + range_text(r, cell_dim) + " of zone '" + zone.name +
                         "' is not a face (it must be one point thick in exactly one index direction)");
  require(a.begin[normal] == 0 || a.begin[normal] == std::int64_t(zone.shape[normal]) - 1,
          what + ": point range " + range_text(r, cell_dim) + " of zone '" + zone.name +
              "' is inside the zone, not on its boundary");
}

std::size_t point_offset(const CgnsZone& zone, const std::array<std::int64_t, 3>& index, int cell_dim) {
  std::size_t offset = 0;
  for (int n = 0; n < cell_dim; ++n) offset = offset * zone.shape[n] + std::size_t(index[n]);
  return offset;
}

// Calls visit(point index, donor point index) for every point of the connection's range.
template <class Visit>
void for_each_pair(const CgnsConnection& c, int cell_dim, Visit visit) {
  const CgnsRange r = c.range;
  std::array<std::int64_t, 3> x = r.begin, y{};
  while (true) {
    for (int n = 0; n < cell_dim; ++n) {
      const int m = std::abs(c.transform[n]) - 1;
      y[m] = c.donor_range.begin[m] + (c.transform[n] > 0 ? 1 : -1) * (x[n] - r.begin[n]);
    }
    visit(x, y);
    int n = cell_dim - 1;
    while (n >= 0 && x[n] == r.end[n]) x[n] = r.begin[n], --n;
    if (n < 0) return;
    ++x[n];
  }
}

double grid_scale(const CgnsGrid& grid) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& zone : grid.zones)
    for (std::size_t p = 0; p < zone.xyz.size(); ++p) {
      const std::size_t d = p % std::size_t(grid.phys_dim);
      lo[d] = std::min(lo[d], zone.xyz[p]);
      hi[d] = std::max(hi[d], zone.xyz[p]);
    }
  double scale = 0;
  for (int d = 0; d < grid.phys_dim; ++d) scale = std::max(scale, hi[d] - lo[d]);
  return scale;
}

void validate_zones(const CgnsGrid& grid) {
  require(grid.cell_dim == 2 || grid.cell_dim == 3,
          "CGNS grid: cell_dim must be 2 or 3, got " + std::to_string(grid.cell_dim));
  require(grid.phys_dim >= grid.cell_dim && grid.phys_dim <= 3,
          "CGNS grid: phys_dim must be between cell_dim and 3, got " + std::to_string(grid.phys_dim));
  require(!grid.zones.empty(), "CGNS grid has no zones");
  std::set<std::string> names;
  for (const auto& zone : grid.zones) {
    check_name(zone.name, "CGNS zone");
    require(names.insert(zone.name).second, "CGNS zone name '" + zone.name + "' is used twice");
    require(zone.shape.size() == std::size_t(grid.cell_dim),
            "zone '" + zone.name + "' has " + std::to_string(zone.shape.size()) + " index directions, the grid " +
                std::to_string(grid.cell_dim));
    std::size_t count = 1;
    for (std::size_t n : zone.shape) {
      require(n >= 2 && n <= std::size_t(std::numeric_limits<cgsize_t>::max()),
              "zone '" + zone.name + "' needs between 2 and " + std::to_string(std::numeric_limits<cgsize_t>::max()) +
                  " points per index direction, got " + std::to_string(n));
      count *= n;
    }
    require(zone.xyz.size() == count * std::size_t(grid.phys_dim),
            "zone '" + zone.name + "': coordinate buffer does not match its shape x phys_dim");
    require_finite(zone.xyz.data(), zone.xyz.size(), "zone '" + zone.name + "' coordinates");
  }
}

void validate_connection(const CgnsGrid& grid, const CgnsConnection& c, double tolerance) {
  const int cd = grid.cell_dim;
  const std::string what = "connection '" + c.name + "'";
  require(c.zone < grid.zones.size() && c.donor < grid.zones.size(),
          what + " refers to zone " + std::to_string(std::max(c.zone, c.donor)) + ", but there are " +
              std::to_string(grid.zones.size()) + " zones");
  std::array<bool, 3> used{};
  for (int n = 0; n < cd; ++n) {
    const int m = std::abs(c.transform[n]) - 1;
    require(m >= 0 && m < cd && !used[m], what + ": transform is not a signed permutation of 1.." + std::to_string(cd));
    used[m] = true;
  }
  for (int n = 0; n < cd; ++n)
    require(c.range.begin[n] <= c.range.end[n],
            what + ": point range " + range_text(c.range, cd) + " must run forwards (begin <= end)");
  check_face_range(c.range, grid.zones[c.zone], cd, what);
  check_face_range(c.donor_range, grid.zones[c.donor], cd, what + " donor");
  for (int n = 0; n < cd; ++n) {
    const int m = std::abs(c.transform[n]) - 1;
    const std::int64_t step = c.transform[n] > 0 ? 1 : -1;
    require(c.donor_range.end[m] - c.donor_range.begin[m] == step * (c.range.end[n] - c.range.begin[n]),
            what + ": donor range " + range_text(c.donor_range, cd) + " does not match range " +
                range_text(c.range, cd) + " under the transform");
  }
  // Across the interface, leaving one zone enters the other: the normals map onto each other, with
  // a + sign when one face is a min face and the other a max face.
  const CgnsRange r = c.range, d = ascending(c.donor_range);
  for (int n = 0; n < cd; ++n) {
    if (r.begin[n] != r.end[n]) continue;
    const int m = std::abs(c.transform[n]) - 1;
    require(d.begin[m] == d.end[m], what + ": the transform does not map the face normal onto the donor's");
    const bool zone_min = r.begin[n] == 0, donor_min = d.begin[m] == 0;
    require((c.transform[n] > 0) == (zone_min != donor_min),
            what + ": transform entry " + std::to_string(n + 1) + " for the face normal must be " +
                (zone_min != donor_min ? "+" : "-") + std::to_string(m + 1));
  }
  if (tolerance < 0) return;
  const CgnsZone& a = grid.zones[c.zone];
  const CgnsZone& b = grid.zones[c.donor];
  const int pd = grid.phys_dim;
  for_each_pair(c, cd, [&](const std::array<std::int64_t, 3>& x, const std::array<std::int64_t, 3>& y) {
    const double* p = a.xyz.data() + point_offset(a, x, cd) * std::size_t(pd);
    const double* q = b.xyz.data() + point_offset(b, y, cd) * std::size_t(pd);
    double gap = 0;
    for (int d = 0; d < pd; ++d) {
      const double shift = c.translation ? (*c.translation)[d] : 0.0;
      gap += (p[d] + shift - q[d]) * (p[d] + shift - q[d]);
    }
    gap = std::sqrt(gap);
    if (gap > tolerance) {
      std::string at;
      for (int n = 0; n < cd; ++n) at += (n ? ", " : "") + std::to_string(x[n]);
      throw InputError(what + ": point (" + at + ") of zone '" + a.name + "' is " + std::to_string(gap) +
                       " away from its donor point in zone '" + b.name + "'");
    }
  });
}

CGNS_ENUMT(BCType_t) bc_type(const std::string& name) {
  for (int t = 0; t < NofValidBCTypes; ++t)
    if (name == cg_BCTypeName(CGNS_ENUMT(BCType_t)(t))) return CGNS_ENUMT(BCType_t)(t);
  throw InputError("unknown CGNS boundary condition type '" + name + "' (e.g. BCWall, BCFarfield, BCInflow, "
                   "BCOutflow, BCSymmetryPlane, UserDefined)");
}

void validate_grid(const CgnsGrid& grid, bool check_points) {
  validate_zones(grid);
  const double tolerance = check_points ? 1e-9 * std::max(grid_scale(grid), 1e-300) : -1.0;
  for (const auto& c : grid.connections) {
    if (!c.name.empty()) check_name(c.name, "connection");
    validate_connection(grid, c, tolerance);
  }
  std::map<std::string, std::string> family_types;
  std::set<std::pair<std::size_t, std::string>> bc_names;
  for (const auto& b : grid.boundaries) {
    const std::string what = "boundary '" + b.name + "'";
    check_name(b.name, "boundary");
    require(b.zone < grid.zones.size(), what + " refers to zone " + std::to_string(b.zone) + ", but there are " +
                                            std::to_string(grid.zones.size()) + " zones");
    require(bc_names.insert({b.zone, b.name}).second,
            what + " is used twice in " + zone_label(grid, b.zone) + " (names must be unique per zone)");
    for (int n = 0; n < grid.cell_dim; ++n)
      require(b.range.begin[n] <= b.range.end[n],
              what + ": point range " + range_text(b.range, grid.cell_dim) + " must run forwards (begin <= end)");
    check_face_range(b.range, grid.zones[b.zone], grid.cell_dim, what);
    bc_type(b.type);
    require(b.label.find('\0') == std::string::npos, what + ": its label holds a NUL character");
    if (b.family.empty()) continue;
    check_name(b.family, "boundary family");
    auto [it, inserted] = family_types.emplace(b.family, b.type);
    require(inserted || it->second == b.type, "boundary family '" + b.family + "' is used with two types, " +
                                                  it->second + " and " + b.type);
  }
}

// The same interface seen from the donor: ascending range there, donor range in this zone.
CgnsConnection reversed(const CgnsConnection& c, int cell_dim) {
  CgnsConnection r;
  r.name = c.name;
  r.zone = c.donor;
  r.donor = c.zone;
  r.range = ascending(c.donor_range);
  for (int n = 0; n < cell_dim; ++n) {
    const int m = std::abs(c.transform[n]) - 1;
    const int s = c.transform[n] > 0 ? 1 : -1;
    r.transform[m] = s * (n + 1);
    r.donor_range.begin[n] = c.range.begin[n] + s * (r.range.begin[m] - c.donor_range.begin[m]);
    r.donor_range.end[n] = c.range.begin[n] + s * (r.range.end[m] - c.donor_range.begin[m]);
  }
  if (c.translation) {
    const auto& t = *c.translation;
    r.translation = std::array<double, 3>{-t[0], -t[1], -t[2]};
  }
  return r;
}

std::vector<cgsize_t> to_file(const CgnsRange& r, int cell_dim) {
  std::vector<cgsize_t> out(2 * std::size_t(cell_dim));
  for (int n = 0; n < cell_dim; ++n) {
    out[n] = cgsize_t(r.begin[n] + 1);
    out[cell_dim + n] = cgsize_t(r.end[n] + 1);
  }
  return out;
}

CgnsRange from_file(const cgsize_t* pnts, int cell_dim) {
  CgnsRange r;
  for (int n = 0; n < cell_dim; ++n) {
    r.begin[n] = std::int64_t(pnts[n]) - 1;
    r.end[n] = std::int64_t(pnts[cell_dim + n]) - 1;
  }
  return r;
}

// One GridConnectivity1to1_t; `ordinal` > 0 marks the record written as the caller gave it (the
// connection's position + 1), 0 the reverse record.
void write_record(int fn, int base, const CgnsGrid& grid, const CgnsConnection& c, const std::string& name,
                  int ordinal) {
  const int cd = grid.cell_dim;
  const auto range = to_file(c.range, cd), donor = to_file(c.donor_range, cd);
  int index = 0;
  const std::string what = "cannot write connection '" + name + "' of " + zone_label(grid, c.zone);
  check(cg_1to1_write(fn, base, int(c.zone) + 1, name.c_str(), grid.zones[c.donor].name.c_str(), range.data(),
                      donor.data(), c.transform.data(), &index),
        what);
  if (ordinal > 0) {
    check(cg_goto(fn, base, "Zone_t", int(c.zone) + 1, "ZoneGridConnectivity_t", 1, "GridConnectivity1to1_t", index,
                  "end"),
          what);
    check(cg_ordinal_write(ordinal), what);
  }
  if (c.translation) {
    // The CGNS API stores the periodic transform in single precision.
    const float center[3] = {0, 0, 0}, angle[3] = {0, 0, 0};
    const float shift[3] = {float((*c.translation)[0]), float((*c.translation)[1]), float((*c.translation)[2])};
    check(cg_1to1_periodic_write(fn, base, int(c.zone) + 1, index, center, angle, shift), what);
    // Units as for the coordinates: lengths, and an angle.
    const std::string periodic = std::string("/") + kBaseName + "/" + grid.zones[c.zone].name +
                                 "/ZoneGridConnectivity/" + name + "/GridConnectivityProperty/Periodic/";
    const std::pair<const char*, std::array<double, 5>> arrays[3] = {
        {"RotationCenter", {0, 1, 0, 0, 0}}, {"RotationAngle", {0, 0, 0, 0, 1}}, {"Translation", {0, 1, 0, 0, 0}}};
    for (const auto& [array, exponents] : arrays) {
      check(cg_gopath(fn, (periodic + array).c_str()), what);
      check(cg_exponents_write(CGNS_ENUMV(RealDouble), exponents.data()), what);
    }
  }
}

// Points of zone `z` in the file's layout (i fastest), component `d`.
std::vector<double> fortran_component(const CgnsZone& zone, int cell_dim, int phys_dim, int d) {
  const std::size_t count = zone.xyz.size() / std::size_t(phys_dim);
  std::vector<double> out(count);
  const std::size_t ni = zone.shape[0], nj = zone.shape[1], nk = cell_dim == 3 ? zone.shape[2] : 1;
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j)
      for (std::size_t k = 0; k < nk; ++k)
        out[i + ni * (j + nj * k)] = zone.xyz[((i * nj + j) * nk + k) * std::size_t(phys_dim) + std::size_t(d)];
  return out;
}

void write_file(int fn, const CgnsGrid& grid) {
  const int cd = grid.cell_dim, pd = grid.phys_dim;
  int base = 0;
  check(cg_base_write(fn, kBaseName, cd, pd, &base), "cannot write the CGNS base");
  // Grids carry no units (lengths are usually in chords): say so, for readers that check.
  check(cg_goto(fn, base, "end"), "cannot write the CGNS base");
  check(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)), "cannot write the CGNS base");
  for (std::size_t z = 0; z < grid.zones.size(); ++z) {
    const CgnsZone& zone = grid.zones[z];
    cgsize_t size[9] = {};
    for (int n = 0; n < cd; ++n) {
      size[n] = cgsize_t(zone.shape[n]);
      size[cd + n] = cgsize_t(zone.shape[n] - 1);
    }
    int index = 0;
    check(cg_zone_write(fn, base, zone.name.c_str(), size, CGNS_ENUMV(Structured), &index),
          "cannot write " + zone_label(grid, z));
    // The library lists zones by name when reading; the ordinal keeps the caller's order.
    check(cg_goto(fn, base, "Zone_t", index, "end"), "cannot write " + zone_label(grid, z));
    check(cg_ordinal_write(int(z) + 1), "cannot write " + zone_label(grid, z));
    for (int d = 0; d < pd; ++d) {
      const auto values = fortran_component(zone, cd, pd, d);
      int coord = 0;
      const std::string what = "cannot write the coordinates of " + zone_label(grid, z);
      check(cg_coord_write(fn, base, index, CGNS_ENUMV(RealDouble), kCoordinateNames[d], values.data(), &coord), what);
      // A length: exponent 1 of length (mass, length, time, temperature, angle).
      const double exponents[5] = {0, 1, 0, 0, 0};
      check(cg_goto(fn, base, "Zone_t", index, "GridCoordinates_t", 1, "DataArray_t", coord, "end"), what);
      check(cg_exponents_write(CGNS_ENUMV(RealDouble), exponents), what);
    }
  }
  std::map<std::string, std::string> families;
  for (const auto& b : grid.boundaries)
    if (!b.family.empty()) families.emplace(b.family, b.type);
  for (const auto& [name, type] : families) {
    int family = 0, fambc = 0;
    check(cg_family_write(fn, base, name.c_str(), &family), "cannot write family '" + name + "'");
    check(cg_fambc_write(fn, base, family, "FamBC", bc_type(type), &fambc), "cannot write family '" + name + "'");
  }
  for (const auto& b : grid.boundaries) {
    const auto pnts = to_file(b.range, cd);
    const std::string what = "cannot write boundary '" + b.name + "' of " + zone_label(grid, b.zone);
    int index = 0;
    check(cg_boco_write(fn, base, int(b.zone) + 1, b.name.c_str(), bc_type(b.type), CGNS_ENUMV(PointRange), 2,
                        pnts.data(), &index),
          what);
    if (b.family.empty() && b.label.empty()) continue;
    check(cg_goto(fn, base, "Zone_t", int(b.zone) + 1, "ZoneBC_t", 1, "BC_t", index, "end"), what);
    if (!b.family.empty()) check(cg_famname_write(b.family.c_str()), what);
    if (!b.label.empty()) check(cg_descriptor_write(kLabelDescriptor, b.label.c_str()), what);
  }
  // Both sides of every interface; names are unique per zone, so a zone connected to itself gets
  // its second record under "<name>_rev".
  std::set<std::pair<std::size_t, std::string>> used;
  auto unique_name = [&](std::size_t zone, std::string name) {
    if (!used.insert({zone, name}).second) {
      name = name.substr(0, kMaxName - 4) + "_rev";
      require(used.insert({zone, name}).second,
              "connection name '" + name + "' is used twice in " + zone_label(grid, zone));
    }
    return name;
  };
  for (std::size_t n = 0; n < grid.connections.size(); ++n) {
    const CgnsConnection& c = grid.connections[n];
    const std::string name = c.name.empty() ? "conn" + std::to_string(n + 1) : c.name;
    write_record(fn, base, grid, c, unique_name(c.zone, name), int(n) + 1);
    write_record(fn, base, grid, reversed(c, cd), unique_name(c.donor, name), 0);
  }
}

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

std::string file_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

void validate(const CgnsGrid& grid) { validate_grid(grid, true); }

void write_cgns(const std::string& path, const CgnsGrid& grid) {
  validate(grid);
  require(!path.empty() && path.back() != '/', "cannot write CGNS file '" + path + "': not a file name");
  // A unique temporary name beside the target, renamed when the file is complete.
  std::string tmp = folder_of(path) + "/." + file_of(path) + ".XXXXXX";
  std::vector<char> name(tmp.begin(), tmp.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) throw InputError("cannot write CGNS file " + path + ": " + std::strerror(errno));
  ::close(fd);
  tmp = name.data();
  std::lock_guard<std::mutex> lock(library_mutex());
  try {
    OpenFile file(tmp, CG_MODE_WRITE, "cannot write CGNS file " + path);
    write_file(file.fn(), grid);
    file.close("cannot write CGNS file " + path);
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw InputError("cannot write CGNS file " + path + ": " + std::strerror(errno));
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

namespace {

// Reads the zones in the order of their Ordinal_t (file order where any lacks one); returns the
// file's zone number of every zone read.
std::vector<int> read_zones(int fn, int base, CgnsGrid& grid, const std::string& path) {
  const int cd = grid.cell_dim, pd = grid.phys_dim;
  int nzones = 0;
  check(cg_nzones(fn, base, &nzones), path);
  require(nzones > 0, path + ": the CGNS base has no zones");
  std::vector<int> ordinals;
  for (int z = 1; z <= nzones; ++z) {
    int ordinal = 0;
    check(cg_goto(fn, base, "Zone_t", z, "end"), path);
    const int found = cg_ordinal_read(&ordinal);
    if (found != CG_OK && found != CG_NODE_NOT_FOUND) check(found, path);
    ordinals.push_back(found == CG_OK ? ordinal : 0);
  }
  std::vector<int> order(static_cast<std::size_t>(nzones));
  for (int z = 0; z < nzones; ++z) order[z] = z + 1;
  if (std::none_of(ordinals.begin(), ordinals.end(), [](int v) { return v == 0; }))
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return ordinals[a - 1] < ordinals[b - 1]; });
  for (int z : order) {
    CGNS_ENUMT(ZoneType_t) type;
    check(cg_zone_type(fn, base, z, &type), path);
    char name[kMaxName + 1] = {};
    cgsize_t size[9] = {};
    check(cg_zone_read(fn, base, z, name, size), path);
    require(type == CGNS_ENUMV(Structured), path + ": zone '" + std::string(name) +
                                                "' is unstructured; only structured zones can be read");
    CgnsZone zone;
    zone.name = name;
    std::size_t count = 1;
    for (int n = 0; n < cd; ++n) {
      require(size[n] >= 2,
              path + ": zone '" + zone.name + "' has fewer than 2 points along index " + std::to_string(n));
      zone.shape.push_back(std::size_t(size[n]));
      count *= std::size_t(size[n]);
    }
    zone.xyz.assign(count * std::size_t(pd), 0.0);
    const std::size_t ni = zone.shape[0], nj = zone.shape[1], nk = cd == 3 ? zone.shape[2] : 1;
    cgsize_t lo[3] = {1, 1, 1}, hi[3] = {size[0], size[1], cd == 3 ? size[2] : 1};
    std::vector<double> values(count);
    for (int d = 0; d < pd; ++d) {
      check(cg_coord_read(fn, base, z, kCoordinateNames[d], CGNS_ENUMV(RealDouble), lo, hi, values.data()),
            path + ": zone '" + zone.name + "' has no readable " + kCoordinateNames[d] +
                " (only Cartesian coordinates are supported)");
      for (std::size_t i = 0; i < ni; ++i)
        for (std::size_t j = 0; j < nj; ++j)
          for (std::size_t k = 0; k < nk; ++k)
            zone.xyz[((i * nj + j) * nk + k) * std::size_t(pd) + std::size_t(d)] = values[i + ni * (j + nj * k)];
    }
    grid.zones.push_back(std::move(zone));
  }
  return order;
}

std::size_t zone_index(const CgnsGrid& grid, const std::string& name, const std::string& what) {
  for (std::size_t z = 0; z < grid.zones.size(); ++z)
    if (grid.zones[z].name == name) return z;
  throw InputError(what + " names donor zone '" + name + "', which is not in the file");
}

// Every interface once. Where the file marks one record of a pair with an Ordinal (as write_cgns
// does), that record is the one kept, and the connections come in the order of their ordinals.
void read_connections(int fn, int base, CgnsGrid& grid, const std::vector<int>& file_zone, const std::string& path) {
  const int cd = grid.cell_dim;
  std::vector<int> ordinals;  // per kept connection; 0 where the record has none
  for (std::size_t z = 0; z < grid.zones.size(); ++z) {
    int count = 0;
    check(cg_n1to1(fn, base, file_zone[z], &count), path);
    for (int i = 1; i <= count; ++i) {
      char name[kMaxName + 1] = {}, donor[kMaxName + 1] = {};
      cgsize_t range[6] = {}, donor_range[6] = {};
      int transform[3] = {1, 2, 3};
      check(cg_1to1_read(fn, base, file_zone[z], i, name, donor, range, donor_range, transform), path);
      CgnsConnection c;
      c.name = name;
      c.zone = z;
      c.donor = zone_index(grid, donor, path + ": connection '" + c.name + "' of " + zone_label(grid, z));
      c.range = ascending(from_file(range, cd));
      c.donor_range = from_file(donor_range, cd);
      for (int n = 0; n < cd; ++n) c.transform[n] = transform[n];
      // A backwards range: move the donor begin to the image of the new begin.
      const CgnsRange raw = from_file(range, cd);
      for (int n = 0; n < cd; ++n) {
        if (raw.begin[n] <= raw.end[n]) continue;
        const int m = std::abs(transform[n]) - 1;
        std::swap(c.donor_range.begin[m], c.donor_range.end[m]);
      }
      float center[3] = {}, angle[3] = {}, shift[3] = {};
      const int periodic = cg_1to1_periodic_read(fn, base, file_zone[z], i, center, angle, shift);
      if (periodic == CG_OK) {
        require(angle[0] == 0 && angle[1] == 0 && angle[2] == 0,
                path + ": connection '" + c.name + "' is rotationally periodic; only translations are supported");
        c.translation = std::array<double, 3>{shift[0], shift[1], grid.phys_dim == 3 ? shift[2] : 0.0f};
      } else if (periodic != CG_NODE_NOT_FOUND) {
        check(periodic, path);
      }
      int ordinal = 0;
      check(cg_goto(fn, base, "Zone_t", file_zone[z], "ZoneGridConnectivity_t", 1, "GridConnectivity1to1_t", i, "end"),
            path);
      const int found = cg_ordinal_read(&ordinal);
      if (found == CG_NODE_NOT_FOUND) ordinal = 0;
      else check(found, path);
      const auto seen = std::find_if(grid.connections.begin(), grid.connections.end(), [&](const CgnsConnection& k) {
        return k.zone == c.donor && k.donor == c.zone && same(ascending(k.donor_range), c.range, cd) &&
               same(ascending(c.donor_range), k.range, cd);
      });
      if (seen == grid.connections.end()) {
        grid.connections.push_back(c);
        ordinals.push_back(ordinal);
      } else if (ordinal > 0 && ordinals[std::size_t(seen - grid.connections.begin())] == 0) {
        *seen = c;  // the side the connection was written from
        ordinals[std::size_t(seen - grid.connections.begin())] = ordinal;
      }
    }
  }
  if (std::find(ordinals.begin(), ordinals.end(), 0) != ordinals.end()) return;
  std::vector<std::size_t> order(grid.connections.size());
  for (std::size_t n = 0; n < order.size(); ++n) order[n] = n;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ordinals[a] < ordinals[b]; });
  std::vector<CgnsConnection> sorted;
  for (std::size_t n : order) sorted.push_back(std::move(grid.connections[n]));
  grid.connections = std::move(sorted);
}

void read_boundaries(int fn, int base, CgnsGrid& grid, const std::vector<int>& file_zone, const std::string& path) {
  const int cd = grid.cell_dim;
  // Family name -> BC type, to resolve BCTypeFamilySpecified.
  std::map<std::string, std::string> families;
  int nfamilies = 0;
  check(cg_nfamilies(fn, base, &nfamilies), path);
  for (int f = 1; f <= nfamilies; ++f) {
    char name[kMaxName + 1] = {};
    int nbc = 0, ngeo = 0;
    check(cg_family_read(fn, base, f, name, &nbc, &ngeo), path);
    if (nbc < 1) continue;
    char bcname[kMaxName + 1] = {};
    CGNS_ENUMT(BCType_t) type;
    check(cg_fambc_read(fn, base, f, 1, bcname, &type), path);
    families[name] = cg_BCTypeName(type);
  }
  for (std::size_t z = 0; z < grid.zones.size(); ++z) {
    int count = 0;
    check(cg_nbocos(fn, base, file_zone[z], &count), path);
    for (int i = 1; i <= count; ++i) {
      char name[kMaxName + 1] = {};
      CGNS_ENUMT(BCType_t) type;
      CGNS_ENUMT(PointSetType_t) set;
      CGNS_ENUMT(DataType_t) normal_type;
      cgsize_t npnts = 0, normal_size = 0;
      int normal_index[3] = {}, ndataset = 0;
      check(cg_boco_info(fn, base, file_zone[z], i, name, &type, &set, &npnts, normal_index, &normal_size, &normal_type,
                         &ndataset),
            path);
      const std::string what = path + ": boundary '" + std::string(name) + "' of " + zone_label(grid, z);
      require(set == CGNS_ENUMV(PointRange) && npnts == 2, what + " is not given by a point range");
      CGNS_ENUMT(GridLocation_t) location;
      check(cg_boco_gridlocation_read(fn, base, file_zone[z], i, &location), path);
      require(location == CGNS_ENUMV(Vertex), what + " is not located at vertices");
      cgsize_t pnts[6] = {};
      std::vector<double> normals(std::size_t(std::max<cgsize_t>(normal_size, 0)) * 3 + 1);
      check(cg_boco_read(fn, base, file_zone[z], i, pnts, normals.data()), path);
      CgnsBoundary b;
      b.name = name;
      b.zone = z;
      b.range = ascending(from_file(pnts, cd));
      b.type = cg_BCTypeName(type);
      check(cg_goto(fn, base, "Zone_t", file_zone[z], "ZoneBC_t", 1, "BC_t", i, "end"), path);
      char family[kMaxName + 1] = {};
      const int found = cg_famname_read(family);
      if (found == CG_OK) b.family = family;
      else if (found != CG_NODE_NOT_FOUND) check(found, path);
      int ndescriptors = 0;
      check(cg_ndescriptors(&ndescriptors), path);
      for (int d = 1; d <= ndescriptors; ++d) {
        char descriptor[kMaxName + 1] = {};
        char* text = nullptr;
        check(cg_descriptor_read(d, descriptor, &text), path);
        if (std::strcmp(descriptor, kLabelDescriptor) == 0 && text) b.label = text;
        cg_free(text);
      }
      if (type == CGNS_ENUMV(FamilySpecified)) {
        auto it = families.find(b.family);
        require(it != families.end(), what + " takes its type from family '" + b.family + "', which has none");
        b.type = it->second;
      }
      grid.boundaries.push_back(std::move(b));
    }
  }
}

// The file holds translations in float32: take the double value the matched points agree on when
// it is within float32 rounding of the stored one.
void refine_translations(CgnsGrid& grid) {
  const int pd = grid.phys_dim, cd = grid.cell_dim;
  const double scale = std::max(grid_scale(grid), 1e-300);
  for (auto& c : grid.connections) {
    if (!c.translation) continue;
    std::array<double, 3> sum{};
    std::size_t count = 0;
    const CgnsZone& a = grid.zones[c.zone];
    const CgnsZone& b = grid.zones[c.donor];
    for_each_pair(c, cd, [&](const std::array<std::int64_t, 3>& x, const std::array<std::int64_t, 3>& y) {
      const double* p = a.xyz.data() + point_offset(a, x, cd) * std::size_t(pd);
      const double* q = b.xyz.data() + point_offset(b, y, cd) * std::size_t(pd);
      for (int d = 0; d < pd; ++d) sum[d] += q[d] - p[d];
      ++count;
    });
    bool close = true;
    for (int d = 0; d < pd; ++d) {
      sum[d] /= double(count);
      close = close && std::abs(sum[d] - (*c.translation)[d]) <= 1e-6 * std::max(scale, std::abs(sum[d]));
    }
    if (close) c.translation = sum;
  }
}

}  // namespace

CgnsGrid read_cgns(const std::string& path) {
  std::lock_guard<std::mutex> lock(library_mutex());
  // cg_open reports a missing file only as "not found"; say which.
  struct stat info {};
  if (stat(path.c_str(), &info) != 0 || access(path.c_str(), R_OK) != 0)
    throw InputError("cannot read CGNS file " + path + ": " + std::strerror(errno));
  require(!S_ISDIR(info.st_mode), "cannot read CGNS file " + path + ": it is a folder");
  OpenFile file(path, CG_MODE_READ, "cannot read CGNS file " + path + " (not a CGNS file, or damaged)");
  const int fn = file.fn();
  int nbases = 0;
  check(cg_nbases(fn, &nbases), path);
  require(nbases > 0, path + ": the CGNS file has no base");
  CgnsGrid grid;
  char name[kMaxName + 1] = {};
  check(cg_base_read(fn, 1, name, &grid.cell_dim, &grid.phys_dim), path);
  require((grid.cell_dim == 2 || grid.cell_dim == 3) && grid.phys_dim >= grid.cell_dim && grid.phys_dim <= 3,
          path + ": unsupported CGNS base dimensions (cell " + std::to_string(grid.cell_dim) + ", physical " +
              std::to_string(grid.phys_dim) + ")");
  const auto file_zone = read_zones(fn, 1, grid, path);
  read_connections(fn, 1, grid, file_zone, path);
  read_boundaries(fn, 1, grid, file_zone, path);
  file.close(path);
  try {
    validate_grid(grid, false);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  refine_translations(grid);
  return grid;
}

}  // namespace meshloom::io
