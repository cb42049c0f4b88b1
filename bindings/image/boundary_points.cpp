#include <pybind11/stl.h>

#include <string>

#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/image/boundary_points.hpp"

namespace meshloom::bindings {

void bind_image_boundary_points(py::module_& m) {
  using Float = py::array_t<float, py::array::c_style | py::array::forcecast>;
  m.def("cylinder_radius_from_peak", [](const py::array_t<double, py::array::c_style | py::array::forcecast>& peak) {
    py::array_t<double> out(peak.request().shape);
    const double* in = peak.data();
    double* to = out.mutable_data();
    for (py::ssize_t n = 0; n < peak.size(); ++n) to[n] = image::cylinder_radius_from_peak(in[n]);
    return out;
  }, py::arg("peak_over_sigma"), "image::cylinder_radius_from_peak, elementwise");
  m.def("correct_for_curvature", [](const py::array_t<double, py::array::c_style | py::array::forcecast>& points,
                                    const py::array_t<double, py::array::c_style | py::array::forcecast>& normals,
                                    std::vector<double> mean_curvature, std::vector<double> width) {
    if (points.ndim() != 2 || points.shape(1) != 3 || normals.ndim() != 2 || normals.shape(1) != 3)
      throw InputError("points and normals must be (n, 3) arrays");
    image::BoundaryPoints b;
    const std::size_t n = std::size_t(points.shape(0));
    if (std::size_t(normals.shape(0)) != n) throw InputError("points and normals differ in number");
    b.points.resize(n);
    b.normals.resize(n);
    for (std::size_t p = 0; p < n; ++p)
      for (int c = 0; c < 3; ++c) {
        b.points[p][c] = points.at(p, c);
        b.normals[p][c] = normals.at(p, c);
      }
    b.mean_curvature = std::move(mean_curvature);
    b.width = std::move(width);
    image::correct_for_curvature(b);
    std::vector<double> out(3 * n);
    for (std::size_t p = 0; p < n; ++p)
      for (int c = 0; c < 3; ++c) out[3 * p + c] = b.points[p][c];
    return adopt(std::move(out), {py::ssize_t(n), 3});
  }, py::arg("points"), py::arg("normals"), py::arg("mean_curvature"), py::arg("width"),
     "image::correct_for_curvature: the points (n, 3) moved out along their normals");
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
