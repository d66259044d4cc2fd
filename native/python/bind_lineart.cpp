// Bindings of the line-art capability (curvature_lines.h, lineart_camera.h,
// vector_drawing.h): lines of curvature, hatching for a view, SVG/PDF.
#include <optional>

#include "bind_common.h"
#include "curvature_result.h"
#include "surfvol/curvature.h"
#include "surfvol/curvature_lines.h"
#include "surfvol/errors.h"
#include "surfvol/fishbone_hatching.h"
#include "surfvol/frame_buffer.h"
#include "surfvol/lineart_camera.h"
#include "surfvol/vector_drawing.h"

namespace surfvol::bind {
namespace {

template <class T>
py::array copy_numpy(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  return to_numpy(std::vector<T>(v), std::move(shape));
}

std::array<double, 3> as_vec3(const py::handle& obj, const char* what) {
  const Doubles a = as_values(obj, what);
  if (a.size() != 3) throw InvalidInput(std::string(what) + " must have 3 components");
  return {a.data()[0], a.data()[1], a.data()[2]};
}

std::vector<uint8_t> as_bytes(const std::vector<LineFamily>& v) {
  std::vector<uint8_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = uint8_t(v[i]);
  return out;
}
std::vector<uint8_t> as_bytes(const std::vector<StrokeLayer>& v) {
  std::vector<uint8_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = uint8_t(v[i]);
  return out;
}

// A CurvatureResult argument, or nothing for None (the caller estimates it then, without the GIL).
std::optional<CurvatureResult> optional_curvature(const py::object& curvature) {
  if (curvature.is_none()) return std::nullopt;
  return from_python(curvature.cast<const PyCurvatureResult&>());
}

BufferFilter parse_filter(const std::string& s) {
  if (s == "none") return BufferFilter::None;
  if (s == "gaussian") return BufferFilter::Gaussian;
  if (s == "median") return BufferFilter::Median;
  throw InvalidInput("filter must be 'none', 'gaussian' or 'median', got '" + s + "'");
}

// The camera of surfvol.hatch / surfvol.frame_buffer: the default framing with the given overrides.
DrawingCamera make_camera(MeshView mesh, const py::object& eye, const py::object& target, const py::object& up,
                          double fov, bool orthographic, double ortho_height, int width, int height) {
  DrawingCamera c = frame_bounding_box(mesh, width, height, fov, orthographic);
  if (!eye.is_none()) c.eye = as_vec3(eye, "eye");
  if (!target.is_none()) c.target = as_vec3(target, "target");
  if (!up.is_none()) c.up = as_vec3(up, "up");
  if (ortho_height > 0) c.ortho_height = ortho_height;
  return c;
}

// The options of surfvol.frame_buffer, shared with surfvol.fishbone_hatching.
FrameBufferOptions frame_buffer_options(MeshView mesh, const py::object& eye, const py::object& target,
                                        const py::object& up, double fov, bool orthographic, double ortho_height,
                                        int width, int height, const py::object& light, double ambient,
                                        const std::string& filter, double filter_radius) {
  FrameBufferOptions o;
  o.camera = make_camera(mesh, eye, target, up, fov, orthographic, ortho_height, width, height);
  if (!light.is_none()) o.light = as_vec3(light, "light");
  o.ambient = ambient;
  o.filter = parse_filter(filter);
  o.filter_radius = filter_radius;
  return o;
}

// Pixel positions (k, 2) as (x, y) pairs; None: none.
std::vector<std::array<double, 2>> pixel_points(const py::object& points, const char* what) {
  std::vector<std::array<double, 2>> out;
  if (points.is_none()) return out;
  const Doubles p = as_rows(points, what, 2);
  for (std::size_t k = 0; k + 1 < std::size_t(p.size()); k += 2) out.push_back({p.data()[k], p.data()[k + 1]});
  return out;
}

}  // namespace

void bind_lineart(py::module_& m) {
  py::class_<CurvatureLines>(m, "CurvatureLines",
                             "Lines of curvature traced on a mesh (surfvol.curvature_lines); points (p, 3), "
                             "line i is points[offsets[i]:offsets[i+1]].")
      .def_property_readonly("points", [](const CurvatureLines& l) {
        return copy_numpy(l.lines.points, {py::ssize_t(l.lines.num_points()), 3});
      })
      .def_property_readonly("offsets", [](const CurvatureLines& l) {
        return copy_numpy(l.lines.offsets, {py::ssize_t(l.lines.offsets.size())});
      })
      .def_property_readonly("normals", [](const CurvatureLines& l) {
        return copy_numpy(l.normals, {py::ssize_t(l.lines.num_points()), 3});
      }, "(p, 3) interpolated unit vertex normals")
      .def_property_readonly("arc", [](const CurvatureLines& l) { return copy_numpy(l.arc, {py::ssize_t(l.arc.size())}); },
                             "(p,) signed arc length from the line's seed")
      .def_property_readonly("family", [](const CurvatureLines& l) {
        return to_numpy(as_bytes(l.family), {py::ssize_t(l.family.size())});
      }, "(lines,) uint8: 0 max-curvature line (along dir1), 1 min-curvature line (dir2)")
      .def_property_readonly("seed_points", [](const CurvatureLines& l) {
        return copy_numpy(l.seed_points, {py::ssize_t(l.seed_points.size())});
      }, "(lines,) global point index of each line's seed")
      .def_readonly("separation", &CurvatureLines::separation)
      .def_readonly("max_length", &CurvatureLines::max_length)
      .def_readonly("step", &CurvatureLines::step)
      .def_readonly("min_length", &CurvatureLines::min_length)
      .def_readonly("seeds_tried", &CurvatureLines::seeds_tried)
      .def_readonly("seeds_rejected", &CurvatureLines::seeds_rejected)
      .def("__len__", &CurvatureLines::size);

  py::class_<Drawing>(m, "Drawing",
                      "Strokes of a line drawing (surfvol.hatch): points (p, 2) in pixels (y down), points3d (p, 3), "
                      "depth, widths, world_widths (p,), stroke i is [offsets[i], offsets[i+1]), layers (strokes,) uint8: "
                      "0 silhouettes, 1 hatches, 2 cross hatches, 3 feature lines.")
      .def_readonly("width", &Drawing::width)
      .def_readonly("height", &Drawing::height)
      .def_property_readonly("points", [](const Drawing& d) { return copy_numpy(d.points, {py::ssize_t(d.num_points()), 2}); })
      .def_property_readonly("points3d", [](const Drawing& d) { return copy_numpy(d.points3d, {py::ssize_t(d.num_points()), 3}); })
      .def_property_readonly("depth", [](const Drawing& d) { return copy_numpy(d.depth, {py::ssize_t(d.num_points())}); })
      .def_property_readonly("widths", [](const Drawing& d) { return copy_numpy(d.widths, {py::ssize_t(d.num_points())}); })
      .def_property_readonly("world_widths", [](const Drawing& d) { return copy_numpy(d.world_widths, {py::ssize_t(d.num_points())}); },
                             "(p,) stroke widths in world units at each point's depth")
      .def_property_readonly("offsets", [](const Drawing& d) { return copy_numpy(d.offsets, {py::ssize_t(d.offsets.size())}); })
      .def_property_readonly("bands", [](const Drawing& d) {
        return copy_numpy(d.bands.empty() ? std::vector<double>(d.size(), 0.0) : d.bands, {py::ssize_t(d.size())});
      }, "(strokes,) width of the white band drawn under each stroke first (fishbone hatches; 0: none)")
      .def_property_readonly("layers", [](const Drawing& d) {
        return to_numpy(as_bytes(d.layers), {py::ssize_t(d.layers.size())});
      })
      .def("svg", [](const Drawing& d) { return svg_string(d); }, "the drawing as an SVG document (str)")
      .def("pdf", [](const Drawing& d) { return py::bytes(pdf_string(d)); }, "the drawing as a PDF 1.4 file (bytes)")
      .def("write_svg", [](const Drawing& d, const std::string& path) { write_svg(path, d); }, py::arg("path"))
      .def("write_pdf", [](const Drawing& d, const std::string& path) { write_pdf(path, d); }, py::arg("path"))
      .def("__len__", &Drawing::size);

  m.def(
      "curvature_lines",
      [](const py::object& vertices, const py::object& triangles, const py::object& curvature, double separation,
         double max_length, double step, double min_length, double umbilic, int num_seeds, uint64_t seed,
         bool max_family, bool min_family, const py::object& progress) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        CurvatureLineOptions o;
        o.separation = separation;
        o.max_length = max_length;
        o.step = step;
        o.min_length = min_length;
        o.umbilic = umbilic;
        o.num_seeds = num_seeds;
        o.seed = seed;
        o.max_family = max_family;
        o.min_family = min_family;
        o.progress = wrap_progress(progress);
        std::optional<CurvatureResult> given = optional_curvature(curvature);
        py::gil_scoped_release release;
        return curvature_lines(mesh.view(), given ? *given : vertex_curvature(mesh.view(), {}), o);
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("curvature") = py::none(), py::kw_only(),
      py::arg("separation") = 0.0, py::arg("max_length") = 0.0, py::arg("step") = 0.0, py::arg("min_length") = 0.0,
      py::arg("umbilic") = 0.2, py::arg("num_seeds") = 0, py::arg("seed") = 1, py::arg("max_family") = true,
      py::arg("min_family") = true, py::arg("progress") = py::none(),
      R"(Lines of curvature (thesis 3.5.1): streamlines of the principal direction fields
from random seeds. curvature: a CurvatureResult (None: surfvol.curvature of the mesh).
Lengths 0 are automatic: separation 2% and max_length 10% of the bounding box
diagonal, step half the mean edge length, min_length = separation. Lines stop where
|k1 - k2| * diagonal < umbilic, at boundaries, at max_length and closer than
separation/2 to another line of their family.)");

  m.def(
      "frame_camera",
      [](const py::object& vertices, const py::object& triangles, int width, int height, double fov,
         bool orthographic, const py::object& view) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        const DrawingCamera c = frame_bounding_box(mesh.view(), width, height, fov, orthographic, as_vec3(view, "view"));
        py::dict d;
        d["eye"] = c.eye;
        d["target"] = c.target;
        d["up"] = c.up;
        d["fov"] = c.fov_y_degrees;
        d["orthographic"] = c.orthographic;
        d["ortho_height"] = c.ortho_height;
        d["width"] = c.width;
        d["height"] = c.height;
        return d;
      },
      py::arg("vertices"), py::arg("triangles"), py::kw_only(), py::arg("width") = 800, py::arg("height") = 600,
      py::arg("fov") = 35.0, py::arg("orthographic") = false, py::arg("view") = py::make_tuple(1.0, -1.6, 0.9),
      "The default camera of surfvol.hatch as a dict (eye, target, up, fov, orthographic, ortho_height, width, height):\n"
      "the bounding box centre seen from direction `view`, the bounding sphere filling the image.");

  m.def(
      "project_points",
      [](const py::object& points, const py::object& eye, const py::object& target, const py::object& up, double fov,
         bool orthographic, double ortho_height, int width, int height) {
        DrawingCamera c;
        c.eye = as_vec3(eye, "eye");
        c.target = as_vec3(target, "target");
        c.up = as_vec3(up, "up");
        c.fov_y_degrees = fov;
        c.orthographic = orthographic;
        if (ortho_height > 0) c.ortho_height = ortho_height;
        c.width = width;
        c.height = height;
        const Projection projection(c);
        const Doubles p = as_rows(points, "points", 3);
        std::vector<double> out;
        out.reserve(p.size());
        for (std::size_t k = 0; k + 2 < p.size(); k += 3) {
          const auto s = projection.project({p.data()[k], p.data()[k + 1], p.data()[k + 2]});
          out.insert(out.end(), s.begin(), s.end());
        }
        return to_numpy(std::move(out), {py::ssize_t(p.size() / 3), 3});
      },
      py::arg("points"), py::kw_only(), py::arg("eye"), py::arg("target"), py::arg("up"), py::arg("fov") = 35.0,
      py::arg("orthographic") = false, py::arg("ortho_height") = 0.0, py::arg("width") = 800, py::arg("height") = 600,
      "Pixel positions (x right, y down) and view depths, (n, 3), of world points (n, 3) for the camera of\n"
      "surfvol.hatch / surfvol.fishbone_hatching with these keywords (e.g. drawn strokes as fishbone boundaries).");

  m.def(
      "hatch",
      [](const py::object& vertices, const py::object& triangles, const CurvatureLines& lines, const py::object& eye,
         const py::object& target, const py::object& up, double fov, bool orthographic, double ortho_height, int width,
         int height, const py::object& light, double ambient, double highlight, bool cross_hatching,
         double cross_threshold, double silhouette_band, bool silhouettes, double stroke_width, double min_width,
         double silhouette_width, double depth_tolerance, const py::object& feature_edges) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        HatchOptions o;
        o.camera = make_camera(mesh.view(), eye, target, up, fov, orthographic, ortho_height, width, height);
        if (!light.is_none()) o.light = as_vec3(light, "light");
        o.ambient = ambient;
        o.highlight = highlight;
        o.cross_hatching = cross_hatching;
        o.cross_threshold = cross_threshold;
        o.silhouette_band = silhouette_band;
        o.silhouettes = silhouettes;
        o.stroke_width = stroke_width;
        o.min_width = min_width;
        o.silhouette_width = silhouette_width;
        o.depth_tolerance = depth_tolerance;
        if (!feature_edges.is_none()) {
          const auto e = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(feature_edges);
          if (!e || e.ndim() != 2 || e.shape(1) != 2) throw InvalidInput("feature_edges must be a (k, 2) integer array");
          const int64_t* v = e.data();
          for (py::ssize_t k = 0; k < e.shape(0); ++k) {
            if (v[2 * k] < 0 || v[2 * k] > INT32_MAX || v[2 * k + 1] < 0 || v[2 * k + 1] > INT32_MAX)
              throw InvalidInput("feature_edges[" + std::to_string(k) + "] has a vertex index out of range");
            o.feature_edges.push_back({int32_t(v[2 * k]), int32_t(v[2 * k + 1])});
          }
        }
        py::gil_scoped_release release;
        return hatch_curvature_lines(mesh.view(), lines, o);
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("lines"), py::kw_only(), py::arg("eye") = py::none(),
      py::arg("target") = py::none(), py::arg("up") = py::none(), py::arg("fov") = 35.0, py::arg("orthographic") = false,
      py::arg("ortho_height") = 0.0, py::arg("width") = 800, py::arg("height") = 600, py::arg("light") = py::none(),
      py::arg("ambient") = 0.0, py::arg("highlight") = 0.15, py::arg("cross_hatching") = true,
      py::arg("cross_threshold") = 0.6, py::arg("silhouette_band") = 0.2, py::arg("silhouettes") = true,
      py::arg("stroke_width") = 0.0, py::arg("min_width") = 0.4, py::arg("silhouette_width") = 1.5,
      py::arg("depth_tolerance") = 0.0, py::arg("feature_edges") = py::none(),
      R"(A line drawing of `lines` (surfvol.curvature_lines of the same mesh) for one view.
Camera: unset eye/target/up/ortho_height come from surfvol.frame_camera. light: direction
towards the light (None: head light). Each family puts down ink matching the tone
t = (d - highlight)/(1 - highlight), d = 1 - (ambient + (1 - ambient) max(0, n.l)) at the
line's seed, by drawing the line to a fraction of its length (thesis 3.5.1); with cross
hatching the max-curvature lines carry the tone up to d = cross_threshold and the
min-curvature lines (cross hatches) the rest. stroke_width 0 (default): the width at
darkness 1 is the lines' local screen spacing, so the blurred drawing reproduces the tone
(see curvature_lines.h); > 0: that many pixels. Max lines seeded where |n.v| <
silhouette_band are drawn in full. Hidden parts are removed
with a depth buffer. feature_edges: (k, 2) vertex pairs (e.g. surfvol.feature_lines(...)["edges"])
drawn as layer 3 like the silhouettes. Returns a Drawing (widths in pixels).)");

  py::class_<FrameBuffer>(m, "FrameBuffer",
                          "The enhanced frame buffer of line-art approach 2 (surfvol.frame_buffer): (height, width) "
                          "arrays depth (inf: background), triangle (-1), normal (.., 3), dir1, dir2 (.., 2: unit "
                          "image-space principal directions), n_dot_v (-1 on the background), grey (1: paper).")
      .def_readonly("width", &FrameBuffer::width)
      .def_readonly("height", &FrameBuffer::height)
      .def_property_readonly("depth", [](const FrameBuffer& f) { return copy_numpy(f.depth, {f.height, f.width}); })
      .def_property_readonly("triangle", [](const FrameBuffer& f) { return copy_numpy(f.triangle, {f.height, f.width}); })
      .def_property_readonly("normal", [](const FrameBuffer& f) { return copy_numpy(f.normal, {f.height, f.width, 3}); })
      .def_property_readonly("dir1", [](const FrameBuffer& f) { return copy_numpy(f.dir1, {f.height, f.width, 2}); })
      .def_property_readonly("dir2", [](const FrameBuffer& f) { return copy_numpy(f.dir2, {f.height, f.width, 2}); })
      .def_property_readonly("n_dot_v", [](const FrameBuffer& f) { return copy_numpy(f.n_dot_v, {f.height, f.width}); })
      .def_property_readonly("grey", [](const FrameBuffer& f) { return copy_numpy(f.grey, {f.height, f.width}); })
      .def_property_readonly("anisotropy",
                             [](const FrameBuffer& f) { return copy_numpy(f.anisotropy, {f.height, f.width}); });

  m.def(
      "frame_buffer",
      [](const py::object& vertices, const py::object& triangles, const py::object& curvature, const py::object& eye,
         const py::object& target, const py::object& up, double fov, bool orthographic, double ortho_height, int width,
         int height, const py::object& light, double ambient, const std::string& filter, double filter_radius) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        const FrameBufferOptions o = frame_buffer_options(mesh.view(), eye, target, up, fov, orthographic, ortho_height,
                                                          width, height, light, ambient, filter, filter_radius);
        std::optional<CurvatureResult> given = optional_curvature(curvature);
        py::gil_scoped_release release;
        return render_frame_buffer(mesh.view(), given ? *given : vertex_curvature(mesh.view(), {}), o);
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("curvature") = py::none(), py::kw_only(),
      py::arg("eye") = py::none(), py::arg("target") = py::none(), py::arg("up") = py::none(), py::arg("fov") = 35.0,
      py::arg("orthographic") = false, py::arg("ortho_height") = 0.0, py::arg("width") = 800, py::arg("height") = 600,
      py::arg("light") = py::none(), py::arg("ambient") = 0.0, py::arg("filter") = "gaussian",
      py::arg("filter_radius") = 1.0,
      "Per-pixel depth, normal, principal directions and grey shading for one view (thesis 3.5.2); camera and\n"
      "lighting as in surfvol.hatch. curvature: a CurvatureResult (None: surfvol.curvature of the mesh).\n"
      "filter: 'gaussian' (sigma filter_radius pixels), 'median' (window 2 round(filter_radius) + 1) or\n"
      "'none', applied to normals, directions and grey (the thesis' noise removal).");

  m.def(
      "silhouette_contours",
      [](const FrameBuffer& fb, double level) {
        ImagePolylines lines = silhouette_contours(fb, level);
        const auto p = py::ssize_t(lines.num_points()), o = py::ssize_t(lines.offsets.size());
        return py::make_tuple(to_numpy(std::move(lines.points), {p, 2}), to_numpy(std::move(lines.offsets), {o}));
      },
      py::arg("frame_buffer"), py::arg("level") = 0.0,
      "The contour n.v = level of a FrameBuffer by marching squares: (points (p, 2) in pixels, offsets);\n"
      "closed contours repeat their first point.");

  m.def(
      "crease_patches",
      [](const py::object& vertices, const py::object& triangles, double crease_degrees) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        std::vector<int32_t> patches;
        {
          py::gil_scoped_release release;
          patches = crease_patches(mesh.view(), crease_degrees);
        }
        const auto m = py::ssize_t(patches.size());
        return to_numpy(std::move(patches), {m});
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("crease_degrees") = 30.0,
      "Per triangle its patch: triangles connected across edges whose face normals turn by less than\n"
      "crease_degrees (the fishbone regions end at patch boundaries).");

  m.def("bit_reversed_order", &bit_reversed_order, py::arg("count"),
        "The drawing order of `count` fishbone ribs: order[j] is the rib drawn j-th (bit-reversed j, thesis 3.5.2).");

  m.def(
      "fishbone_hatching",
      [](const py::object& vertices, const py::object& triangles, const py::object& curvature, const py::object& eye,
         const py::object& target, const py::object& up, double fov, bool orthographic, double ortho_height, int width,
         int height, const py::object& light, double ambient, double w, double h, double spacing, double c_min,
         double c_max, bool cross_hatching, bool silhouettes, double silhouette_width, double direction_break_degrees,
         double depth_break, int min_region_pixels, const py::object& start_points, const py::object& crease_degrees,
         const py::object& face_patches, const std::string& filter, double filter_radius, bool synthetic_fields,
         double umbilic, uint32_t key_rib_every, const py::object& key_points, const py::object& boundaries) {
        const MeshArrays mesh = as_mesh(vertices, triangles);
        const FrameBufferOptions fbo = frame_buffer_options(mesh.view(), eye, target, up, fov, orthographic,
                                                            ortho_height, width, height, light, ambient, filter,
                                                            filter_radius);
        FishboneOptions o;
        o.w = w;
        o.h = h;
        o.spacing = spacing;
        o.c_min = c_min;
        o.c_max = c_max;
        o.cross_hatching = cross_hatching;
        o.silhouettes = silhouettes;
        o.silhouette_width = silhouette_width;
        o.direction_break_degrees = direction_break_degrees;
        o.depth_break = depth_break;
        o.min_region_pixels = min_region_pixels;
        o.synthetic_fields = synthetic_fields;
        o.umbilic = umbilic;
        o.key_rib_every = key_rib_every;
        if (!boundaries.is_none())
          for (const py::handle line : boundaries) {
            const Doubles p = as_rows(line, "boundaries[i]", 2);
            o.boundaries.points.insert(o.boundaries.points.end(), p.data(), p.data() + p.size());
            o.boundaries.offsets.push_back(uint32_t(o.boundaries.num_points()));
          }
        o.key_points = pixel_points(key_points, "key_points");
        o.start_points = pixel_points(start_points, "start_points");
        if (!face_patches.is_none()) {
          const auto a = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(face_patches);
          if (!a || a.ndim() != 1 || std::size_t(a.shape(0)) != mesh.view().num_triangles())
            throw InvalidInput("face_patches must be one integer per triangle (" +
                               std::to_string(mesh.view().num_triangles()) + ")");
          for (py::ssize_t k = 0; k < a.shape(0); ++k) {
            if (a.data()[k] < -1 || a.data()[k] > INT32_MAX)
              throw InvalidInput("face_patches[" + std::to_string(k) + "] is not a patch id (>= -1)");
            o.face_patches.push_back(int32_t(a.data()[k]));
          }
        }
        std::optional<double> crease;
        if (face_patches.is_none() && !crease_degrees.is_none()) crease = crease_degrees.cast<double>();
        std::optional<CurvatureResult> given = optional_curvature(curvature);
        FishboneResult res;
        {
          py::gil_scoped_release release;
          if (crease)
            o.face_patches = crease_patches(mesh.view(), *crease);
          const FrameBuffer fb = render_frame_buffer(mesh.view(), given ? *given : vertex_curvature(mesh.view(), {}), fbo);
          res = fishbone_hatching(fb, fbo.camera, o);
        }
        py::dict info;
        info["regions"] = res.num_regions;
        info["labels"] = to_numpy(std::move(res.labels), {fbo.camera.height, fbo.camera.width});
        std::vector<double> starts;
        for (const auto& p : res.starts) starts.insert(starts.end(), {p[0], p[1]});
        info["starts"] = to_numpy(std::move(starts), {py::ssize_t(res.starts.size()), 2});
        info["backbones"] = py::make_tuple(copy_numpy(res.backbones.points, {py::ssize_t(res.backbones.num_points()), 2}),
                                           copy_numpy(res.backbones.offsets, {py::ssize_t(res.backbones.offsets.size())}));
        info["rib_counts"] = copy_numpy(res.rib_counts, {py::ssize_t(res.rib_counts.size())});
        info["synthetic"] = to_bool_numpy(std::move(res.synthetic));
        return py::make_tuple(std::move(res.drawing), info);
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("curvature") = py::none(), py::kw_only(),
      py::arg("eye") = py::none(), py::arg("target") = py::none(), py::arg("up") = py::none(), py::arg("fov") = 35.0,
      py::arg("orthographic") = false, py::arg("ortho_height") = 0.0, py::arg("width") = 800, py::arg("height") = 600,
      py::arg("light") = py::none(), py::arg("ambient") = 0.0, py::arg("w") = 4.0, py::arg("h") = 2.0,
      py::arg("spacing") = 0.0, py::arg("c_min") = 0.3, py::arg("c_max") = 0.9, py::arg("cross_hatching") = true,
      py::arg("silhouettes") = true, py::arg("silhouette_width") = 1.5, py::arg("direction_break_degrees") = 30.0,
      py::arg("depth_break") = 0.02, py::arg("min_region_pixels") = 200, py::arg("start_points") = py::none(),
      py::arg("crease_degrees") = 30.0, py::arg("face_patches") = py::none(), py::arg("filter") = "gaussian",
      py::arg("filter_radius") = 1.0, py::arg("synthetic_fields") = false, py::arg("umbilic") = 0.2,
      py::arg("key_rib_every") = 0, py::arg("key_points") = py::none(), py::arg("boundaries") = py::none(),
      R"(Line-art approach 2 (thesis 3.5.2): fishbone hatching from the enhanced frame buffer
(surfvol.frame_buffer with the same camera and lighting). The foreground is split into regions
by the n.v zero contour, depth jumps (> depth_break relative), turns of the max-curvature
direction (> direction_break_degrees) and patch boundaries: face_patches (one id per triangle,
e.g. surfvol.feature_lines_from_curvature(...)["face_patch"]) or, if None, surfvol.crease_patches(v, t,
crease_degrees) (None: no patches); filter/filter_radius as in surfvol.frame_buffer; per region a backbone along the min-curvature field from
start_points (pixels; default the pixel nearest the centroid) and ribs every `spacing` pixels
(0: w) along the max-curvature field, polygons of edge length h pixels. Each rib has constant width
w with black portion (1 - c) w (Drawing.widths) over a white band w (Drawing.bands), c clamped to
[c_min, c_max], ribs in bit-reversed order; cross hatches (layer 2) along the min field where
c < c_min, width (c_min - c) w, no band. synthetic_fields: pixels with |k1 - k2| x diagonal < umbilic
(FrameBuffer.anisotropy) form their own regions, hatched along a bilinear Coons-patch field.
key_rib_every (> 0) or key_points (pixels, snapped to the backbone's rib samples): only key ribs
are traced, the others blended from their [E0, {alpha_i}] shapes (thesis 3.5.2).
boundaries: a list of (k, 2) polylines in pixels drawn by the user; regions end there.
Returns (Drawing, info) with info regions, labels (height, width; -1 none), starts (regions, 2),
backbones (points, offsets), rib_counts, synthetic (per region: Coons field used).)");
}

}  // namespace surfvol::bind
