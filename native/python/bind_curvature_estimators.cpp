// Bindings of surfvol/curvature_estimators.h: one Python function per
// estimator, with the C++ names and options.
#include "bind_common.h"
#include "curvature_result.h"
#include "surfvol/curvature_estimators.h"
#include "surfvol/errors.h"

namespace surfvol::bind {
namespace {

void set_common(EstimatorOptions& o, const std::string& normal_weighting, int threads, const py::object& progress) {
  if (threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
  o.normal_weighting = parse_normal_weighting(normal_weighting);
  o.threads = threads;
  o.progress = wrap_progress(progress);
}

// Runs an estimator without the GIL on arrays converted with the GIL held.
template <class Options, class Estimator>
PyCurvatureResult run(const py::object& vertices, const py::object& triangles, const py::object& normals,
                      const Options& options, Estimator estimator) {
  const MeshArrays mesh = as_mesh(vertices, triangles);
  Doubles normal_storage;
  std::span<const double> given;
  if (!normals.is_none()) {
    normal_storage = as_rows(normals, "normals");
    given = span_of(normal_storage);
  }
  CurvatureResult r;
  {
    py::gil_scoped_release release;
    r = estimator(mesh.view(), given, options);
  }
  return to_python(std::move(r));
}

constexpr const char* kConventions = R"(

vertices (n, 3), triangles (m, 3), normals (n, 3) or None (then estimated
with `normal_weighting`, 'area' or 'angle'). Same conventions as
surfvol.curvature: convex positive with outward normals, k1 >= k2, dir1/dir2
orthonormal and orthogonal to result.normals (the normal the estimator
worked with). progress(fraction) may return False to cancel. Returns a
CurvatureResult; reduced_fits counts the vertices solved with a fallback.)";

std::string doc(const char* what) { return std::string(what) + kConventions; }

}  // namespace

void bind_curvature_estimators(py::module_& m) {
  auto fit = [&m](const char* name, CurvatureResult (*estimator)(MeshView, std::span<const double>, const FitOptions&),
                  const char* what) {
    m.def(
        name,
        [estimator](const py::object& vertices, const py::object& triangles, const py::object& normals,
                    const std::string& normal_weighting, double min_reciprocal_condition, int threads,
                    const py::object& progress) {
          FitOptions o;
          set_common(o, normal_weighting, threads, progress);
          o.min_reciprocal_condition = min_reciprocal_condition;
          return run(vertices, triangles, normals, o, estimator);
        },
        py::arg("vertices"), py::arg("triangles"), py::arg("normals") = py::none(), py::kw_only(),
        py::arg("normal_weighting") = "area", py::arg("min_reciprocal_condition") = FitOptions{}.min_reciprocal_condition,
        py::arg("threads") = 0, py::arg("progress") = py::none(), doc(what).c_str());
  };
  fit("cubic_fit_curvature", cubic_fit_curvature,
      "CF: cubic height-field fit with normals (Goldfeather & Interrante 2004; thesis eq. 3.9).");
  fit("quadratic_fit_curvature", quadratic_fit_curvature,
      "QF: quadratic height-field fit of the 1-ring (Goldfeather & Interrante 2004).");
  fit("quadratic_taylor_curvature", quadratic_taylor_curvature,
      "QT: quadratic Taylor fit over the exponential map (Welch & Witkin 1994).");

  m.def(
      "rusinkiewicz_curvature",
      [](const py::object& vertices, const py::object& triangles, const py::object& normals,
         const std::string& normal_weighting, int threads, const py::object& progress) {
        EstimatorOptions o;
        set_common(o, normal_weighting, threads, progress);
        return run(vertices, triangles, normals, o, rusinkiewicz_curvature);
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("normals") = py::none(), py::kw_only(),
      py::arg("normal_weighting") = "area", py::arg("threads") = 0, py::arg("progress") = py::none(),
      doc("Per-triangle tensors from normal differences, averaged with Voronoi areas (Rusinkiewicz 2004).").c_str());

  m.def(
      "jet_fit_curvature",
      [](const py::object& vertices, const py::object& triangles, const py::object& normals, int degree, int rings,
         double max_condition_number, const std::string& normal_weighting, int threads, const py::object& progress) {
        JetFitOptions o;
        set_common(o, normal_weighting, threads, progress);
        o.degree = degree;
        o.rings = rings;
        o.max_condition_number = max_condition_number;
        return run(vertices, triangles, normals, o, jet_fit_curvature);
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("normals") = py::none(), py::kw_only(), py::arg("degree") = 2,
      py::arg("rings") = 1, py::arg("max_condition_number") = JetFitOptions{}.max_condition_number,
      py::arg("normal_weighting") = "area", py::arg("threads") = 0, py::arg("progress") = py::none(),
      doc("Osculating jet of `degree` (2-4) on the `rings`-ring (Cazals & Pouget 2003, CGAL); neighbourhoods\n"
          "with too few points or ill-conditioned fits grow by rings.")
          .c_str());
}

}  // namespace surfvol::bind
