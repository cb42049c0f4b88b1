#include <pybind11/stl.h>

#include <string>

#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/image/boundary_points.hpp"

namespace meshloom::bindings {

void bind_image_boundary_points(py::module_& m) {
  using Float = py::array_t<float, py::array::c_style | py::array::forcecast>;
  m.def("boundary_points", [](const py::array& gi, const py::array& gj, const py::array& gk,
                              std::array<double, 3> spacing, std::array<double, 3> origin,
                              std::array<double, 9> direction, double threshold, const std::string& fit,
                              bool correct_curvature, py::object progress) {
    const py::array* parts[3] = {&gi, &gj, &gk};
    for (const py::array* a : parts) {
      if (a->ndim() != 3) throw InputError("each gradient component must be a 3-D array indexed [k, j, i], got " + shape_text(*a));
      if (a->dtype().kind() != 'f') throw InputError("the gradient must be floating point, got dtype " + std::string(py::str(a->dtype())));
      for (int d = 0; d < 3; ++d)
        if (a->shape(d) != gi.shape(d))
          throw InputError("the gradient components differ in shape: " + shape_text(gi) + " and " + shape_text(*a));
    }
    // float32 C-order arrays are read in place, others copied to float32.
    auto ai = Float::ensure(gi), aj = Float::ensure(gj), ak = Float::ensure(gk);
    image::VoxelGeometry g;
    g.size = {std::size_t(gi.shape(2)), std::size_t(gi.shape(1)), std::size_t(gi.shape(0))};
    g.spacing = spacing;
    g.origin = origin;
    g.direction = direction;
    image::BoundaryOptions options;
    options.threshold = threshold;
    if (fit == "parabola") options.fit = image::BoundaryOptions::Fit::parabola;
    else if (fit == "gaussian") options.fit = image::BoundaryOptions::Fit::gaussian;
    else throw InputError("fit must be 'parabola' or 'gaussian', got '" + fit + "'");
    options.correct_curvature = correct_curvature;
    auto cb = python_progress(progress);
    image::BoundaryPoints b;
    {
      py::gil_scoped_release release;
      b = image::boundary_points(ai.data(), aj.data(), ak.data(), g, options, cb);
    }
    const py::ssize_t n = py::ssize_t(b.points.size());
    std::vector<double> pts(3 * b.points.size()), nrm(3 * b.points.size());
    for (std::size_t p = 0; p < b.points.size(); ++p)
      for (int c = 0; c < 3; ++c) {
        pts[3 * p + c] = b.points[p][c];
        nrm[3 * p + c] = b.normals[p][c];
      }
    return py::make_tuple(adopt(std::move(pts), {n, 3}), adopt(std::move(nrm), {n, 3}), adopt(std::move(b.magnitude), {n}),
                          adopt(std::move(b.mean_curvature), {n}), adopt(std::move(b.width), {n}));
  }, py::arg("gradient_i"), py::arg("gradient_j"), py::arg("gradient_k"), py::arg("spacing"), py::arg("origin"),
     py::arg("direction"), py::arg("threshold"), py::arg("fit"), py::arg("correct_curvature"), py::arg("progress"),
     "(points float64 (n, 3) mm, normals float64 (n, 3) unit, magnitude, mean_curvature (1/mm), width (mm): "
     "float64 (n,)): sub-voxel maxima of the "
     "gradient magnitude along the gradient (non-maximum suppression + parabolic fit). The components are the "
     "derivatives along i, j, k in intensity per mm, 3-D arrays [k, j, i]; non-float32 input is copied.");
}

}  // namespace meshloom::bindings
