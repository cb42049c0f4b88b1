#include <pybind11/stl.h>

#include "convert.hpp"
#include "meshloom/errors.hpp"
#include "meshloom/image/marching_tetrahedra.hpp"

namespace meshloom::bindings {
namespace {

template <class T>
TriangleSurface contour(const py::array& values, const image::VoxelGeometry& g, double iso, const ProgressCallback& cb) {
  auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(values);
  const T* data = a.data();
  py::gil_scoped_release release;
  return image::marching_tetrahedra(data, g, iso, cb);
}

}  // namespace

void bind_image_marching_tetrahedra(py::module_& m) {
  m.def("marching_tetrahedra", [](const py::array& values, std::array<double, 3> spacing, std::array<double, 3> origin,
                                  std::array<double, 9> direction, double iso, py::object progress) {
    if (values.ndim() != 3) throw InputError("the volume must be a 3-D array indexed [k, j, i], got " + shape_text(values));
    image::VoxelGeometry g;
    g.size = {std::size_t(values.shape(2)), std::size_t(values.shape(1)), std::size_t(values.shape(0))};
    g.spacing = spacing;
    g.origin = origin;
    g.direction = direction;
    auto cb = python_progress(progress);
    const char kind = values.dtype().kind();
    TriangleSurface s;
    // Masks and float32 images are read in place; other numbers as float64 (a copy).
    if (kind == 'b' || (kind == 'u' && values.itemsize() == 1)) s = contour<std::uint8_t>(values, g, iso, cb);
    else if (kind == 'f' && values.itemsize() == 4) s = contour<float>(values, g, iso, cb);
    else if (kind == 'f' || kind == 'i' || kind == 'u') s = contour<double>(values, g, iso, cb);
    else throw InputError("the volume must hold numbers or booleans, got dtype " + std::string(py::str(values.dtype())));
    // The surface's own buffers become the arrays (no copy): one capsule owns both.
    static_assert(sizeof(std::array<double, 3>) == 3 * sizeof(double) && sizeof(std::array<std::int64_t, 3>) == 24);
    auto* owned = new TriangleSurface(std::move(s));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<TriangleSurface*>(p); });
    const auto np = py::ssize_t(owned->points.size()), nt = py::ssize_t(owned->triangles.size());
    py::array_t<double> points({np, py::ssize_t(3)}, np ? owned->points.front().data() : nullptr, free_when_done);
    py::array_t<std::int64_t> triangles({nt, py::ssize_t(3)}, nt ? owned->triangles.front().data() : nullptr,
                                        free_when_done);
    return py::make_tuple(points, triangles);
  }, py::arg("values"), py::arg("spacing"), py::arg("origin"), py::arg("direction"), py::arg("iso"), py::arg("progress"),
     "(points float64 (n, 3) mm, triangles int64 (m, 3), outward) of {values >= iso} by Marching Tetrahedra.");
}

}  // namespace meshloom::bindings
