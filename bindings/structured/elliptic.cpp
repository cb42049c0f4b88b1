#include <pybind11/stl.h>

#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/structured/elliptic.hpp"

namespace meshloom::bindings {

void bind_structured_elliptic(py::module_& m) {
  m.def("elliptic_2d", [](const py::handle& initial, bool periodic_i, std::size_t wake_points, bool wall_control,
                          double first_cell, bool periodic_cut, bool interior_control, int smoothing_passes, double tolerance,
                          int max_iterations, py::object progress, const std::string& wall_mode, double wall_decay,
                          const std::string& interior_source, const std::vector<std::string>& sliding,
                          const std::string& linear_solver, std::array<std::size_t, 2> wall_range,
                          int smoothing_passes_q, const std::vector<std::array<long, 3>>& translated_pairs,
                          std::array<double, 2> translation, std::array<std::size_t, 2> wall_range_top) {
    auto grid = to_grid2(initial, "initial grid");
    structured::EllipticOptions o;
    o.periodic_i = periodic_i;
    o.wake_points = wake_points;
    o.wall_control = wall_control;
    o.first_cell = first_cell;
    o.periodic_cut = periodic_cut;
    o.interior_control = interior_control;
    o.smoothing_passes = smoothing_passes;
    o.smoothing_passes_q = smoothing_passes_q;
    o.tolerance = tolerance;
    o.max_iterations = max_iterations;
    o.progress = python_progress(progress);
    o.wall_decay = wall_decay;
    o.wall_range = wall_range;
    o.wall_range_top = wall_range_top;
    o.translation = translation;
    for (const auto& pair : translated_pairs) {
      if (pair[0] < 0 || pair[1] < 0) throw InputError("translated_pairs: first and last must be >= 0");
      o.translated_pairs.push_back({std::size_t(pair[0]), std::size_t(pair[1]), pair[2]});
    }
    if (wall_mode == "hilgenstock-white")
      o.wall_mode = structured::WallControl::HilgenstockWhite;
    else if (wall_mode == "hold")
      o.wall_mode = structured::WallControl::Hold;
    else
      throw InputError("wall_mode must be 'hilgenstock-white' or 'hold', got '" + wall_mode + "'");
    if (interior_source == "initial")
      o.interior_source = structured::InteriorControl::InitialGrid;
    else if (interior_source == "thomas-middlecoff")
      o.interior_source = structured::InteriorControl::ThomasMiddlecoff;
    else
      throw InputError("interior_source must be 'initial' or 'thomas-middlecoff', got '" + interior_source + "'");
    if (linear_solver == "direct")
      o.linear_solver = structured::LinearSolver::Direct;
    else if (linear_solver == "multigrid")
      o.linear_solver = structured::LinearSolver::Multigrid;
    else
      throw InputError("linear_solver must be 'direct' or 'multigrid', got '" + linear_solver + "'");
    for (const auto& side : sliding) {
      if (side == "i_min") o.sliding.push_back(structured::Side::IMin);
      else if (side == "i_max") o.sliding.push_back(structured::Side::IMax);
      else if (side == "j_min") o.sliding.push_back(structured::Side::JMin);
      else if (side == "j_max") o.sliding.push_back(structured::Side::JMax);
      else throw InputError("sliding sides are 'i_min', 'i_max', 'j_min', 'j_max', got '" + side + "'");
    }
    structured::EllipticResult r;
    {
      py::gil_scoped_release release;
      r = structured::elliptic_2d(grid, o);
    }
    py::dict out;
    out["iterations"] = r.iterations;
    out["factorizations"] = r.factorizations;
    out["residual"] = r.residual;
    out["initial_residual"] = r.initial_residual;
    out["converged"] = r.converged;
    out["wall_angle_max_deg"] = r.wall_angle_max_deg;
    out["first_cell_max_error"] = r.first_cell_max_error;
    out["multigrid"] = r.multigrid;
    out["krylov_iterations"] = r.krylov_iterations;
    out["points"] = to_numpy(std::move(r.grid));
    return out;
  }, py::arg("initial"), py::arg("periodic_i"), py::arg("wake_points"), py::arg("wall_control"),
     py::arg("first_cell"), py::arg("periodic_cut"), py::arg("interior_control"), py::arg("smoothing_passes"), py::arg("tolerance"),
     py::arg("max_iterations"), py::arg("progress"), py::arg("wall_mode") = "hilgenstock-white",
     py::arg("wall_decay") = 0.4, py::arg("interior_source") = "initial", py::arg("sliding") = std::vector<std::string>{},
     py::arg("linear_solver") = "multigrid", py::arg("wall_range") = std::array<std::size_t, 2>{0, 0},
     py::arg("smoothing_passes_q") = -1, py::arg("translated_pairs") = std::vector<std::array<long, 3>>{},
     py::arg("translation") = std::array<double, 2>{0, 0}, py::arg("wall_range_top") = std::array<std::size_t, 2>{0, 0},
     "Elliptic (Winslow) solve from a float64 (ni, nj, 2) initial grid (copied); wall_mode 'hilgenstock-white' | "
     "'hold', interior_source 'initial' | 'thomas-middlecoff', sliding: sides among 'i_min', 'i_max', 'j_min', "
     "'j_max'; linear_solver 'direct' | 'multigrid'; wall_range (i0, i1): the wall part of j = 0 ((0, 0): all); translated_pairs [(first, last, offset)]: j = 0 "
     "points first..last + translation are j = nj - 1 points + offset; wall_range_top: the wall part of j = nj - 1 ((0, 0): none). Returns a dict with points (float64 (ni, nj, 2)), iterations, factorizations, residual, "
     "initial_residual, converged, wall_angle_max_deg, first_cell_max_error, multigrid, krylov_iterations.");
}

}  // namespace meshloom::bindings
