// meshloom._core: the compiled half of meshloom. One file per area binds that area's functions.
#include <pybind11/pybind11.h>

#include "meshloom/errors.hpp"

namespace py = pybind11;

namespace meshloom::bindings {
void bind_stretching(py::module_& m);
void bind_curves(py::module_& m);
void bind_tfi(py::module_& m);
void bind_domain_vertex(py::module_& m);
void bind_hyperbolic(py::module_& m);
void bind_hyperbolic_3d(py::module_& m);
void bind_marching_tetrahedra(py::module_& m);
void bind_region_growing(py::module_& m);
void bind_boundary_points(py::module_& m);
void bind_loop_removal(py::module_& m);
void bind_fuzzy_connectedness(py::module_& m);
void bind_quality(py::module_& m);
void bind_airfoil_section(py::module_& m);
void bind_successive_layers(py::module_& m);
void bind_elliptic(py::module_& m);
void bind_elliptic_3d(py::module_& m);
void bind_image_contour_volume(py::module_& m);
void bind_surface_delaunay_2d(py::module_& m);
void bind_volume_tetrahedralize_box(py::module_& m);
void bind_cgns(py::module_& m);
}  // namespace meshloom::bindings

PYBIND11_MODULE(_core, m) {
  m.doc() = "meshloom's C++ core (use the meshloom package, not this module directly)";
  auto input_error = py::register_exception<meshloom::InputError>(m, "InputError", PyExc_ValueError);
  input_error.attr("__doc__") = "The input is malformed: shape, dtype, NaN, too few points, corners that do not meet...";
  auto meshing_error = py::register_exception<meshloom::MeshingError>(m, "MeshingError", PyExc_RuntimeError);
  meshing_error.attr("__doc__") = "The input is well formed, but the grid or mesh asked for cannot be built from it.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const meshloom::Cancelled&) {
      PyErr_SetString(PyExc_KeyboardInterrupt, "cancelled");
    }
  });

  auto structured = m.def_submodule("structured", "Structured grid algorithms");
  meshloom::bindings::bind_stretching(structured);
  meshloom::bindings::bind_curves(structured);
  meshloom::bindings::bind_tfi(structured);
  meshloom::bindings::bind_domain_vertex(structured);
  meshloom::bindings::bind_hyperbolic(structured);
  meshloom::bindings::bind_hyperbolic_3d(structured);
  meshloom::bindings::bind_quality(structured);
  meshloom::bindings::bind_successive_layers(structured);
  meshloom::bindings::bind_elliptic(structured);
  meshloom::bindings::bind_elliptic_3d(structured);
  auto airfoil = m.def_submodule("airfoil", "Airfoil sections: NACA 4- and 5-digit sections, contour checks and point redistribution");
  meshloom::bindings::bind_airfoil_section(airfoil);
  auto image = m.def_submodule("image", "Image-to-surface algorithms");
  meshloom::bindings::bind_marching_tetrahedra(image);
  meshloom::bindings::bind_region_growing(image);
  meshloom::bindings::bind_boundary_points(image);
  meshloom::bindings::bind_loop_removal(image);
  meshloom::bindings::bind_fuzzy_connectedness(image);
  meshloom::bindings::bind_image_contour_volume(image);
  auto surface = m.def_submodule("surface", "Triangle-surface algorithms");
  meshloom::bindings::bind_surface_delaunay_2d(surface);
  auto volume = m.def_submodule("volume", "Volume-mesh algorithms");
  meshloom::bindings::bind_volume_tetrahedralize_box(volume);
  auto io = m.def_submodule("io", "Grid file formats that need a C++ library (CGNS)");
  meshloom::bindings::bind_cgns(io);
}
