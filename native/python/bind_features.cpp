// Bindings of surfvol/features.h.
#include "bind_common.h"
#include "surfvol/errors.h"
#include "surfvol/features.h"

namespace surfvol::bind {
namespace {

FeatureOptions make_options(double threshold, const std::string& mode, int closing, int opening, int prune_length,
                            bool boundary_complex, const py::object& progress, FeatureOptions o = {}) {
  if (mode == "percentile") o.threshold_mode = ThresholdMode::Percentile;
  else if (mode == "absolute") o.threshold_mode = ThresholdMode::Absolute;
  else if (mode == "angle") o.threshold_mode = ThresholdMode::Angle;
  else throw InvalidInput("threshold_mode must be 'percentile', 'absolute' or 'angle', got '" + mode + "'");
  o.threshold = threshold;
  o.closing_iterations = closing;
  o.opening_iterations = opening;
  o.prune_length = prune_length;
  o.boundary_complex = boundary_complex;
  o.progress = wrap_progress(progress);
  return o;
}

StrengthScale parse_strength_scale(const std::string& s) {
  if (s == "principal_width") return StrengthScale::PrincipalWidth;
  if (s == "none") return StrengthScale::None;
  if (s == "mean_edge_length") return StrengthScale::MeanEdgeLength;
  if (s == "sqrt_area") return StrengthScale::SqrtArea;
  throw InvalidInput("strength_scale must be 'principal_width', 'none', 'mean_edge_length' or 'sqrt_area', got '" + s +
                     "'");
}

Neighbourhood parse_neighbourhood(const std::string& s) {
  if (s == "ring") return Neighbourhood::Ring;
  if (s == "euclidean") return Neighbourhood::Euclidean;
  if (s == "geodesic") return Neighbourhood::Geodesic;
  throw InvalidInput("neighbourhood must be 'ring', 'euclidean' or 'geodesic', got '" + s + "'");
}

py::list to_list(std::vector<std::vector<int32_t>>&& paths) {
  py::list out;
  for (auto& p : paths) {
    const auto k = py::ssize_t(p.size());
    out.append(to_numpy(std::move(p), {k}));
  }
  return out;
}

py::dict to_python(FeatureResult&& r) {
  const auto n = py::ssize_t(r.lines.size());
  const auto m = py::ssize_t(r.graph.face_patch.size());
  const auto e = py::ssize_t(r.graph.edges.size() / 2);
  py::dict d;
  d["region"] = to_bool_numpy(std::move(r.region));
  d["lines"] = to_bool_numpy(std::move(r.lines));
  d["vertex_class"] = to_numpy(std::move(r.graph.vertex_class), {n});
  d["vertex_node"] = to_numpy(std::move(r.graph.vertex_node), {n});
  d["face_patch"] = to_numpy(std::move(r.graph.face_patch), {m});
  d["edges"] = to_numpy(std::move(r.graph.edges), {e, 2});
  d["nodes"] = to_list(std::move(r.graph.nodes));
  d["arcs"] = to_list(std::move(r.graph.arcs));
  d["branches"] = to_list(std::move(r.graph.branches));
  d["loops"] = to_list(std::move(r.graph.loops));
  d["isolated_lines"] = to_list(std::move(r.graph.isolated_lines));
  d["num_patches"] = r.graph.num_patches;
  d["skeleton_steps"] = r.skeleton_steps;
  return d;
}

// feature_lines_from_curvature: the common keys, on the input mesh, plus the
// strength per input vertex and the refinement actually used.
py::dict curvature_to_python(FeatureResult&& r) {
  const auto n = py::ssize_t(r.strength.size());
  const int levels = r.refinement_levels;
  const auto refined_vertices = r.refined.mesh.mesh.view().num_vertices();
  std::vector<double> strength = std::move(r.strength);
  py::dict d = to_python(std::move(r));
  d["strength"] = to_numpy(std::move(strength), {n});
  d["refinement_levels"] = levels;
  d["refined_vertices"] = levels > 0 ? refined_vertices : std::size_t(n);
  return d;
}

FeatureSet as_region(const py::object& region, std::size_t n) {
  auto a = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(region);
  if (!a || a.ndim() != 1 || std::size_t(a.size()) != n)
    throw InvalidInput("region must be a 1-d boolean array with one entry per vertex (" + std::to_string(n) + ")");
  return FeatureSet(a.data(), a.data() + a.size());
}

}  // namespace

void bind_features(py::module_& m) {
  // Docstrings must outlive the module: static storage.
  static const std::string result_doc = R"(Returns a dict: region, lines (bool per vertex), vertex_class (0 none,
1 line, 2 node, 3 branch end), vertex_node (node index or -1), face_patch
(patch index, -1 inside a node), edges (k, 2) feature edges, nodes, arcs,
branches, loops, isolated_lines (lists of vertex-index arrays, in order),
num_patches, skeleton_steps.)";
  static const std::string from_values_doc =
      "Feature lines from a per-vertex quantity (thesis 3.4): threshold, closing, opening,\n"
      "skeletonize, preprune, prune, feature graph. " + result_doc;
  static const std::string from_curvature_doc =
      "Feature lines of a mesh from its curvature, the thesis' setup (3.4.2) in the core: midpoint refinement\n"
      "(refine_levels, capped at refine_max_vertices), normal-based curvature on the refined mesh, strength\n"
      "max |k| times the 1-ring width (strength_scale), threshold (default: creases sharper than 30 degrees,\n"
      "threshold_mode 'angle'; also 'absolute' or 'percentile' of the strength), optionally the ridge/valley\n"
      "criterion, closing, opening, skeletonize, preprune, prune, feature graph; the result is mapped back to\n"
      "the input mesh. Defaults: surfvol's crease_options(), measured on CAD meshes (docs/features.md).\n" +
      result_doc + "\nAlso: strength (float per input vertex), refinement_levels, refined_vertices.";
  static const std::string from_region_doc =
      "Feature lines from a given (e.g. edited) region: skeletonize, preprune, prune, graph. " + result_doc;

  m.def(
      "feature_lines",
      [](const py::object& vertices, const py::object& triangles, const py::object& values, double threshold,
         const std::string& threshold_mode, int closing, int opening, int prune_length, bool boundary_complex,
         const py::object& progress) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        const Doubles v = as_values(values, "values");
        const FeatureOptions o =
            make_options(threshold, threshold_mode, closing, opening, prune_length, boundary_complex, progress);
        FeatureResult r;
        {
          py::gil_scoped_release release;
          r = feature_lines(mesh.view(), span_of(v), o);
        }
        return to_python(std::move(r));
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("values"), py::kw_only(), py::arg("threshold") = 85.0,
      py::arg("threshold_mode") = "percentile", py::arg("closing") = 1, py::arg("opening") = 0,
      py::arg("prune_length") = 4, py::arg("boundary_complex") = false, py::arg("progress") = py::none(),
      from_values_doc.c_str());

  m.def(
      "feature_lines_from_region",
      [](const py::object& vertices, const py::object& triangles, const py::object& region, int prune_length,
         bool boundary_complex, const py::object& progress) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        const FeatureSet f = as_region(region, std::size_t(mesh.vertices.shape(0)));
        const FeatureOptions o = make_options(0, "absolute", 0, 0, prune_length, boundary_complex, progress);
        FeatureResult r;
        {
          py::gil_scoped_release release;
          r = feature_lines_from_region(mesh.view(), f, o);
        }
        return to_python(std::move(r));
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("region"), py::kw_only(), py::arg("prune_length") = 4,
      py::arg("boundary_complex") = false, py::arg("progress") = py::none(),
      from_region_doc.c_str());

  m.def(
      "feature_lines_from_curvature",
      [](const py::object& vertices, const py::object& triangles, double threshold, const std::string& threshold_mode,
         int closing, int opening, int prune_length, bool boundary_complex, const std::string& strength_scale,
         bool ridge_valley, int refine_levels, std::size_t refine_max_vertices, const std::string& neighbourhood,
         double neighbourhood_radius, const std::string& normal_weighting, int threads, const py::object& progress) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        if (threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
        FeatureOptions o = make_options(threshold, threshold_mode, closing, opening, prune_length, boundary_complex,
                                        progress, crease_options());
        o.strength_scale = parse_strength_scale(strength_scale);
        o.ridge_valley = ridge_valley;
        o.refine_levels = refine_levels;
        o.refine_max_vertices = refine_max_vertices;
        o.neighbourhood = parse_neighbourhood(neighbourhood);
        o.neighbourhood_radius = neighbourhood_radius;
        o.curvature.normal_weighting = parse_normal_weighting(normal_weighting);
        o.curvature.threads = threads;
        FeatureResult r;
        {
          py::gil_scoped_release release;
          r = feature_lines_from_curvature(mesh.view(), o);
        }
        return curvature_to_python(std::move(r));
      },
      py::arg("vertices"), py::arg("triangles"), py::kw_only(), py::arg("threshold") = 30.0,
      py::arg("threshold_mode") = "angle", py::arg("closing") = 1, py::arg("opening") = 0,
      py::arg("prune_length") = 4, py::arg("boundary_complex") = false, py::arg("strength_scale") = "principal_width",
      py::arg("ridge_valley") = false, py::arg("refine_levels") = 3, py::arg("refine_max_vertices") = 1'000'000,
      py::arg("neighbourhood") = "ring", py::arg("neighbourhood_radius") = 2.0, py::arg("normal_weighting") = "area",
      py::arg("threads") = 0, py::arg("progress") = py::none(), from_curvature_doc.c_str());
}

}  // namespace surfvol::bind
