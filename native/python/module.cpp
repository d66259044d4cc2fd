// pybind11 bindings: numpy arrays in and out, no algorithmic logic here.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <string>

#include "surfvol/curvature.h"
#include "surfvol/errors.h"
#include "surfvol/mesh.h"

namespace py = pybind11;
using namespace surfvol;

namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// An (n, 3) float array as a contiguous double array; `what` names it in errors.
Doubles as_rows(const py::handle& obj, const char* what, py::ssize_t columns = 3) {
  Doubles a = Doubles::ensure(obj);
  if (!a) throw InvalidInput(std::string(what) + " must be a numeric array");
  if (a.ndim() != 2 || a.shape(1) != columns)
    throw InvalidInput(std::string(what) + " must have shape (n, " + std::to_string(columns) + "), got " +
                       std::to_string(a.ndim()) + " dimensions" +
                       (a.ndim() == 2 ? " (n, " + std::to_string(a.shape(1)) + ")" : std::string()));
  return a;
}

// Triangles as int32 (m, 3). Other integer types are range-checked before
// narrowing, so an index of 2**32 is an error rather than a wrapped index.
py::array_t<int32_t, py::array::c_style> as_triangles(const py::handle& obj, const char* what = "triangles") {
  py::array any = py::array::ensure(obj);
  if (!any) throw InvalidInput(std::string(what) + " must be an integer array");
  if (any.ndim() != 2 || any.shape(1) != 3)
    throw InvalidInput(std::string(what) + " must have shape (m, 3)");
  if (py::isinstance<py::array_t<int32_t>>(any) && (any.flags() & py::array::c_style))
    return py::reinterpret_borrow<py::array_t<int32_t, py::array::c_style>>(any);
  if (any.dtype().kind() != 'i' && any.dtype().kind() != 'u')
    throw InvalidInput(std::string(what) + " must hold integers, got dtype " + std::string(py::str(any.dtype())));
  auto wide = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(any);
  py::array_t<int32_t, py::array::c_style> out({any.shape(0), py::ssize_t(3)});
  const int64_t* src = wide.data();
  int32_t* dst = out.mutable_data();
  for (py::ssize_t i = 0; i < 3 * any.shape(0); ++i) {
    if (src[i] < std::numeric_limits<int32_t>::min() || src[i] > std::numeric_limits<int32_t>::max())
      throw InvalidInput(std::string(what) + ": triangle " + std::to_string(i / 3) + " corner " + std::to_string(i % 3) +
                         " has index " + std::to_string(src[i]) + ", outside the int32 range");
    dst[i] = int32_t(src[i]);
  }
  return out;
}

std::span<const double> span_of(const Doubles& a) { return {a.data(), std::size_t(a.size())}; }
std::span<const int32_t> span_of(const py::array_t<int32_t, py::array::c_style>& a) {
  return {a.data(), std::size_t(a.size())};
}

// Hands a std::vector to numpy without copying; `shape` must match its size.
template <class T>
py::array to_numpy(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owned->data(), free_when_done);
}

py::ssize_t rows(std::size_t flat_size, std::size_t per_row) { return py::ssize_t(flat_size / per_row); }

NormalWeighting parse_normal_weighting(const std::string& s) {
  if (s == "area") return NormalWeighting::Area;
  if (s == "angle") return NormalWeighting::Angle;
  throw InvalidInput("normal_weighting must be 'area' or 'angle', got '" + s + "'");
}

VertexWeighting parse_vertex_weighting(const std::string& s) {
  if (s == "uniform") return VertexWeighting::Uniform;
  if (s == "area") return VertexWeighting::Area;
  throw InvalidInput("vertex_weighting must be 'uniform' or 'area', got '" + s + "'");
}

// A Python progress callable as a core ProgressCallback: takes the GIL,
// and treats a return of False (not None) as "cancel".
ProgressCallback wrap_progress(const py::object& progress) {
  if (progress.is_none()) return {};
  return [progress](double fraction) {
    py::gil_scoped_acquire gil;
    py::object r = progress(fraction);
    return r.is_none() || r.cast<bool>();
  };
}

CurvatureOptions make_options(const std::string& normal_weighting, const std::string& vertex_weighting,
                              double min_alignment, int threads, const py::object& progress) {
  CurvatureOptions o;
  o.normal_weighting = parse_normal_weighting(normal_weighting);
  o.vertex_weighting = parse_vertex_weighting(vertex_weighting);
  if (!(min_alignment >= 0 && min_alignment < 1)) throw InvalidInput("min_alignment must be in [0, 1)");
  if (threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
  o.min_alignment = min_alignment;
  o.threads = threads;
  o.progress = wrap_progress(progress);
  return o;
}

struct PyCurvatureResult {
  py::array k1, k2, mean, gauss, dir1, dir2, normals, valid;
  std::size_t degenerate_corners, invalid_vertices;
};

struct PyTriangleSamples {
  py::array k1, k2, mean, gauss, dir1, dir2, normal, valid, real_eigenvalues;
};

}  // namespace

PYBIND11_MODULE(_surfvol, m) {
  m.doc() = "surfvol native core (C++): surface and volume analysis from the thesis";
  m.attr("__version__") = SURFVOL_VERSION;

  auto error = py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  // InvalidInput is both a surfvol.Error and a ValueError, so callers can
  // catch it either way; pybind11's register_exception takes one base only.
  static py::handle invalid_input;
  {
    py::tuple bases = py::make_tuple(error, py::handle(PyExc_ValueError));
    invalid_input = PyErr_NewException("surfvol.InvalidInput", bases.ptr(), nullptr);
    m.attr("InvalidInput") = invalid_input;
  }
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      PyErr_SetString(invalid_input.ptr(), e.what());
    }
  });
  py::register_exception<ParseError>(m, "ParseError", error.ptr());
  py::register_exception<Cancelled>(m, "Cancelled", error.ptr());

  py::class_<PyCurvatureResult>(m, "CurvatureResult", "Per-vertex curvature (see surfvol.curvature).")
      .def_readonly("k1", &PyCurvatureResult::k1, "(n,) maximal principal curvature")
      .def_readonly("k2", &PyCurvatureResult::k2, "(n,) minimal principal curvature")
      .def_readonly("mean", &PyCurvatureResult::mean, "(n,) mean curvature H")
      .def_readonly("gauss", &PyCurvatureResult::gauss, "(n,) Gaussian curvature K")
      .def_readonly("dir1", &PyCurvatureResult::dir1, "(n, 3) unit principal direction of k1")
      .def_readonly("dir2", &PyCurvatureResult::dir2, "(n, 3) unit principal direction of k2 (normal x dir1)")
      .def_readonly("normals", &PyCurvatureResult::normals, "(n, 3) the vertex normals used")
      .def_readonly("valid", &PyCurvatureResult::valid, "(n,) bool: False where no triangle was usable (values NaN)")
      .def_readonly("degenerate_corners", &PyCurvatureResult::degenerate_corners)
      .def_readonly("invalid_vertices", &PyCurvatureResult::invalid_vertices)
      .def("__repr__", [](const PyCurvatureResult& r) {
        return "<CurvatureResult " + std::to_string(r.k1.size()) + " vertices, " +
               std::to_string(r.invalid_vertices) + " invalid>";
      });

  py::class_<PyTriangleSamples>(m, "TriangleSamples", "Per-triangle curvature at sample points.")
      .def_readonly("k1", &PyTriangleSamples::k1)
      .def_readonly("k2", &PyTriangleSamples::k2)
      .def_readonly("mean", &PyTriangleSamples::mean)
      .def_readonly("gauss", &PyTriangleSamples::gauss)
      .def_readonly("dir1", &PyTriangleSamples::dir1, "(s, 3) eigenvector of W for k1 (not orthogonal to dir2 in general)")
      .def_readonly("dir2", &PyTriangleSamples::dir2)
      .def_readonly("normal", &PyTriangleSamples::normal, "(s, 3) unit interpolated normal")
      .def_readonly("valid", &PyTriangleSamples::valid)
      .def_readonly("real_eigenvalues", &PyTriangleSamples::real_eigenvalues);

  m.def(
      "curvature",
      [](const py::object& vertices, const py::object& triangles, const py::object& normals,
         const std::string& normal_weighting, const std::string& vertex_weighting, double min_alignment, int threads,
         const py::object& progress) {
        const Doubles V = as_rows(vertices, "vertices");
        const auto F = as_triangles(triangles);
        Doubles N;
        if (!normals.is_none()) N = as_rows(normals, "normals");
        const CurvatureOptions options = make_options(normal_weighting, vertex_weighting, min_alignment, threads, progress);
        CurvatureResult r;
        {
          py::gil_scoped_release release;
          r = vertex_curvature({span_of(V), span_of(F)}, normals.is_none() ? std::span<const double>{} : span_of(N),
                               options);
        }
        const auto n = py::ssize_t(r.k1.size());
        std::vector<bool> valid_bits(r.valid.begin(), r.valid.end());
        PyCurvatureResult out{to_numpy(std::move(r.k1), {n}),
                              to_numpy(std::move(r.k2), {n}),
                              to_numpy(std::move(r.mean), {n}),
                              to_numpy(std::move(r.gauss), {n}),
                              to_numpy(std::move(r.dir1), {n, 3}),
                              to_numpy(std::move(r.dir2), {n, 3}),
                              to_numpy(std::move(r.normals), {n, 3}),
                              to_numpy(std::move(r.valid), {n}).attr("astype")("bool"),
                              r.degenerate_corners,
                              r.invalid_vertices};
        return out;
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("normals") = py::none(), py::kw_only(),
      py::arg("normal_weighting") = "area", py::arg("vertex_weighting") = "uniform", py::arg("min_alignment") = 1e-6,
      py::arg("threads") = 0, py::arg("progress") = py::none(),
      R"(Per-vertex curvature tensor by normal-based estimation (thesis 3.2).

vertices (n, 3) float, triangles (m, 3) int, normals (n, 3) or None (then
estimated with `normal_weighting`: 'area' or 'angle'). The length of given
normals matters (Theorem 3.1 (ii)). vertex_weighting: 'uniform' (thesis) or
'area'. progress(fraction) may return False to cancel (raises Cancelled).
Convex is positive with outward normals. Returns a CurvatureResult.)");

  m.def(
      "triangle_curvature",
      [](const py::object& vertices, const py::object& triangles, const py::object& triangle_ids,
         const py::object& barycentric, const py::object& normals, const std::string& normal_weighting,
         double min_alignment, int threads) {
        const Doubles V = as_rows(vertices, "vertices");
        const auto F = as_triangles(triangles);
        const Doubles B = as_rows(barycentric, "barycentric");
        auto ids = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(triangle_ids);
        if (!ids || ids.ndim() != 1 || ids.size() != B.shape(0))
          throw InvalidInput("triangle_ids must be a 1-d integer array with one entry per barycentric row");
        std::vector<int32_t> ids32(std::size_t(ids.size()));
        for (py::ssize_t i = 0; i < ids.size(); ++i) {
          const int64_t t = ids.data()[i];
          ids32[std::size_t(i)] = t < 0 || t > std::numeric_limits<int32_t>::max() ? -1 : int32_t(t);
        }
        Doubles N;
        if (!normals.is_none()) N = as_rows(normals, "normals");
        const CurvatureOptions options = make_options(normal_weighting, "uniform", min_alignment, threads, py::none());
        TriangleSamples r;
        {
          py::gil_scoped_release release;
          r = sample_triangle_curvature({span_of(V), span_of(F)},
                                        normals.is_none() ? std::span<const double>{} : span_of(N), ids32,
                                        span_of(B), options);
        }
        const auto s = py::ssize_t(r.k1.size());
        return PyTriangleSamples{to_numpy(std::move(r.k1), {s}),
                                 to_numpy(std::move(r.k2), {s}),
                                 to_numpy(std::move(r.mean), {s}),
                                 to_numpy(std::move(r.gauss), {s}),
                                 to_numpy(std::move(r.dir1), {s, 3}),
                                 to_numpy(std::move(r.dir2), {s, 3}),
                                 to_numpy(std::move(r.normal), {s, 3}),
                                 to_numpy(std::move(r.valid), {s}).attr("astype")("bool"),
                                 to_numpy(std::move(r.real_eigenvalues), {s}).attr("astype")("bool")};
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("triangle_ids"), py::arg("barycentric"),
      py::arg("normals") = py::none(), py::kw_only(), py::arg("normal_weighting") = "area",
      py::arg("min_alignment") = 1e-6, py::arg("threads") = 0,
      R"(Curvature of single triangles at barycentric points (s, 3); directions
are the eigenvectors of the non-symmetric W and need not be orthogonal.)");

  m.def(
      "vertex_normals",
      [](const py::object& vertices, const py::object& triangles, const std::string& weighting, int threads) {
        const Doubles V = as_rows(vertices, "vertices");
        const auto F = as_triangles(triangles);
        const NormalWeighting w = parse_normal_weighting(weighting);
        std::vector<double> n;
        {
          py::gil_scoped_release release;
          n = vertex_normals({span_of(V), span_of(F)}, w, threads);
        }
        return to_numpy(std::move(n), {V.shape(0), 3});
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("weighting") = "area", py::arg("threads") = 0,
      "Unit vertex normals, 'area' or 'angle' weighted.");

  m.def(
      "vertex_normals_from_corners",
      [](const py::object& vertices, const py::object& triangles, const py::object& corner_normals) {
        const Doubles V = as_rows(vertices, "vertices");
        const auto F = as_triangles(triangles);
        const Doubles C = as_rows(corner_normals, "corner_normals");
        auto n = vertex_normals_from_corners({span_of(V), span_of(F)}, span_of(C));
        return to_numpy(std::move(n), {V.shape(0), 3});
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("corner_normals"),
      "Unit vertex normals averaged from per-corner normals (3m, 3), e.g. Blender's custom split normals.");

  m.def(
      "read_mesh",
      [](const std::string& path) {
        Mesh mesh = read_mesh(path);
        const auto n = rows(mesh.positions.size(), 3), t = rows(mesh.triangles.size(), 3);
        return py::make_tuple(to_numpy(std::move(mesh.positions), {n, 3}), to_numpy(std::move(mesh.triangles), {t, 3}));
      },
      py::arg("path"), "Reads OFF, OBJ, PLY, STL; returns (vertices (n, 3) float64, triangles (m, 3) int32).");

  m.def(
      "write_ply",
      [](const std::string& path, const py::object& vertices, const py::object& triangles, const py::dict& properties) {
        const Doubles V = as_rows(vertices, "vertices");
        const auto F = as_triangles(triangles);
        std::vector<Doubles> keep;
        std::vector<VertexProperty> props;
        for (auto [key, value] : properties) {
          Doubles a = Doubles::ensure(value);
          if (!a) throw InvalidInput("property '" + py::str(key).cast<std::string>() + "' must be numeric");
          const int components = a.ndim() == 2 ? int(a.shape(1)) : 1;
          keep.push_back(a);
          props.push_back({py::str(key).cast<std::string>(), span_of(keep.back()), components});
        }
        write_ply(path, {span_of(V), span_of(F)}, props);
      },
      py::arg("path"), py::arg("vertices"), py::arg("triangles"), py::arg("properties") = py::dict(),
      "Writes binary PLY with float vertex properties {name: (n,) or (n, k) array}.");

  m.def(
      "diverging_colors",
      [](const py::object& values, double vmin, double vmax) {
        auto v = Doubles::ensure(values);
        if (!v || v.ndim() != 1) throw InvalidInput("values must be a 1-d numeric array");
        auto c = diverging_colors(span_of(v), vmin, vmax);
        return to_numpy(std::move(c), {v.shape(0), 4});
      },
      py::arg("values"), py::arg("vmin"), py::arg("vmax"), "Blue-white-red RGBA (n, 4) float32, linear.");

  m.def(
      "symmetric_range",
      [](const py::object& values, double percentile) {
        auto v = Doubles::ensure(values);
        if (!v || v.ndim() != 1) throw InvalidInput("values must be a 1-d numeric array");
        return symmetric_range(span_of(v), percentile);
      },
      py::arg("values"), py::arg("percentile") = 98.0, "The percentile of |values| (finite only), for a colour range.");
}
