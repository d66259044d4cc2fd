// Bindings of surfvol/mesh.h.
#include "bind_common.h"
#include "surfvol/errors.h"

namespace surfvol::bind {

void bind_mesh(py::module_& m) {
  m.def(
      "vertex_normals",
      [](const py::object& vertices, const py::object& triangles, const std::string& weighting, int threads) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        const NormalWeighting w = parse_normal_weighting(weighting);
        std::vector<double> n;
        {
          py::gil_scoped_release release;
          n = vertex_normals(mesh.view(), w, threads);
        }
        return to_numpy(std::move(n), {mesh.vertices.shape(0), 3});
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("weighting") = "area", py::arg("threads") = 0,
      "Unit vertex normals, 'area' or 'angle' weighted.");

  m.def(
      "vertex_normals_from_corners",
      [](const py::object& vertices, const py::object& triangles, const py::object& corner_normals) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        const Doubles C = as_rows(corner_normals, "corner_normals");
        auto n = vertex_normals_from_corners(mesh.view(), span_of(C));
        return to_numpy(std::move(n), {mesh.vertices.shape(0), 3});
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("corner_normals"),
      "Unit vertex normals averaged from per-corner normals (3m, 3), e.g. Blender's custom split normals.");

  m.def(
      "read_mesh",
      [](const std::string& path) {
        Mesh mesh = read_mesh(path);
        const auto n = py::ssize_t(mesh.positions.size() / 3), t = py::ssize_t(mesh.triangles.size() / 3);
        return py::make_tuple(to_numpy(std::move(mesh.positions), {n, 3}), to_numpy(std::move(mesh.triangles), {t, 3}));
      },
      py::arg("path"), "Reads OFF, OBJ, PLY, STL; returns (vertices (n, 3) float64, triangles (m, 3) int32).");

  m.def(
      "write_ply",
      [](const std::string& path, const py::object& vertices, const py::object& triangles, const py::dict& properties) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        std::vector<Doubles> keep;
        keep.reserve(properties.size());
        std::vector<VertexProperty> props;
        for (auto [key, value] : properties) {
          const std::string name = py::str(key);
          Doubles a = Doubles::ensure(value);
          if (!a) throw InvalidInput("property '" + name + "' must be numeric");
          keep.push_back(a);
          props.push_back({name, span_of(keep.back()), a.ndim() == 2 ? int(a.shape(1)) : 1});
        }
        write_ply(path, mesh.view(), props);
      },
      py::arg("path"), py::arg("vertices"), py::arg("triangles"), py::arg("properties") = py::dict(),
      "Writes binary PLY with float vertex properties {name: (n,) or (n, k) array}.");

  m.def(
      "diverging_colors",
      [](const py::object& values, double vmin, double vmax) {
        const Doubles v = as_values(values, "values");
        auto c = diverging_colors(span_of(v), vmin, vmax);
        return to_numpy(std::move(c), {v.shape(0), 4});
      },
      py::arg("values"), py::arg("vmin"), py::arg("vmax"), "Blue-white-red RGBA (n, 4) float32, linear.");

  m.def(
      "rainbow_colors",
      [](const py::object& values, double vmin, double vmax) {
        const Doubles v = as_values(values, "values");
        auto c = rainbow_colors(span_of(v), vmin, vmax);
        return to_numpy(std::move(c), {v.shape(0), 4});
      },
      py::arg("values"), py::arg("vmin"), py::arg("vmax"),
      "Blue-cyan-green-yellow-red RGBA (n, 4) float32, linear (the error colours of thesis Figure 8.1).");

  m.def(
      "symmetric_range",
      [](const py::object& values, double percentile) {
        return symmetric_range(span_of(as_values(values, "values")), percentile);
      },
      py::arg("values"), py::arg("percentile") = 98.0, "The percentile of |values| (finite only), for a colour range.");
}

}  // namespace surfvol::bind
