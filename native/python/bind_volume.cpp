// Bindings of the volume capability: surfvol/volume.h, super_spline.h, isosurface.h.
#include <array>
#include <string>

#include "bind_common.h"
#include "surfvol/errors.h"
#include "surfvol/freudenthal_quadratic.h"
#include "surfvol/isosurface.h"
#include "surfvol/linear_type6.h"
#include "surfvol/raycast.h"
#include "surfvol/super_spline.h"
#include "surfvol/super_spline_nodal.h"
#include "surfvol/test_signals.h"
#include "surfvol/trilinear.h"
#include "surfvol/triquadratic_bspline.h"
#include "surfvol/volume.h"

namespace surfvol::bind {
namespace {

using Floats = py::array_t<float, py::array::c_style | py::array::forcecast>;

// N numbers (a sequence or a 1-d array); InvalidInput naming `what` otherwise.
template <std::size_t N>
std::array<double, N> as_numbers(const py::object& obj, const char* what) {
  const Doubles a = Doubles::ensure(obj);
  if (!a || a.ndim() != 1 || a.shape(0) != py::ssize_t(N))
    throw InvalidInput(std::string(what) + " must be " + std::to_string(N) + " numbers");
  std::array<double, N> out;
  for (std::size_t i = 0; i < N; ++i) out[i] = a.data()[i];
  return out;
}

Vec3 as_vec3(const py::object& obj, const char* what) { return as_numbers<3>(obj, what); }

py::tuple to_tuple(const Vec3& v) { return py::make_tuple(v[0], v[1], v[2]); }

Volume make_volume(const py::object& values, const py::object& spacing, const py::object& origin) {
  const Floats a = Floats::ensure(values);
  if (!a || a.ndim() != 3) throw InvalidInput("values must be a 3-d numeric array of shape (nz, ny, nx)");
  Volume v;
  v.dims = {std::size_t(a.shape(2)), std::size_t(a.shape(1)), std::size_t(a.shape(0))};
  v.spacing = as_vec3(spacing, "spacing");
  v.origin = as_vec3(origin, "origin");
  v.values.assign(a.data(), a.data() + a.size());
  validate_volume(v, false);
  return v;
}

VolumeBoundary parse_boundary(const std::string& s) {
  if (s == "interior") return VolumeBoundary::Interior;
  if (s == "clamp") return VolumeBoundary::Clamp;
  if (s == "linear") return VolumeBoundary::Linear;
  throw InvalidInput("boundary must be 'interior', 'clamp' or 'linear', got '" + s + "'");
}

const char* boundary_name(VolumeBoundary b) {
  return b == VolumeBoundary::Interior ? "interior" : b == VolumeBoundary::Clamp ? "clamp" : "linear";
}

// domain_min, domain_max and evaluate(points) of a comparison model.
template <class Model>
void bind_model_methods(py::class_<Model>& c) {
  c.def_property_readonly("domain_min", [](const Model& m) { return to_tuple(m.domain_min()); })
      .def_property_readonly("domain_max", [](const Model& m) { return to_tuple(m.domain_max()); })
      .def(
          "evaluate",
          [](const Model& m, const py::object& points) {
            const Doubles P = as_rows(points, "points");
            const std::size_t count = std::size_t(P.shape(0));
            std::vector<double> values(count), gradients(3 * count);
            {
              py::gil_scoped_release release;
              for (std::size_t i = 0; i < count; ++i) {
                const bb::ValueGradient r = m.evaluate({P.data()[3 * i], P.data()[3 * i + 1], P.data()[3 * i + 2]});
                values[i] = r.value;
                for (int d = 0; d < 3; ++d) gradients[3 * i + std::size_t(d)] = r.gradient[std::size_t(d)];
              }
            }
            return py::make_tuple(to_numpy(std::move(values), {P.shape(0)}),
                                  to_numpy(std::move(gradients), {P.shape(0), 3}));
          },
          py::arg("points"), "(values (n,), gradients (n, 3)) at points (n, 3); NaN outside the domain.");
}

// render(...) and cast(...) of a ray caster (SuperSplineRaycaster, TrilinearRaycaster).
template <class Caster>
void bind_raycaster_methods(py::class_<Caster>& c) {
  c.def(
       "render",
       [](const Caster& rc, double iso, const py::object& eye, const py::object& target, const py::object& up,
          double fov, int width, int height, const py::object& shift, const py::object& colour,
          const py::object& background, bool skip_empty_space, int threads, const py::object& progress,
          const py::object& out) -> py::object {
         if (threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
         RaycastOptions o;
         o.iso = iso;
         o.camera.eye = as_vec3(eye, "eye");
         o.camera.target = as_vec3(target, "target");
         o.camera.up = as_vec3(up, "up");
         o.camera.fov_y_degrees = fov;
         o.camera.width = width;
         o.camera.height = height;
         o.camera.shift = as_numbers<2>(shift, "shift");
         o.shading.colour = as_vec3(colour, "colour");
         o.shading.background = as_vec3(background, "background");
         o.skip_empty_space = skip_empty_space;
         o.threads = threads;
         o.progress = wrap_progress(progress);
         RaycastImage fresh;
         RaycastImage& img = out.is_none() ? fresh : out.cast<RaycastImage&>();
         // Same size only: the arrays then keep their memory, so numpy views of them stay valid.
         if (!out.is_none() && (img.width != width || img.height != height))
           throw InvalidInput("out is a " + std::to_string(img.width) + " x " + std::to_string(img.height) +
                              " image; this render is " + std::to_string(width) + " x " + std::to_string(height));
         {
           py::gil_scoped_release release;
           rc.render(o, img);
         }
         return out.is_none() ? py::cast(std::move(fresh)) : out;
       },
       py::arg("iso"), py::kw_only(), py::arg("eye"), py::arg("target"), py::arg("up") = py::make_tuple(0.0, 0.0, 1.0),
       py::arg("fov") = 40.0, py::arg("width") = 512, py::arg("height") = 512,
       py::arg("shift") = py::make_tuple(0.0, 0.0), py::arg("colour") = py::make_tuple(0.9, 0.75, 0.55),
       py::arg("background") = py::make_tuple(0.0, 0.0, 0.0),
       py::arg("skip_empty_space") = true, py::arg("threads") = 0, py::arg("progress") = py::none(),
       py::arg("out") = py::none(),
       "Renders s = iso with a perspective camera (vertical fov in degrees; shift: lens shift, the image window\n"
       "moved right and up by these fractions of its height) and a Phong headlight. With out (a\n"
       "RaycastResult of the same size) it renders into out's arrays and returns out: no new memory to touch.")
      .def(
          "cast",
          [](const Caster& rc, const py::object& origins, const py::object& directions, double iso) {
            const Doubles O = as_rows(origins, "origins"), D = as_rows(directions, "directions");
            if (O.shape(0) != D.shape(0)) throw InvalidInput("origins and directions need the same number of rows");
            const std::size_t n = std::size_t(O.shape(0));
            std::vector<uint8_t> hit(n);
            std::vector<double> t(n), points(3 * n), normals(3 * n);
            {
              py::gil_scoped_release release;
              for (std::size_t i = 0; i < n; ++i) {
                const RayHit h = rc.cast({O.data()[3 * i], O.data()[3 * i + 1], O.data()[3 * i + 2]},
                                         {D.data()[3 * i], D.data()[3 * i + 1], D.data()[3 * i + 2]}, iso);
                hit[i] = h.hit;
                t[i] = h.t;
                for (int d = 0; d < 3; ++d) {
                  points[3 * i + std::size_t(d)] = h.hit ? h.point[std::size_t(d)] : std::nan("");
                  normals[3 * i + std::size_t(d)] = h.normal[std::size_t(d)];
                }
              }
            }
            const auto rows = py::ssize_t(n);
            return py::make_tuple(to_bool_numpy(std::move(hit)), to_numpy(std::move(t), {rows}),
                                  to_numpy(std::move(points), {rows, 3}), to_numpy(std::move(normals), {rows, 3}));
          },
          py::arg("origins"), py::arg("directions"), py::arg("iso"),
          "First hits of rays origin + t direction: (hit (n,) bool, t (n,), points (n, 3), normals (n, 3)).");
}

// mesh = isosurface(model, o) for the first of Models that `model` is; false if none.
template <class... Models>
bool try_isosurface(const py::object& model, const IsosurfaceOptions& o, IsosurfaceMesh& mesh) {
  return ([&] {
    if (!py::isinstance<Models>(model)) return false;
    const Models& m = model.cast<const Models&>();
    py::gil_scoped_release release;
    mesh = isosurface(m, o);
    return true;
  }() || ...);
}

struct PyIsosurface {
  py::array vertices, triangles, normals;
  std::size_t active_cubes, cap_triangles;
};

}  // namespace

void bind_volume(py::module_& m) {
  py::class_<Volume>(m, "Volume", R"(A scalar volume: sample (i, j, k) at origin + (i, j, k) * spacing.

Volume(values, spacing=(1, 1, 1), origin=(0, 0, 0)) with values of shape
(nz, ny, nx) (x fastest in memory, as in NRRD/VTK files), stored as float32.)")
      .def(py::init(&make_volume), py::arg("values"), py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
           py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0))
      .def_property_readonly(
          "dims", [](const Volume& v) { return py::make_tuple(v.dims[0], v.dims[1], v.dims[2]); }, "(nx, ny, nz)")
      .def_property_readonly("spacing", [](const Volume& v) { return to_tuple(v.spacing); })
      .def_property_readonly("origin", [](const Volume& v) { return to_tuple(v.origin); })
      .def_property_readonly(
          "values",
          [](py::object self) {
            Volume& v = self.cast<Volume&>();
            return py::array_t<float>({py::ssize_t(v.dims[2]), py::ssize_t(v.dims[1]), py::ssize_t(v.dims[0])},
                                      v.values.data(), self);
          },
          "(nz, ny, nx) float32 view of the samples")
      .def("__repr__", [](const Volume& v) {
        return "<Volume " + std::to_string(v.dims[0]) + " x " + std::to_string(v.dims[1]) + " x " +
               std::to_string(v.dims[2]) + ">";
      });

  m.def("read_volume", &read_volume, py::arg("path"),
        "Reads a NRRD (.nrrd, .nhdr), VTK legacy STRUCTURED_POINTS (.vtk) or OpenVDB (.vdb) volume; ParseError if it "
        "cannot.");
  m.def("read_vdb", &read_vdb, py::arg("path"), py::kw_only(), py::arg("grid") = "",
        "Reads a float or double grid of an OpenVDB file as the dense box of its active voxels: `grid`, or "
        "'density', or the first scalar grid. Axis-aligned grids only.");
  m.def(
      "read_raw",
      [](const std::string& path, const py::object& dims, const std::string& dtype, const py::object& spacing,
         const py::object& origin, const std::string& byte_order, std::size_t header_bytes) {
        RawLayout layout;
        const Vec3 d = as_vec3(dims, "dims");
        for (int a = 0; a < 3; ++a) {
          if (!(d[a] >= 1) || d[a] != std::floor(d[a])) throw InvalidInput("dims must be 3 positive whole numbers");
          layout.dims[a] = std::size_t(d[a]);
        }
        layout.type = parse_voxel_type(dtype);
        if (byte_order != "little" && byte_order != "big") throw InvalidInput("byte_order must be 'little' or 'big'");
        layout.byte_order = byte_order == "little" ? ByteOrder::Little : ByteOrder::Big;
        layout.header_bytes = header_bytes;
        layout.spacing = as_vec3(spacing, "spacing");
        layout.origin = as_vec3(origin, "origin");
        return read_raw(path, layout);
      },
      py::arg("path"), py::arg("dims"), py::arg("dtype"), py::kw_only(),
      py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0), py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
      py::arg("byte_order") = "little", py::arg("header_bytes") = 0,
      "Reads a headerless raw volume: dims (nx, ny, nz), dtype 'uint8', 'int16', 'float32', ...");
  m.def("write_nrrd", &write_nrrd, py::arg("path"), py::arg("volume"), py::kw_only(), py::arg("gzip") = false,
        "Writes a float32 NRRD0004 file; gzip=True compresses the samples (encoding: gzip).");
  m.def("write_vdb", &write_vdb, py::arg("path"), py::arg("volume"), py::kw_only(), py::arg("grid") = "density",
        "Writes an OpenVDB file with one float grid (every sample an active voxel, voxel size = spacing, "
        "translated to the origin), which Blender opens as a Volume object.");

  py::class_<SuperSpline>(m, "SuperSpline", R"(Quadratic super spline reconstruction of a volume (thesis 8.3).

The cube of sample (i, j, k) is centred at that sample. boundary: 'interior'
(the thesis' setting, cubes of the inner samples only), 'clamp' (ghost layer
repeating the border, one cube per sample) or 'linear' (ghost layer
extrapolated linearly).)")
      .def(py::init([](const Volume& v, const std::string& boundary) {
             const SuperSplineOptions o{parse_boundary(boundary)};
             py::gil_scoped_release release;
             return SuperSpline(v, o);
           }),
           py::arg("volume"), py::arg("boundary") = "clamp")
      .def_property_readonly(
          "num_cubes",
          [](const SuperSpline& s) { return py::make_tuple(s.num_cubes()[0], s.num_cubes()[1], s.num_cubes()[2]); })
      .def_property_readonly("domain_min", [](const SuperSpline& s) { return to_tuple(s.domain_min()); })
      .def_property_readonly("domain_max", [](const SuperSpline& s) { return to_tuple(s.domain_max()); })
      .def_property_readonly("spacing", [](const SuperSpline& s) { return to_tuple(s.spacing()); })
      .def_property_readonly("boundary", [](const SuperSpline& s) { return boundary_name(s.boundary()); })
      .def(
          "evaluate",
          [](const SuperSpline& s, const py::object& points, int threads) {
            const Doubles P = as_rows(points, "points");
            if (threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
            SplineSamples r;
            {
              py::gil_scoped_release release;
              r = evaluate_super_spline(s, span_of(P), threads);
            }
            const auto n = P.shape(0);
            return py::make_tuple(to_numpy(std::move(r.values), {n}), to_numpy(std::move(r.gradients), {n, 3}));
          },
          py::arg("points"), py::arg("threads") = 0,
          "(values (n,), gradients (n, 3)) of s at points (n, 3); NaN outside the domain.")
      .def(
          "hessian",
          [](const SuperSpline& s, const py::object& points) {
            const Doubles P = as_rows(points, "points");
            std::vector<double> out(std::size_t(P.size() / 3) * 6);
            for (std::size_t i = 0; i < std::size_t(P.shape(0)); ++i) {
              const auto h = s.hessian({P.data()[3 * i], P.data()[3 * i + 1], P.data()[3 * i + 2]});
              std::copy(h.begin(), h.end(), out.begin() + std::ptrdiff_t(6 * i));
            }
            return to_numpy(std::move(out), {P.shape(0), 6});
          },
          py::arg("points"), "Second derivatives (n, 6): dxx dyy dzz dxy dxz dyz, constant per tetrahedron.")
      .def(
          "cube_coefficients",
          [](const SuperSpline& s, int i, int j, int k) {
            std::vector<double> a(65);
            s.cube_coefficients(i, j, k, std::span<double, 65>(a.data(), 65));
            return to_numpy(std::move(a), {65});
          },
          py::arg("i"), py::arg("j"), py::arg("k"),
          "The 65 Bernstein-Bezier coefficients of cube (i, j, k), in the order of Section 8.3 "
          "(a_e 12, a_v 8, a_m 24, a_d 6, a_c 8, a_g 6, a_vQ 1).")
      .def(
          "coefficient_ranges",
          [](const SuperSpline& s, int threads) {
            CubeRanges r;
            {
              py::gil_scoped_release release;
              r = coefficient_ranges(s, threads);
            }
            const std::vector<py::ssize_t> shape{r.cubes[2], r.cubes[1], r.cubes[0]};
            return py::make_tuple(to_numpy(std::move(r.min), shape), to_numpy(std::move(r.max), shape));
          },
          py::arg("threads") = 0, "(min, max) of each cube's coefficients, float32 arrays (nz, ny, nx) of cubes.")
      .def("__repr__", [](const SuperSpline& s) {
        return "<SuperSpline " + std::to_string(s.num_cubes()[0]) + " x " + std::to_string(s.num_cubes()[1]) + " x " +
               std::to_string(s.num_cubes()[2]) + " cubes, boundary '" + boundary_name(s.boundary()) + "'>";
      });

  m.def(
      "super_spline",
      [](const Volume& v, const std::string& boundary) {
        const SuperSplineOptions o{parse_boundary(boundary)};
        py::gil_scoped_release release;
        return SuperSpline(v, o);
      },
      py::arg("volume"), py::arg("boundary") = "clamp", "The quadratic super spline of a volume (see SuperSpline).");

  py::class_<NodalSuperSpline> nodal(m, "NodalSuperSpline", R"(A SuperSpline kept as its a_v and a_e only (the
memory option of thesis 8.3: about 4 coefficients per cube, samples not kept);
cube coefficients and values are bit-identical to the full spline's.)");
  nodal
      .def(py::init([](const SuperSpline& s, int threads) {
             if (threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
             py::gil_scoped_release release;
             return NodalSuperSpline(s, threads);
           }),
           py::arg("spline"), py::arg("threads") = 0)
      .def_property_readonly("stored_coefficients", &NodalSuperSpline::stored_coefficients)
      .def_property_readonly("memory_bytes", &NodalSuperSpline::memory_bytes)
      .def(
          "cube_coefficients",
          [](const NodalSuperSpline& s, int i, int j, int k) {
            std::vector<double> a(65);
            s.cube_coefficients(i, j, k, std::span<double, 65>(a.data(), 65));
            return to_numpy(std::move(a), {65});
          },
          py::arg("i"), py::arg("j"), py::arg("k"), "As SuperSpline.cube_coefficients.");
  bind_model_methods(nodal);

  py::class_<Trilinear> trilinear(m, "Trilinear", R"(The trilinear comparison model: samples at the grid nodes.

gradient: 'central' (central differences at the samples, interpolated
trilinearly) or 'analytic' (the derivative of the trilinear interpolant).)");
  trilinear.def(py::init([](const Volume& v, const std::string& gradient) {
                  if (gradient != "central" && gradient != "analytic")
                    throw InvalidInput("gradient must be 'central' or 'analytic', got '" + gradient + "'");
                  return Trilinear(
                      v, gradient == "central" ? TrilinearGradient::CentralDifferences : TrilinearGradient::Analytic);
                }),
                py::arg("volume"), py::arg("gradient") = "central");
  bind_model_methods(trilinear);

  py::class_<TriquadraticBSpline> triquadratic(
      m, "TriquadraticBSpline",
      "Triquadratic tensor B-spline with the samples as coefficients (comparison model, C1); "
      "cubes and boundary modes as SuperSpline.");
  triquadratic.def(py::init([](const Volume& v, const std::string& boundary) {
                     return TriquadraticBSpline(v, parse_boundary(boundary));
                   }),
                   py::arg("volume"), py::arg("boundary") = "clamp");
  bind_model_methods(triquadratic);

  py::class_<FreudenthalQuadratic> freudenthal(
      m, "FreudenthalQuadratic",
      "Quadratic C0 interpolation on the Freudenthal partition of 2 x 2 x 2-sample cubes (comparison model).");
  freudenthal.def(py::init<const Volume&>(), py::arg("volume"));
  bind_model_methods(freudenthal);

  py::class_<LinearType6> linear(m, "LinearType6",
                                 "Linear interpolation on the type-6 partition of the cells between samples "
                                 "(comparison model; face and cell centres get the mean of their corners).");
  linear.def(py::init<const Volume&>(), py::arg("volume"));
  bind_model_methods(linear);

  py::class_<RaycastImage>(m, "RaycastResult", "A ray-cast image (see Raycaster.render).")
      .def_property_readonly(
          "rgb",
          [](py::object self) {
            const RaycastImage& r = self.cast<const RaycastImage&>();
            return py::array_t<float>({py::ssize_t(r.height), py::ssize_t(r.width), py::ssize_t(3)}, r.rgb.data(),
                                      self);
          },
          "(height, width, 3) float32 linear RGB, row 0 at the top")
      .def_property_readonly(
          "depth",
          [](py::object self) {
            const RaycastImage& r = self.cast<const RaycastImage&>();
            return py::array_t<float>({py::ssize_t(r.height), py::ssize_t(r.width)}, r.depth.data(), self);
          },
          "(height, width) distance from the eye; inf where the ray misses")
      .def_property_readonly(
          "normals",
          [](py::object self) {
            const RaycastImage& r = self.cast<const RaycastImage&>();
            return py::array_t<float>({py::ssize_t(r.height), py::ssize_t(r.width), py::ssize_t(3)}, r.normals.data(),
                                      self);
          },
          "(height, width, 3) -grad s/|grad s| at the hits")
      .def_readonly("hits", &RaycastImage::hits)
      .def(
          "save_png", [](const RaycastImage& r, const std::string& path) { write_png(path, r); }, py::arg("path"),
          "Writes an 8-bit sRGB PNG.");

  py::class_<SuperSplineRaycaster> raycaster(m, "Raycaster",
                                             R"(Exact iso-surface ray casting of a SuperSpline (thesis 8.5).

Raycaster(spline, threads=0) builds the min-max structure once (it works for
every iso-value); keep it for several renders.)");
  raycaster.def(py::init<const SuperSpline&, int>(), py::arg("spline"), py::arg("threads") = 0, py::keep_alive<1, 2>());
  bind_raycaster_methods(raycaster);

  py::class_<TrilinearRaycaster> trilinear_raycaster(m, "TrilinearRaycaster",
                                                     R"(Ray casting of a Trilinear model with the
same traversal, empty-space skipping, tiles and threads as Raycaster (for comparisons); normals from the model's
gradient mode.)");
  trilinear_raycaster.def(py::init<const Trilinear&, int>(), py::arg("model"), py::arg("threads") = 0,
                          py::keep_alive<1, 2>());
  bind_raycaster_methods(trilinear_raycaster);

  py::class_<LinearType6Raycaster> linear_raycaster(m, "LinearType6Raycaster",
                                                    R"(Ray casting of a LinearType6 model (linear on the
type-6 partition) with the same traversal, skipping, tiles and threads; exact roots per tetrahedron, normals from
the tetrahedron's constant gradient.)");
  linear_raycaster.def(py::init<const LinearType6&, int>(), py::arg("model"), py::arg("threads") = 0,
                       py::keep_alive<1, 2>());
  bind_raycaster_methods(linear_raycaster);

  py::class_<FreudenthalRaycaster> freudenthal_raycaster(m, "FreudenthalRaycaster",
                                                         R"(Ray casting of a FreudenthalQuadratic model (quadratic
C0 on the Freudenthal partition) with the same traversal, skipping, tiles and threads; the exact first root of
the quadratic on each piece of the ray in a tetrahedron, normals from the model's gradient.)");
  freudenthal_raycaster.def(py::init<const FreudenthalQuadratic&, int>(), py::arg("model"), py::arg("threads") = 0,
                            py::keep_alive<1, 2>());
  bind_raycaster_methods(freudenthal_raycaster);

  py::class_<PyIsosurface>(m, "IsosurfaceResult", "Iso-surface mesh (see surfvol.isosurface).")
      .def_readonly("vertices", &PyIsosurface::vertices, "(n, 3) float64")
      .def_readonly("triangles", &PyIsosurface::triangles, "(m, 3) int32, counter-clockwise seen from outside")
      .def_readonly("normals", &PyIsosurface::normals, "(n, 3) unit normals -grad s/|grad s| (out of s >= iso)")
      .def_readonly("active_cubes", &PyIsosurface::active_cubes)
      .def_readonly("cap_triangles", &PyIsosurface::cap_triangles)
      .def("__repr__", [](const PyIsosurface& r) {
        return "<IsosurfaceResult " + std::to_string(r.vertices.shape(0)) + " vertices, " +
               std::to_string(r.triangles.shape(0)) + " triangles>";
      });

  m.def(
      "isosurface",
      [](const py::object& model, double iso, bool close_boundary, bool kuhn, int threads,
         const py::object& progress) {
        if (threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
        IsosurfaceOptions o;
        o.iso = iso;
        o.close_boundary = close_boundary;
        o.threads = threads;
        o.progress = wrap_progress(progress);
        IsosurfaceMesh mesh;
        if (kuhn) {
          if (!py::isinstance<SuperSpline>(model))
            throw InvalidInput("kuhn=True applies to a SuperSpline (the comparison models are always meshed on the "
                               "Kuhn split)");
          const SuperSpline& spline = model.cast<const SuperSpline&>();
          py::gil_scoped_release release;
          mesh = isosurface_kuhn(spline, o);
        } else if (!try_isosurface<SuperSpline, Trilinear, TriquadraticBSpline, LinearType6, FreudenthalQuadratic>(
                       model, o, mesh)) {
          if (!py::isinstance<Volume>(model))
            throw InvalidInput("isosurface needs a SuperSpline, Trilinear, TriquadraticBSpline, LinearType6, "
                               "FreudenthalQuadratic or Volume");
          const Volume& v = model.cast<const Volume&>();
          py::gil_scoped_release release;
          mesh = isosurface(SuperSpline(v, {}), o);
        }
        const auto n = py::ssize_t(mesh.positions.size() / 3), t = py::ssize_t(mesh.triangles.size() / 3);
        return PyIsosurface{to_numpy(std::move(mesh.positions), {n, 3}), to_numpy(std::move(mesh.triangles), {t, 3}),
                            to_numpy(std::move(mesh.normals), {n, 3}), mesh.active_cubes, mesh.cap_triangles};
      },
      py::arg("model"), py::arg("iso"), py::kw_only(), py::arg("close_boundary") = false, py::arg("kuhn") = false,
      py::arg("threads") = 0, py::arg("progress") = py::none(),
      R"(Iso-surface s = iso of a SuperSpline (or of a Volume's clamp super spline):
marching tetrahedra on the type-6 partition with exact quadratic roots on
the edges; watertight and manifold inside the domain, closed at the domain
faces with close_boundary=True. progress(fraction) may return False to cancel.
kuhn=True (SuperSpline only): a coarser mesh, marching tetrahedra on the Kuhn
split of the cubes with roots of s itself on the edges and normals from grad s,
about 2.4 times fewer triangles.
Of a comparison model (Trilinear, TriquadraticBSpline, LinearType6,
FreudenthalQuadratic): marching tetrahedra on the Kuhn split of its sample
grid with the model's own roots on the edges, closed at the domain faces with
close_boundary=True as well.)");

  m.def(
      "marschner_lobb",
      [](const py::object& points) {
        const Doubles P = as_rows(points, "points");
        auto values = marschner_lobb(span_of(P));
        return to_numpy(std::move(values), {P.shape(0)});
      },
      py::arg("points"), "The Marschner-Lobb function (8.9), alpha = 1/4, f_M = 6, at points (n, 3).");
  m.def("marschner_lobb_volume", &marschner_lobb_volume, py::arg("n") = 41,
        "n^3 Marschner-Lobb samples at the centres of n cubes per axis covering [-1, 1]^3 (Figure 8.1: n = 41).");
}

}  // namespace surfvol::bind
