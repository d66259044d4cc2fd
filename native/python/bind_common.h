// Shared helpers of the bindings: numpy conversion and argument checks.
// Bindings contain no algorithmic logic (DESIGN.md).
#pragma once
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <span>
#include <string>
#include <vector>

#include "surfvol/mesh.h"
#include "surfvol/progress.h"

namespace surfvol::bind {
namespace py = pybind11;

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Int32s = py::array_t<int32_t, py::array::c_style>;

// An (n, columns) numeric array as a contiguous double array; `what` names it in errors.
Doubles as_rows(const py::handle& obj, const char* what, py::ssize_t columns = 3);

// A 1-d numeric array as contiguous doubles.
Doubles as_values(const py::handle& obj, const char* what);

// Triangles as int32 (m, 3). Other integer types are range-checked before
// narrowing, so an index of 2**32 is an error rather than a wrapped index.
Int32s as_triangles(const py::handle& obj, const char* what = "triangles");

// vertices (n, 3) and triangles (m, 3) as a MeshView; the arrays in `keep`
// own the memory the view points into.
struct MeshArrays {
  Doubles vertices;
  Int32s triangles;
  MeshView view() const;
};
MeshArrays as_mesh(const py::handle& vertices, const py::handle& triangles);

inline std::span<const double> span_of(const Doubles& a) { return {a.data(), std::size_t(a.size())}; }
inline std::span<const int32_t> span_of(const Int32s& a) { return {a.data(), std::size_t(a.size())}; }

// Hands a std::vector to numpy without copying.
template <class T, class Allocator>
py::array to_numpy(std::vector<T, Allocator>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T, Allocator>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T, Allocator>*>(p); });
  return py::array_t<T>(shape, owned->data(), free_when_done);
}

// uint8 flags as a numpy bool array.
py::array to_bool_numpy(std::vector<uint8_t>&& v);

// A Python progress callable as a core ProgressCallback: takes the GIL and
// treats a return of False (not None) as "cancel".
ProgressCallback wrap_progress(const py::object& progress);

NormalWeighting parse_normal_weighting(const std::string& s);

// One function per capability registers its part of the module.
void bind_errors(py::module_& m);
void bind_mesh(py::module_& m);
void bind_curvature(py::module_& m);
void bind_connectivity(py::module_& m);
void bind_volume(py::module_& m);
void bind_features(py::module_& m);
void bind_curvature_estimators(py::module_& m);
void bind_curvature_evaluation(py::module_& m);
void bind_curvature_glyphs(py::module_& m);
void bind_lineart(py::module_& m);

}  // namespace surfvol::bind
