#include <pybind11/stl.h>

#include <map>
#include <string>

#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic_3d.hpp"

namespace meshloom::bindings {
namespace {
structured::Elliptic3dWallMode wall_mode_named(const std::string& name) {
  if (name == "hilgenstock-white") return structured::Elliptic3dWallMode::HilgenstockWhite;
  if (name == "hold") return structured::Elliptic3dWallMode::Hold;
  throw InputError("wall_mode must be 'hilgenstock-white' or 'hold', got '" + name + "'");
}
}  // namespace

void bind_structured_elliptic_3d(py::module_& m) {
  m.def("elliptic_3d", [](const py::handle& initial, std::array<bool, 3> periodic, bool interior_control,
                          int smoothing_passes, double tolerance, int max_iterations, py::object progress,
                          const std::vector<int>& walls, double wall_decay, double first_cell,
                          const std::vector<int>& sliding, bool sliding_edges,
                          double sliding_margin, const std::string& wall_mode, int hold_layers,
                          const std::map<int, std::string>& wall_modes,
                          const std::string& interior_source) {
    auto grid = to_grid3(initial, "initial grid");
    structured::Elliptic3dOptions o;
    o.periodic = periodic;
    for (int w : walls) o.walls.push_back(static_cast<structured::BlockFace>(w));  // range checked in C++
    for (int w : sliding) o.sliding.push_back(static_cast<structured::BlockFace>(w));
    o.sliding_edges = sliding_edges;
    o.sliding_margin = sliding_margin;
    o.wall_decay = wall_decay;
    o.first_cell = first_cell;
    o.wall_mode = wall_mode_named(wall_mode);
    for (const auto& [w, mode] : wall_modes)  // faces checked in C++
      o.wall_modes.emplace_back(static_cast<structured::BlockFace>(w), wall_mode_named(mode));
    o.hold_layers = hold_layers;
    o.interior_control = interior_control;
    if (interior_source == "thomas-middlecoff")
      o.interior_source = structured::InteriorControl::ThomasMiddlecoff;
    else if (interior_source != "initial")
      throw InputError("interior_source must be 'initial' or 'thomas-middlecoff', got '" + interior_source + "'");
    o.smoothing_passes = smoothing_passes;
    o.tolerance = tolerance;
    o.max_iterations = max_iterations;
    o.progress = python_progress(progress);
    structured::Elliptic3dResult r;
    {
      py::gil_scoped_release release;
      r = structured::elliptic_3d(grid, o);
    }
    py::dict out;
    out["iterations"] = r.iterations;
    out["linear_iterations"] = r.linear_iterations;
    out["residual"] = r.residual;
    out["initial_residual"] = r.initial_residual;
    out["converged"] = r.converged;
    out["wall_points"] = r.wall_points;
    out["wall_angle_max_deg"] = r.wall_angle_max_deg;
    out["first_cell_max_error"] = r.first_cell_max_error;
    out["sliding_points"] = r.sliding_points;
    out["sliding_angle_max_deg"] = r.sliding_angle_max_deg;
    out["sliding_edge_points"] = r.sliding_edge_points;
    out["held_points"] = r.held_points;
    out["points"] = to_numpy(std::move(r.grid));
    return out;
  }, py::arg("initial"), py::arg("periodic"), py::arg("interior_control"), py::arg("smoothing_passes"),
     py::arg("tolerance"), py::arg("max_iterations"), py::arg("progress"), py::arg("walls") = std::vector<int>{},
     py::arg("wall_decay") = 0.4, py::arg("first_cell") = 0.0,
     py::arg("sliding") = std::vector<int>{}, py::arg("sliding_edges") = false,
     py::arg("sliding_margin") = 0.0, py::arg("wall_mode") = "hilgenstock-white", py::arg("hold_layers") = 1,
     py::arg("wall_modes") = std::map<int, std::string>{}, py::arg("interior_source") = "initial",
     "3-D elliptic (Winslow) solve from a float64 (ni, nj, nk, 3) initial grid (copied); walls: face numbers "
     "0..5 (i min, i max, j min, j max, k min, k max) under wall control; sliding: face numbers whose points "
     "slide on the face; sliding_edges: their edges slide too; wall_mode 'hilgenstock-white' | 'hold' (the "
     "first hold_layers layers off the walls stay) for every wall not in wall_modes, a dict face number -> "
     "mode; interior_source 'initial' | 'thomas-middlecoff'. Returns a dict with points (float64 (ni, nj, nk, 3)), iterations, linear_iterations, residual, "
     "initial_residual, converged, wall_points, wall_angle_max_deg, first_cell_max_error, sliding_points, "
     "sliding_angle_max_deg, sliding_edge_points, held_points.");
}

}  // namespace meshloom::bindings
