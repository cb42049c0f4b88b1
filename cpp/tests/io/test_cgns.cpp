// CGNS files: what goes in comes back, connections and boundaries included, and bad grids or files
// are refused with InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "meshloom/errors.hpp"
#include "meshloom/io/cgns.hpp"

using namespace meshloom;
using namespace meshloom::io;

namespace {

std::string temp_path(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/meshloom_test_" + name;
}

// A planar ni x nj zone on [x0, x0 + 1] x [0, 1] with a slight shear so that i and j differ.
CgnsZone planar_zone(const std::string& name, std::size_t ni, std::size_t nj, double x0) {
  CgnsZone z{name, {ni, nj}, std::vector<double>(ni * nj * 2)};
  for (std::size_t i = 0; i < ni; ++i)
    for (std::size_t j = 0; j < nj; ++j) {
      const double x = x0 + double(i) / double(ni - 1), y = double(j) / double(nj - 1);
      z.xyz[(i * nj + j) * 2] = x + 0.1 * y * y;
      z.xyz[(i * nj + j) * 2 + 1] = y;
    }
  return z;
}

CgnsRange face(std::array<std::int64_t, 3> begin, std::array<std::int64_t, 3> end) { return {begin, end}; }

// Two 5 x 4 blocks side by side: a's imax is b's imin; b is stored with j reversed, so the
// transform is (1, -2).
CgnsGrid two_blocks() {
  CgnsGrid g;
  g.zones = {planar_zone("upstream", 5, 4, 0.0), planar_zone("downstream", 5, 4, 1.0)};
  CgnsZone& b = g.zones[1];
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = 0; j < 2; ++j)
      for (int d = 0; d < 2; ++d) std::swap(b.xyz[(i * 4 + j) * 2 + d], b.xyz[(i * 4 + 3 - j) * 2 + d]);
  g.connections.push_back({"interface", 0, 1, face({4, 0}, {4, 3}), face({0, 3}, {0, 0}), {1, -2, 3}, {}});
  g.boundaries.push_back({"airfoil", 0, face({0, 0}, {4, 0}), "BCWall", "airfoil"});
  g.boundaries.push_back({"in", 0, face({0, 1}, {0, 2}), "BCInflow", ""});
  g.boundaries.push_back({"far", 1, face({4, 0}, {4, 3}), "BCFarfield", "farfield"});
  return g;
}

void expect_same_coordinates(const CgnsGrid& a, const CgnsGrid& b) {
  ASSERT_EQ(a.zones.size(), b.zones.size());
  for (std::size_t z = 0; z < a.zones.size(); ++z) {
    EXPECT_EQ(a.zones[z].name, b.zones[z].name);
    EXPECT_EQ(a.zones[z].shape, b.zones[z].shape);
    EXPECT_EQ(a.zones[z].xyz, b.zones[z].xyz);  // stored as float64: exact
  }
}

}  // namespace

TEST(Cgns, TwoBlocksRoundTrip) {
  const CgnsGrid g = two_blocks();
  const std::string path = temp_path("two_blocks.cgns");
  write_cgns(path, g);
  const CgnsGrid r = read_cgns(path);
  EXPECT_EQ(r.cell_dim, 2);
  EXPECT_EQ(r.phys_dim, 2);
  expect_same_coordinates(g, r);
  // Zones come back in the written order although the library lists them by name; the file lists
  // the interface from both zones, reading gives it once, as written.
  ASSERT_EQ(r.connections.size(), 1u);
  const CgnsConnection& c = r.connections[0];
  EXPECT_EQ(c.name, "interface");
  EXPECT_EQ(c.zone, 0u);
  EXPECT_EQ(c.donor, 1u);
  EXPECT_EQ(c.range.begin, g.connections[0].range.begin);
  EXPECT_EQ(c.range.end, g.connections[0].range.end);
  EXPECT_EQ(c.donor_range.begin, g.connections[0].donor_range.begin);
  EXPECT_EQ(c.donor_range.end, g.connections[0].donor_range.end);
  EXPECT_EQ(c.transform[0], 1);
  EXPECT_EQ(c.transform[1], -2);
  EXPECT_FALSE(c.translation);
  ASSERT_EQ(r.boundaries.size(), 3u);  // read zone by zone, as written here
  for (std::size_t n = 0; n < 3; ++n) {
    EXPECT_EQ(r.boundaries[n].name, g.boundaries[n].name);
    EXPECT_EQ(r.boundaries[n].zone, g.boundaries[n].zone);
    EXPECT_EQ(r.boundaries[n].type, g.boundaries[n].type);
    EXPECT_EQ(r.boundaries[n].family, g.boundaries[n].family);
    EXPECT_EQ(r.boundaries[n].range.begin, g.boundaries[n].range.begin);
    EXPECT_EQ(r.boundaries[n].range.end, g.boundaries[n].range.end);
  }
  validate(r);  // the connected points still coincide
  std::remove(path.c_str());
}

TEST(Cgns, LabelsConnectionSidesAndOrderRoundTrip) {
  // Labels of any length come back from their descriptors; a boundary without one has none.
  CgnsGrid g = two_blocks();
  const std::string long_label(60, 'x');
  g.boundaries[0].label = long_label;
  g.boundaries[2].label = "outer boundary, 15 chords out";
  // The interface given from the second zone (imin) to the first (imax; j reversed), before a
  // periodic pair of the first zone: the file lists the interface in zone "upstream" first.
  g.connections[0] = {"interface", 1, 0, face({0, 0}, {0, 3}), face({4, 3}, {4, 0}), {1, -2, 3}, {}};
  g.connections.push_back({"pair", 0, 0, face({0, 0}, {4, 0}), face({0, 3}, {4, 3}), {1, 2, 3},
                           std::array<double, 3>{0.1, 1.0, 0.0}});  // the shear moves jmax by 0.1
  validate(g);
  const std::string path = temp_path("labels.cgns");
  write_cgns(path, g);
  const CgnsGrid r = read_cgns(path);
  ASSERT_EQ(r.boundaries.size(), 3u);
  EXPECT_EQ(r.boundaries[0].label, long_label);
  EXPECT_EQ(r.boundaries[0].name, "airfoil");
  EXPECT_EQ(r.boundaries[1].label, "");
  EXPECT_EQ(r.boundaries[2].label, "outer boundary, 15 chords out");
  ASSERT_EQ(r.connections.size(), 2u);
  for (std::size_t n = 0; n < 2; ++n) {
    const CgnsConnection& c = r.connections[n];
    const CgnsConnection& w = g.connections[n];
    EXPECT_EQ(c.name, w.name);
    EXPECT_EQ(c.zone, w.zone);
    EXPECT_EQ(c.donor, w.donor);
    EXPECT_EQ(c.range.begin, w.range.begin);
    EXPECT_EQ(c.range.end, w.range.end);
    EXPECT_EQ(c.donor_range.begin, w.donor_range.begin);
    EXPECT_EQ(c.donor_range.end, w.donor_range.end);
    EXPECT_EQ(c.transform, w.transform);
    EXPECT_EQ(bool(c.translation), bool(w.translation));
  }
  std::remove(path.c_str());
  g.boundaries[1].label = std::string("in\0let", 6);
  EXPECT_THROW(validate(g), InputError);
}

TEST(Cgns, ZoneConnectedToItselfAndPeriodicTranslation) {
  // A strip whose jmin points 0..2 meet jmin points 6..4 (a C-grid wake cut), plus a periodic
  // pair imin -> imax one unit along x.
  CgnsGrid g;
  g.zones = {planar_zone("strip", 7, 3, 0.0)};
  CgnsZone& z = g.zones[0];
  for (std::size_t i = 0; i < 7; ++i) {
    z.xyz[(i * 3) * 2] = std::abs(double(i) - 3.0);  // folds back onto itself along j = 0
    z.xyz[(i * 3) * 2 + 1] = 0.0;
  }
  g.connections.push_back({"wake", 0, 0, face({0, 0}, {2, 0}), face({6, 0}, {4, 0}), {-1, -2, 3}, {}});
  CgnsGrid p;
  p.zones = {planar_zone("cell", 4, 3, 0.0)};
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 3; ++j) p.zones[0].xyz[(i * 3 + j) * 2] = 0.7 * double(i) / 3.0 + 0.1 * double(j);
  p.connections.push_back({"periodic", 0, 0, face({0, 0}, {0, 2}), face({3, 0}, {3, 2}), {1, 2, 3},
                           std::array<double, 3>{0.7, 0.0, 0.0}});
  for (const CgnsGrid* grid : {&g, &p}) {
    const std::string path = temp_path("self.cgns");
    write_cgns(path, *grid);
    const CgnsGrid r = read_cgns(path);
    expect_same_coordinates(*grid, r);
    ASSERT_EQ(r.connections.size(), 1u);  // the "_rev" record is the same interface
    const CgnsConnection& c = r.connections[0];
    EXPECT_EQ(c.zone, 0u);
    EXPECT_EQ(c.donor, 0u);
    EXPECT_EQ(c.transform, grid->connections[0].transform);
    EXPECT_EQ(c.range.begin, grid->connections[0].range.begin);
    EXPECT_EQ(c.donor_range.begin, grid->connections[0].donor_range.begin);
    EXPECT_EQ(bool(c.translation), bool(grid->connections[0].translation));
    if (c.translation) {  // stored as float32, refined from the points
      EXPECT_GT(std::abs(double(float(0.7)) - 0.7), 1e-9);
      EXPECT_NEAR((*c.translation)[0], 0.7, 1e-14);
      EXPECT_EQ((*c.translation)[1], 0.0);
    }
    validate(r);
    std::remove(path.c_str());
  }
}

TEST(Cgns, VolumeZoneRoundTrip) {
  CgnsGrid g;
  g.cell_dim = g.phys_dim = 3;
  CgnsZone z{"box", {4, 3, 5}, {}};
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t k = 0; k < 5; ++k) {
        z.xyz.push_back(double(i) + 0.01 * double(k));
        z.xyz.push_back(0.5 * double(j));
        z.xyz.push_back(0.25 * double(k) + 0.001 * double(i * j));
      }
  g.zones = {z};
  g.boundaries.push_back({"bottom", 0, face({0, 0, 0}, {3, 2, 0}), "BCSymmetryPlane", "sym"});
  const std::string path = temp_path("box.cgns");
  write_cgns(path, g);
  const CgnsGrid r = read_cgns(path);
  EXPECT_EQ(r.cell_dim, 3);
  expect_same_coordinates(g, r);
  ASSERT_EQ(r.boundaries.size(), 1u);
  EXPECT_EQ(r.boundaries[0].type, "BCSymmetryPlane");
  EXPECT_EQ(r.boundaries[0].range.end, (std::array<std::int64_t, 3>{3, 2, 0}));
  std::remove(path.c_str());
}

TEST(Cgns, BadGridsAreRefused) {
  auto expect_refused = [](CgnsGrid g, const std::string& fragment) {
    try {
      validate(g);
      ADD_FAILURE() << "accepted a grid that should fail with '" << fragment << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  CgnsGrid g = two_blocks();
  g.boundaries[0].type = "BCNonsense";
  expect_refused(g, "unknown CGNS boundary condition type");
  g = two_blocks();
  g.boundaries[0].range.end[0] = 5;
  expect_refused(g, "leaves zone");
  g = two_blocks();
  g.boundaries[0].range = face({1, 1}, {3, 1});
  expect_refused(g, "not on its boundary");
  g = two_blocks();
  g.connections[0].transform = {1, 2, 3};
  expect_refused(g, "does not match range");
  g = two_blocks();
  g.connections[0].transform = {-1, -2, 3};
  expect_refused(g, "normal");
  g = two_blocks();
  g.connections[0].donor_range = face({0, 0}, {0, 3});
  g.connections[0].transform = {1, 2, 3};
  expect_refused(g, "away from its donor point");
  g = two_blocks();
  g.zones[1].name = "upstream";
  expect_refused(g, "used twice");
  g = two_blocks();
  g.boundaries[1].family = "airfoil";
  expect_refused(g, "used with two types");
  g = two_blocks();
  g.zones[0].xyz[3] = std::nan("");
  expect_refused(g, "upstream");
}

TEST(Cgns, FilesThatCannotBeWrittenOrReadRaiseInputError) {
  EXPECT_THROW(write_cgns(temp_path("no_such_folder/x.cgns"), two_blocks()), InputError);
  EXPECT_THROW(read_cgns(temp_path("missing.cgns")), InputError);
  const std::string text = temp_path("not_cgns.cgns");
  std::ofstream(text) << "this is not a CGNS file\n";
  EXPECT_THROW(read_cgns(text), InputError);
  std::remove(text.c_str());
}
