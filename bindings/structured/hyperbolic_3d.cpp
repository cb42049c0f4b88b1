#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/structured/hyperbolic_3d.hpp"

namespace meshloom::bindings {
namespace {

structured::PatchEdge patch_edge(const std::string& name) {
  if (name == "free") return structured::PatchEdge::Free;
  if (name == "constant-x") return structured::PatchEdge::ConstantX;
  if (name == "constant-y") return structured::PatchEdge::ConstantY;
  if (name == "constant-z") return structured::PatchEdge::ConstantZ;
  if (name == "pole") return structured::PatchEdge::Pole;
  throw InputError("edge condition must be 'free', 'constant-x', 'constant-y', 'constant-z' or 'pole', got '" + name +
                   "'");
}

}  // namespace

void bind_structured_hyperbolic_3d(py::module_& m) {
  m.def("hyperbolic_3d", [](const py::handle& surface, const py::handle& distances, bool periodic_i,
                            bool periodic_j, const std::string& i_min, const std::string& i_max,
                            const std::string& j_min, const std::string& j_max, double dissipation,
                            int volume_smoothing, py::object progress) {
    auto s = to_grid2(surface, "surface");
    structured::Hyperbolic3dOptions options;
    options.distances = to_vector(distances, "distances");
    options.periodic_i = periodic_i;
    options.periodic_j = periodic_j;
    options.i_min = patch_edge(i_min);
    options.i_max = patch_edge(i_max);
    options.j_min = patch_edge(j_min);
    options.j_max = patch_edge(j_max);
    options.dissipation = dissipation;
    options.volume_smoothing = volume_smoothing;
    options.progress = python_progress(progress);
    structured::Grid3 grid;
    {
      py::gil_scoped_release release;
      grid = structured::hyperbolic_3d(s, options);
    }
    return to_numpy(std::move(grid));
  }, py::arg("surface"), py::arg("distances"), py::arg("periodic_i"), py::arg("periodic_j"), py::arg("i_min"),
     py::arg("i_max"), py::arg("j_min"), py::arg("j_max"), py::arg("dissipation"), py::arg("volume_smoothing"),
     py::arg("progress"),
     "float64 (ni[+1], nj[+1], nk, 3) grid marched along r_xi x r_eta from a float64 (ni, nj, 3) surface.");
}

}  // namespace meshloom::bindings
