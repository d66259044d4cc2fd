// Bindings of surfvol/curvature_evaluation.h: the test meshes with their
// exact curvature, the error measures, and the evaluation's estimators by
// name (the full table is the CLI's `surfvol eval curvature --json`).
#include "bind_common.h"
#include "curvature_result.h"
#include "surfvol/curvature_evaluation.h"
#include "surfvol/errors.h"

namespace surfvol::bind {
namespace {

template <class T>
py::array copy_rows(const std::vector<T>& v, py::ssize_t columns) {
  std::vector<T> copy = v;
  const auto rows = py::ssize_t(v.size()) / columns;
  return columns == 1 ? to_numpy(std::move(copy), {rows}) : to_numpy(std::move(copy), {rows, columns});
}

py::dict errors_dict(const CurvatureErrors& e) {
  py::dict d;
  d["distK"] = e.dist_K;
  d["distH"] = e.dist_H;
  d["distP"] = e.dist_P;
  d["vertices"] = e.vertices;
  d["invalid"] = e.invalid;
  return d;
}

}  // namespace

void bind_curvature_evaluation(py::module_& m) {
  py::class_<TestMesh>(m, "CurvatureTestMesh",
                       "A triangulated analytic surface with its exact curvature (see surfvol.curvature_test_mesh).")
      .def_property_readonly("vertices", [](const TestMesh& t) { return copy_rows(t.mesh.positions, 3); })
      .def_property_readonly("triangles", [](const TestMesh& t) { return copy_rows(t.mesh.triangles, 3); })
      .def_property_readonly("parameters", [](const TestMesh& t) { return copy_rows(t.parameters, 2); },
                             "(n, 2) surface parameters (u, v) of each vertex")
      .def_property_readonly("normals", [](const TestMesh& t) { return copy_rows(t.exact.normals, 3); },
                             "(n, 3) exact unit normals (at the noise-free points)")
      .def_property_readonly("k1", [](const TestMesh& t) { return copy_rows(t.exact.k1, 1); })
      .def_property_readonly("k2", [](const TestMesh& t) { return copy_rows(t.exact.k2, 1); })
      .def_property_readonly("mean", [](const TestMesh& t) { return copy_rows(t.exact.mean, 1); })
      .def_property_readonly("gauss", [](const TestMesh& t) { return copy_rows(t.exact.gauss, 1); })
      .def_property_readonly("dir1", [](const TestMesh& t) { return copy_rows(t.exact.dir1, 3); })
      .def_property_readonly("dir2", [](const TestMesh& t) { return copy_rows(t.exact.dir2, 3); })
      .def_property_readonly("evaluated",
                             [](const TestMesh& t) { return to_bool_numpy(std::vector<uint8_t>(t.evaluated)); },
                             "(n,) bool: vertices the error measures use (2+ edges from a boundary)")
      .def_property_readonly("exact", [](const TestMesh& t) { return to_python(CurvatureResult(t.exact)); },
                             "the exact values as a CurvatureResult (e.g. for vertex_curvature_glyphs)")
      .def_readonly("bbox_diagonal", &TestMesh::bbox_diagonal, "d of the protocol (noise-free mesh)")
      .def("__repr__", [](const TestMesh& t) {
        return "<CurvatureTestMesh " + std::to_string(t.mesh.view().num_vertices()) + " vertices, " +
               std::to_string(t.mesh.view().num_triangles()) + " triangles>";
      });

  m.def(
      "curvature_test_mesh",
      [](const std::string& surface, const std::string& triangulation, std::size_t triangles, uint64_t seed,
         double perturbation, double noise, uint64_t noise_seed) {
        TestMeshOptions o;
        o.surface = parse_test_surface(surface);
        o.triangulation = parse_test_triangulation(triangulation);
        o.triangles = triangles;
        o.seed = seed;
        o.perturbation = perturbation;
        if (!(noise >= 0)) throw InvalidInput("noise must be >= 0 (the protocol's s)");
        TestMesh t;
        {
          py::gil_scoped_release release;
          t = make_test_mesh(o);
          add_normal_noise(t, noise * t.bbox_diagonal / 100, noise_seed);
        }
        return t;
      },
      py::arg("surface") = "torus", py::arg("triangulation") = "grid", py::kw_only(), py::arg("triangles") = 0,
      py::arg("seed") = 1, py::arg("perturbation") = 0.3, py::arg("noise") = 0.0, py::arg("noise_seed") = 1,
      R"(A test mesh of the curvature evaluation (thesis 3.3).

surface: 'torus', 'ellipsoid', 'cubic' or 'sphere'; triangulation: 'grid'
(random diagonal per cell) or 'delaunay' (perturbed grid points);
triangles: target count (0: 20,000 for the torus, 10,000 otherwise).
noise: the protocol's s; vertices move along their exact normal by a length
uniform in [0, s * bbox_diagonal / 100], drawn with noise_seed.)");

  m.def(
      "curvature_errors",
      [](const PyCurvatureResult& estimate, const TestMesh& mesh) {
        return errors_dict(curvature_errors(from_python(estimate), mesh));
      },
      py::arg("estimate"), py::arg("test_mesh"),
      "distK, distH (mean squared differences), distP (mean angle deviation of the principal directions, radians)\n"
      "of an estimate against a test mesh's exact curvature, over its evaluated vertices. Returns a dict.");

  m.def(
      "curvature_distance",
      [](const PyCurvatureResult& a, const PyCurvatureResult& b, const py::object& mask) {
        std::vector<uint8_t> flags;
        if (!mask.is_none()) {
          const auto m8 = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(mask);
          if (!m8 || m8.ndim() != 1) throw InvalidInput("mask must be a 1-d boolean array");
          flags.assign(m8.data(), m8.data() + m8.size());
        }
        return errors_dict(curvature_distance(from_python(a), from_python(b), flags));
      },
      py::arg("a"), py::arg("b"), py::arg("mask") = py::none(),
      "distK, distH, distP between two per-vertex estimates (over mask, or all vertices). Returns a dict.");

  m.def(
      "evaluation_estimators",
      [] {
        py::list out;
        for (const auto& e : evaluation_estimators()) out.append(py::make_tuple(e.name, e.description));
        return out;
      },
      "The estimators of the evaluation as (name, description) pairs.");

  m.def(
      "run_evaluation_estimator",
      [](const std::string& name, const TestMesh& mesh, int threads) {
        if (threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
        CurvatureResult r;
        {
          py::gil_scoped_release release;
          r = run_evaluation_estimator(name, mesh, threads);
        }
        return to_python(std::move(r));
      },
      py::arg("name"), py::arg("test_mesh"), py::kw_only(), py::arg("threads") = 0,
      "Runs an evaluation estimator by name (NP uses the mesh's exact normals).");
}

}  // namespace surfvol::bind
