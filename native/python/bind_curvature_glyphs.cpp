// Bindings of surfvol/curvature_glyphs.h: focal-surface boundary curves and
// principal-direction segments as point and segment arrays.
#include "bind_common.h"
#include "curvature_result.h"
#include "surfvol/curvature_glyphs.h"
#include "surfvol/errors.h"

namespace surfvol::bind {
namespace {

struct PyPolylines {
  py::array points, offsets, segments;
};

PyPolylines to_python(Polylines&& lines) {
  std::vector<int32_t> segments = polyline_segments(lines);
  const auto p = py::ssize_t(lines.num_points()), o = py::ssize_t(lines.offsets.size());
  const auto s = py::ssize_t(segments.size() / 2);
  return {to_numpy(std::move(lines.points), {p, 3}), to_numpy(std::move(lines.offsets), {o}),
          to_numpy(std::move(segments), {s, 2})};
}

struct PyGlyphs {
  PyPolylines gauss_positive, gauss_negative, mean_positive, mean_negative, dir1, dir2;
  double scale_gauss, scale_mean, scale_directions;
};

PyGlyphs to_python(CurvatureGlyphs&& g) {
  return {to_python(std::move(g.gauss_positive)), to_python(std::move(g.gauss_negative)),
          to_python(std::move(g.mean_positive)),  to_python(std::move(g.mean_negative)),
          to_python(std::move(g.dir1)),           to_python(std::move(g.dir2)),
          g.scale_gauss,                          g.scale_mean,
          g.scale_directions};
}

GlyphOptions make_options(int subdivisions, int direction_subdivisions, double scale_gauss, double scale_mean, double scale_directions, bool gauss,
                          bool mean, bool directions, const std::string& normal_weighting, int threads,
                          const py::object& progress) {
  GlyphOptions o;
  o.subdivisions = subdivisions;
  o.direction_subdivisions = direction_subdivisions;
  o.scale_gauss = scale_gauss;
  o.scale_mean = scale_mean;
  o.scale_directions = scale_directions;
  o.gauss = gauss;
  o.mean = mean;
  o.directions = directions;
  o.normal_weighting = parse_normal_weighting(normal_weighting);
  o.threads = threads;
  o.progress = wrap_progress(progress);
  return o;
}

}  // namespace

void bind_curvature_glyphs(py::module_& m) {
  py::class_<PyPolylines>(m, "Polylines", "Polylines: points (p, 3); polyline i is points[offsets[i]:offsets[i+1]].")
      .def_readonly("points", &PyPolylines::points)
      .def_readonly("offsets", &PyPolylines::offsets)
      .def_readonly("segments", &PyPolylines::segments, "(s, 2) int32: point pairs joining consecutive points")
      .def("__len__", [](const PyPolylines& p) { return p.offsets.size() - 1; });

  py::class_<PyGlyphs>(m, "CurvatureGlyphs", "Focal-surface curves and principal-direction segments (thesis 3.2.3).")
      .def_readonly("gauss_positive", &PyGlyphs::gauss_positive, "boundary curves of x_K where K > 0 (green)")
      .def_readonly("gauss_negative", &PyGlyphs::gauss_negative, "... where K < 0 (red)")
      .def_readonly("mean_positive", &PyGlyphs::mean_positive, "boundary curves of x_H where H > 0")
      .def_readonly("mean_negative", &PyGlyphs::mean_negative)
      .def_readonly("dir1", &PyGlyphs::dir1, "segments along the direction of k1")
      .def_readonly("dir2", &PyGlyphs::dir2, "segments along the direction of k2")
      .def_readonly("scale_gauss", &PyGlyphs::scale_gauss, "s_K used")
      .def_readonly("scale_mean", &PyGlyphs::scale_mean, "s_H used")
      .def_readonly("scale_directions", &PyGlyphs::scale_directions, "s_L used");

  constexpr const char* kOptions = R"(

subdivisions: pieces per edge of the focal curves (sampling density, 1-64);
direction_subdivisions (triangles only): directions at the interior points of
that grid (1-3: the centroid); scale_gauss, scale_mean,
scale_directions: s_K, s_H, s_L (0: automatic, see curvature_glyphs.h);
gauss, mean, directions: which glyphs to make.)";

  m.def(
      "triangle_curvature_glyphs",
      [](const py::object& vertices, const py::object& triangles, const py::object& normals, int subdivisions,
         int direction_subdivisions, double scale_gauss, double scale_mean, double scale_directions, bool gauss, bool mean, bool directions,
         const std::string& normal_weighting, int threads, const py::object& progress) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        Doubles normal_storage;
        std::span<const double> given;
        if (!normals.is_none()) {
          normal_storage = as_rows(normals, "normals");
          given = span_of(normal_storage);
        }
        const GlyphOptions o = make_options(subdivisions, direction_subdivisions, scale_gauss, scale_mean,
                                            scale_directions, gauss, mean, directions, normal_weighting, threads,
                                            progress);
        CurvatureGlyphs g;
        {
          py::gil_scoped_release release;
          g = triangle_curvature_glyphs(mesh.view(), given, o);
        }
        return to_python(std::move(g));
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("normals") = py::none(), py::kw_only(),
      py::arg("subdivisions") = 4, py::arg("direction_subdivisions") = 1, py::arg("scale_gauss") = 0.0, py::arg("scale_mean") = 0.0,
      py::arg("scale_directions") = 0.0, py::arg("gauss") = true, py::arg("mean") = true,
      py::arg("directions") = true, py::arg("normal_weighting") = "area", py::arg("threads") = 0,
      py::arg("progress") = py::none(),
      (std::string("Glyphs of the normal-based tensor of every independent triangle (normals: (n, 3) or None).") +
       kOptions)
          .c_str());

  m.def(
      "vertex_curvature_glyphs",
      [](const py::object& vertices, const py::object& triangles, const PyCurvatureResult& curvature, int subdivisions,
         double scale_gauss, double scale_mean, double scale_directions, bool gauss, bool mean, bool directions,
         int threads, const py::object& progress) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        const CurvatureResult c = from_python(curvature);
        const GlyphOptions o = make_options(subdivisions, 1, scale_gauss, scale_mean, scale_directions, gauss, mean,
                                            directions, "area", threads, progress);
        CurvatureGlyphs g;
        {
          py::gil_scoped_release release;
          g = vertex_curvature_glyphs(mesh.view(), c, o);
        }
        return to_python(std::move(g));
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("curvature"), py::kw_only(), py::arg("subdivisions") = 4,
      py::arg("scale_gauss") = 0.0, py::arg("scale_mean") = 0.0, py::arg("scale_directions") = 0.0,
      py::arg("gauss") = true, py::arg("mean") = true, py::arg("directions") = true, py::arg("threads") = 0,
      py::arg("progress") = py::none(),
      (std::string("Glyphs of per-vertex curvature (a CurvatureResult of any estimator, or CurvatureTestMesh.exact),\n"
                   "interpolated along the mesh edges.") +
       kOptions)
          .c_str());
}

}  // namespace surfvol::bind
