#include "bind_common.h"

#include <limits>

#include "surfvol/errors.h"

namespace surfvol::bind {

Doubles as_rows(const py::handle& obj, const char* what, py::ssize_t columns) {
  Doubles a = Doubles::ensure(obj);
  if (!a) throw InvalidInput(std::string(what) + " must be a numeric array");
  if (a.ndim() != 2 || a.shape(1) != columns)
    throw InvalidInput(std::string(what) + " must have shape (n, " + std::to_string(columns) + "), got " +
                       std::to_string(a.ndim()) + " dimensions" +
                       (a.ndim() == 2 ? " (n, " + std::to_string(a.shape(1)) + ")" : std::string()));
  return a;
}

Doubles as_values(const py::handle& obj, const char* what) {
  Doubles a = Doubles::ensure(obj);
  if (!a || a.ndim() != 1) throw InvalidInput(std::string(what) + " must be a 1-d numeric array");
  return a;
}

Int32s as_triangles(const py::handle& obj, const char* what) {
  py::array any = py::array::ensure(obj);
  if (!any) throw InvalidInput(std::string(what) + " must be an integer array");
  if (any.ndim() != 2 || any.shape(1) != 3) throw InvalidInput(std::string(what) + " must have shape (m, 3)");
  if (py::isinstance<py::array_t<int32_t>>(any) && (any.flags() & py::array::c_style))
    return py::reinterpret_borrow<Int32s>(any);
  if (any.dtype().kind() != 'i' && any.dtype().kind() != 'u')
    throw InvalidInput(std::string(what) + " must hold integers, got dtype " + std::string(py::str(any.dtype())));
  auto wide = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(any);
  Int32s out({any.shape(0), py::ssize_t(3)});
  const int64_t* src = wide.data();
  int32_t* dst = out.mutable_data();
  for (py::ssize_t i = 0; i < 3 * any.shape(0); ++i) {
    if (src[i] < std::numeric_limits<int32_t>::min() || src[i] > std::numeric_limits<int32_t>::max())
      throw InvalidInput(std::string(what) + ": triangle " + std::to_string(i / 3) + " corner " +
                         std::to_string(i % 3) + " has index " + std::to_string(src[i]) + ", outside the int32 range");
    dst[i] = int32_t(src[i]);
  }
  return out;
}

MeshView MeshArrays::view() const { return {span_of(vertices), span_of(triangles)}; }

MeshArrays as_mesh(const py::handle& vertices, const py::handle& triangles) {
  return {as_rows(vertices, "vertices"), as_triangles(triangles)};
}

py::array to_bool_numpy(std::vector<uint8_t>&& v) {
  const auto n = py::ssize_t(v.size());
  return to_numpy(std::move(v), {n}).attr("astype")("bool");
}

ProgressCallback wrap_progress(const py::object& progress) {
  if (progress.is_none()) return {};
  return [progress](double fraction) {
    py::gil_scoped_acquire gil;
    py::object r = progress(fraction);
    return r.is_none() || r.cast<bool>();
  };
}

NormalWeighting parse_normal_weighting(const std::string& s) {
  if (s == "area") return NormalWeighting::Area;
  if (s == "angle") return NormalWeighting::Angle;
  throw InvalidInput("normal_weighting must be 'area' or 'angle', got '" + s + "'");
}

void bind_errors(py::module_& m) {
  auto error = py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  // InvalidInput is both a surfvol.Error and a ValueError, so callers can
  // catch it either way; pybind11's register_exception takes one base only.
  static py::handle invalid_input;
  py::tuple bases = py::make_tuple(error, py::handle(PyExc_ValueError));
  invalid_input = PyErr_NewException("surfvol.InvalidInput", bases.ptr(), nullptr);
  m.attr("InvalidInput") = invalid_input;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      PyErr_SetString(invalid_input.ptr(), e.what());
    }
  });
  py::register_exception<ParseError>(m, "ParseError", error.ptr());
  py::register_exception<Cancelled>(m, "Cancelled", error.ptr());
}

}  // namespace surfvol::bind
