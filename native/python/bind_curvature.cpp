// Bindings of surfvol/curvature.h.
#include "bind_common.h"
#include "curvature_result.h"
#include "surfvol/curvature.h"
#include "surfvol/errors.h"

namespace surfvol::bind {
namespace {

VertexWeighting parse_vertex_weighting(const std::string& s) {
  if (s == "uniform") return VertexWeighting::Uniform;
  if (s == "area") return VertexWeighting::Area;
  throw InvalidInput("vertex_weighting must be 'uniform' or 'area', got '" + s + "'");
}

CurvatureOptions make_options(const std::string& normal_weighting, const std::string& vertex_weighting,
                              double min_alignment, int threads, const py::object& progress) {
  if (!(min_alignment >= 0 && min_alignment < 1)) throw InvalidInput("min_alignment must be in [0, 1)");
  if (threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
  CurvatureOptions o;
  o.normal_weighting = parse_normal_weighting(normal_weighting);
  o.vertex_weighting = parse_vertex_weighting(vertex_weighting);
  o.min_alignment = min_alignment;
  o.threads = threads;
  o.progress = wrap_progress(progress);
  return o;
}

std::span<const double> optional_normals(const py::object& normals, Doubles& storage) {
  if (normals.is_none()) return {};
  storage = as_rows(normals, "normals");
  return span_of(storage);
}

struct PyTriangleSamples {
  py::array k1, k2, mean, gauss, dir1, dir2, normal, valid, real_eigenvalues;
};

std::vector<double> copy_values(const py::array& a, std::size_t expected, const char* what) {
  const Doubles d = Doubles::ensure(a);
  if (!d || std::size_t(d.size()) != expected)
    throw InvalidInput(std::string("CurvatureResult.") + what + " must hold " + std::to_string(expected) + " values");
  return {d.data(), d.data() + d.size()};
}

}  // namespace

PyCurvatureResult to_python(CurvatureResult&& r) {
  const auto n = py::ssize_t(r.k1.size());
  return {to_numpy(std::move(r.k1), {n}),         to_numpy(std::move(r.k2), {n}),
          to_numpy(std::move(r.mean), {n}),       to_numpy(std::move(r.gauss), {n}),
          to_numpy(std::move(r.dir1), {n, 3}),    to_numpy(std::move(r.dir2), {n, 3}),
          to_numpy(std::move(r.normals), {n, 3}), to_bool_numpy(std::move(r.valid)),
          r.degenerate_corners,                   r.invalid_vertices,
          r.reduced_fits};
}

CurvatureResult from_python(const PyCurvatureResult& p) {
  const auto n = std::size_t(p.k1.size());
  CurvatureResult r;
  r.k1 = copy_values(p.k1, n, "k1");
  r.k2 = copy_values(p.k2, n, "k2");
  r.mean = copy_values(p.mean, n, "mean");
  r.gauss = copy_values(p.gauss, n, "gauss");
  r.dir1 = copy_values(p.dir1, 3 * n, "dir1");
  r.dir2 = copy_values(p.dir2, 3 * n, "dir2");
  r.normals = copy_values(p.normals, 3 * n, "normals");
  const auto valid = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(p.valid);
  if (!valid || std::size_t(valid.size()) != n) throw InvalidInput("CurvatureResult.valid must hold one flag per vertex");
  r.valid.assign(valid.data(), valid.data() + n);
  r.degenerate_corners = p.degenerate_corners;
  r.invalid_vertices = p.invalid_vertices;
  r.reduced_fits = p.reduced_fits;
  return r;
}

void bind_curvature(py::module_& m) {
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
      .def_readonly("reduced_fits", &PyCurvatureResult::reduced_fits,
                    "least-squares estimators: vertices solved with a reduced basis or more samples")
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
        const MeshArrays mesh = as_mesh(vertices, triangles);
        Doubles normal_storage;
        const auto given_normals = optional_normals(normals, normal_storage);
        const CurvatureOptions options = make_options(normal_weighting, vertex_weighting, min_alignment, threads, progress);
        CurvatureResult r;
        {
          py::gil_scoped_release release;
          r = vertex_curvature(mesh.view(), given_normals, options);
        }
        return to_python(std::move(r));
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
        const MeshArrays mesh = as_mesh(vertices, triangles);
        const Doubles B = as_rows(barycentric, "barycentric");
        auto ids = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(triangle_ids);
        if (!ids || ids.ndim() != 1 || ids.size() != B.shape(0))
          throw InvalidInput("triangle_ids must be a 1-d integer array with one entry per barycentric row");
        // Out-of-range ids become -1, which the core reports with the sample index.
        std::vector<int32_t> ids32(std::size_t(ids.size()));
        for (py::ssize_t i = 0; i < ids.size(); ++i) {
          const int64_t t = ids.data()[i];
          ids32[std::size_t(i)] = t < 0 || t > std::numeric_limits<int32_t>::max() ? -1 : int32_t(t);
        }
        Doubles normal_storage;
        const auto given_normals = optional_normals(normals, normal_storage);
        const CurvatureOptions options = make_options(normal_weighting, "uniform", min_alignment, threads, py::none());
        TriangleSamples r;
        {
          py::gil_scoped_release release;
          r = sample_triangle_curvature(mesh.view(), given_normals, ids32, span_of(B), options);
        }
        const auto s = py::ssize_t(r.k1.size());
        return PyTriangleSamples{to_numpy(std::move(r.k1), {s}),        to_numpy(std::move(r.k2), {s}),
                                 to_numpy(std::move(r.mean), {s}),      to_numpy(std::move(r.gauss), {s}),
                                 to_numpy(std::move(r.dir1), {s, 3}),   to_numpy(std::move(r.dir2), {s, 3}),
                                 to_numpy(std::move(r.normal), {s, 3}), to_bool_numpy(std::move(r.valid)),
                                 to_bool_numpy(std::move(r.real_eigenvalues))};
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("triangle_ids"), py::arg("barycentric"),
      py::arg("normals") = py::none(), py::kw_only(), py::arg("normal_weighting") = "area",
      py::arg("min_alignment") = 1e-6, py::arg("threads") = 0,
      R"(Curvature of single triangles at barycentric points (s, 3); directions
are the eigenvectors of the non-symmetric W and need not be orthogonal.)");
}

}  // namespace surfvol::bind
