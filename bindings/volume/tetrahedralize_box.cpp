#include <pybind11/stl.h>

#include "convert.hpp"
#include "meshloom/volume/tetrahedralize_box.hpp"

namespace meshloom::bindings {

void bind_volume_tetrahedralize_box(py::module_& m) {
  m.def("tetrahedralize_box", [](std::array<double, 3> lo, std::array<double, 3> hi, double max_volume) {
    TetMesh mesh;
    {
      py::gil_scoped_release release;
      mesh = volume::tetrahedralize_box(lo, hi, max_volume);
    }
    return py::make_tuple(rows_to_numpy(mesh.points), rows_to_numpy(mesh.tets));
  }, py::arg("lo"), py::arg("hi"), py::arg("max_volume"),
     "(points float64 (n, 3), tets int64 (m, 4)) filling the box [lo, hi] (TetGen).");
}

}  // namespace meshloom::bindings
