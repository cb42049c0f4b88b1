#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/structured/quality.hpp"

namespace meshloom::bindings {
namespace {

py::dict summary_dict(const structured::QualitySummary& s) {
  py::dict fields;
  for (const auto& [name, stats] : s.fields) {
    py::dict entry;
    entry["min"] = stats.min;
    entry["mean"] = stats.mean;
    entry["max"] = stats.max;
    fields[py::str(name)] = entry;
  }
  py::dict out;
  out["cells"] = s.cells;
  out["folded"] = s.folded;
  out["nonpositive_corner_jacobians"] = s.nonpositive_corner_jacobians;
  out["fields"] = fields;
  return out;
}

}  // namespace

void bind_structured_quality(py::module_& m) {
  m.def("grid_quality", [](const py::handle& points, py::object progress) {
    auto a = as_double_array(points, "grid points");
    auto callback = python_progress(progress);
    structured::GridQuality q;
    if (a.ndim() == 3 && (a.shape(2) == 2 || a.shape(2) == 3)) {
      auto grid = to_grid2(a, "grid points");
      py::gil_scoped_release release;
      q = structured::grid_quality(grid, callback);
    } else if (a.ndim() == 4 && a.shape(3) == 3) {
      auto grid = to_grid3(a, "grid points");
      py::gil_scoped_release release;
      q = structured::grid_quality(grid, callback);
    } else {
      throw InputError("grid points must have shape (ni, nj, 2), (ni, nj, 3) or (ni, nj, nk, 3), got " +
                       shape_text(a));
    }
    const std::vector<py::ssize_t> shape(q.shape.begin(), q.shape.end());
    py::dict fields;
    for (auto& [name, values] : q.fields()) fields[py::str(name)] = adopt(std::move(*values), shape);
    py::dict out;
    out["fields"] = fields;
    out["summary"] = summary_dict(q.summary);
    return out;
  }, py::arg("points"), py::arg("progress"),
     "Per-cell quality of a float64 (ni, nj, 2|3) or (ni, nj, nk, 3) grid (copied): a dict with\n"
     "'fields' (name -> float64 array of shape (ni-1, nj-1[, nk-1])) and 'summary' (cells, folded,\n"
     "nonpositive_corner_jacobians, fields: name -> {min, mean, max}).");
}

}  // namespace meshloom::bindings
