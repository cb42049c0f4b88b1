#include <pybind11/stl.h>

#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/io/cgns.hpp"

namespace meshloom::bindings {
namespace {

// A Python value as T, or InputError naming `what`.
template <class T>
T as(const py::handle& value, const std::string& what) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw InputError(what + " has the wrong type (" + std::string(py::str(py::type::of(value).attr("__name__"))) + ")");
  }
}

py::handle item(const py::dict& d, const char* key, const std::string& what) {
  if (!d.contains(key)) throw InputError(what + " lacks the entry '" + key + "'");
  return d[key];
}

io::CgnsRange to_range(const py::dict& d, const char* begin, const char* end, int cell_dim, const std::string& what) {
  const auto b = as<std::vector<std::int64_t>>(item(d, begin, what), what + " " + begin);
  const auto e = as<std::vector<std::int64_t>>(item(d, end, what), what + " " + end);
  if (b.size() != std::size_t(cell_dim) || e.size() != std::size_t(cell_dim))
    throw InputError(what + ": ranges need " + std::to_string(cell_dim) + " indices");
  io::CgnsRange r;
  std::copy(b.begin(), b.end(), r.begin.begin());
  std::copy(e.begin(), e.end(), r.end.begin());
  return r;
}

std::size_t to_index(const py::handle& value, const std::string& what) {
  const auto v = as<long long>(value, what);
  if (v < 0) throw InputError(what + " must not be negative");
  return std::size_t(v);
}

py::list indices(const std::array<std::int64_t, 3>& v, int cell_dim) {
  py::list out;
  for (int n = 0; n < cell_dim; ++n) out.append(v[n]);
  return out;
}

io::CgnsGrid to_grid(int cell_dim, int phys_dim, const py::list& zones, const py::list& connections,
                     const py::list& boundaries) {
  io::CgnsGrid g;
  g.cell_dim = cell_dim;
  g.phys_dim = phys_dim;
  if (cell_dim != 2 && cell_dim != 3) throw InputError("cell_dim must be 2 or 3");
  for (std::size_t z = 0; z < zones.size(); ++z) {
    const std::string what = "zone " + std::to_string(z);
    const auto pair = as<py::tuple>(zones[z], what);
    if (pair.size() != 2) throw InputError(what + " must be a (name, points) pair");
    io::CgnsZone zone;
    zone.name = as<std::string>(pair[0], what + " name");
    auto a = as_double_array(pair[1], "zone '" + zone.name + "' points");
    if (a.ndim() != cell_dim + 1 || a.shape(cell_dim) != phys_dim)
      throw InputError("zone '" + zone.name + "' points must have " + std::to_string(cell_dim) + " index axes and " +
                       std::to_string(phys_dim) + " coordinates, got shape " + shape_text(a));
    for (int n = 0; n < cell_dim; ++n) zone.shape.push_back(std::size_t(a.shape(n)));
    zone.xyz.assign(a.data(), a.data() + a.size());
    g.zones.push_back(std::move(zone));
  }
  for (std::size_t n = 0; n < connections.size(); ++n) {
    const std::string what = "connection " + std::to_string(n);
    const auto d = as<py::dict>(connections[n], what);
    io::CgnsConnection c;
    c.name = as<std::string>(item(d, "name", what), what + " name");
    c.zone = to_index(item(d, "zone", what), what + " zone");
    c.donor = to_index(item(d, "donor", what), what + " donor");
    c.range = to_range(d, "begin", "end", cell_dim, what);
    c.donor_range = to_range(d, "donor_begin", "donor_end", cell_dim, what);
    const auto t = as<std::vector<int>>(item(d, "transform", what), what + " transform");
    if (t.size() != std::size_t(cell_dim))
      throw InputError(what + ": transform needs " + std::to_string(cell_dim) + " entries");
    std::copy(t.begin(), t.end(), c.transform.begin());
    if (d.contains("translation") && !d["translation"].is_none()) {
      const auto v = as<std::vector<double>>(d["translation"], what + " translation");
      if (v.size() != std::size_t(phys_dim))
        throw InputError(what + ": translation needs " + std::to_string(phys_dim) + " components");
      std::array<double, 3> shift{};
      std::copy(v.begin(), v.end(), shift.begin());
      c.translation = shift;
    }
    g.connections.push_back(std::move(c));
  }
  for (std::size_t n = 0; n < boundaries.size(); ++n) {
    const std::string what = "boundary " + std::to_string(n);
    const auto d = as<py::dict>(boundaries[n], what);
    io::CgnsBoundary b;
    b.name = as<std::string>(item(d, "name", what), what + " name");
    b.zone = to_index(item(d, "zone", what), what + " zone");
    b.range = to_range(d, "begin", "end", cell_dim, what);
    b.type = as<std::string>(item(d, "type", what), what + " type");
    b.family = as<std::string>(item(d, "family", what), what + " family");
    if (d.contains("label")) b.label = as<std::string>(d["label"], what + " label");
    g.boundaries.push_back(std::move(b));
  }
  return g;
}

py::dict to_dict(io::CgnsGrid&& g) {
  const int cd = g.cell_dim;
  py::list zones, connections, boundaries;
  for (auto& z : g.zones) {
    std::vector<py::ssize_t> shape(z.shape.begin(), z.shape.end());
    shape.push_back(g.phys_dim);
    zones.append(py::make_tuple(z.name, adopt(std::move(z.xyz), shape)));
  }
  for (const auto& c : g.connections) {
    py::dict d;
    d["name"] = c.name;
    d["zone"] = c.zone;
    d["donor"] = c.donor;
    d["begin"] = indices(c.range.begin, cd);
    d["end"] = indices(c.range.end, cd);
    d["donor_begin"] = indices(c.donor_range.begin, cd);
    d["donor_end"] = indices(c.donor_range.end, cd);
    py::list t;
    for (int n = 0; n < cd; ++n) t.append(c.transform[n]);
    d["transform"] = t;
    if (c.translation) {
      py::list shift;
      for (int k = 0; k < g.phys_dim; ++k) shift.append((*c.translation)[k]);
      d["translation"] = shift;
    } else {
      d["translation"] = py::none();
    }
    connections.append(d);
  }
  for (const auto& b : g.boundaries) {
    py::dict d;
    d["name"] = b.name;
    d["zone"] = b.zone;
    d["begin"] = indices(b.range.begin, cd);
    d["end"] = indices(b.range.end, cd);
    d["type"] = b.type;
    d["family"] = b.family;
    d["label"] = b.label;
    boundaries.append(d);
  }
  py::dict out;
  out["cell_dim"] = g.cell_dim;
  out["phys_dim"] = g.phys_dim;
  out["zones"] = zones;
  out["connections"] = connections;
  out["boundaries"] = boundaries;
  return out;
}

}  // namespace

void bind_io_cgns(py::module_& m) {
  m.def("write_cgns", [](const std::string& path, int cell_dim, int phys_dim, const py::list& zones,
                         const py::list& connections, const py::list& boundaries) {
    auto grid = to_grid(cell_dim, phys_dim, zones, connections, boundaries);
    py::gil_scoped_release release;
    io::write_cgns(path, grid);
  }, py::arg("path"), py::arg("cell_dim"), py::arg("phys_dim"), py::arg("zones"), py::arg("connections"),
     py::arg("boundaries"),
     "Write a CGNS file (points are copied). zones: list of (name, float64 array (ni, nj[, nk], phys_dim));\n"
     "connections: dicts name, zone, donor, begin, end, donor_begin, donor_end (0-based inclusive point\n"
     "indices, cell_dim each), transform (cell_dim signed axes), translation (None or phys_dim floats);\n"
     "boundaries: dicts name, zone, begin, end, type (CGNS BCType name), family, and optionally label (the\n"
     "patch's own name, any length; '' or absent: none). Connections are read back in this order, from the\n"
     "zone they were given for.");

  m.def("read_cgns", [](const std::string& path) {
    io::CgnsGrid grid;
    {
      py::gil_scoped_release release;
      grid = io::read_cgns(path);
    }
    return to_dict(std::move(grid));
  }, py::arg("path"),
     "The first base of a CGNS file as a dict: cell_dim, phys_dim, zones, connections, boundaries\n"
     "(the layout write_cgns takes; zone points are float64 arrays (ni, nj[, nk], phys_dim)).");
}

}  // namespace meshloom::bindings
