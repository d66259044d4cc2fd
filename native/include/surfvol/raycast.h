// Exact iso-surface ray casting of the quadratic super spline (thesis Section
// 8.5; Rössl, Zeilfelder, Nürnberger, Seidel 2004).
//
// Along a ray the spline is a univariate quadratic spline: inside each
// tetrahedron of Δ it is the quadratic through the values w1, w, w2 at the
// entry point, midpoint and exit point ((8.7)), whose first root in the
// tetrahedron is solved in closed form ((8.8), in the cancellation-free
// form). Tetrahedra whose 10 coefficients all lie on one side of the
// iso-value are skipped (convex hull property), and so are cubes and blocks
// of 4 x 4 x 4 cubes whose coefficient range excludes it (a two-level
// min-max structure that works for every iso-value). The hit's normal is
// -∇s/|∇s| from the same polynomial piece (7.6), shaded with Phong's model.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "surfvol/freudenthal_quadratic.h"
#include "surfvol/huge_page_allocator.h"
#include "surfvol/linear_type6.h"
#include "surfvol/progress.h"
#include "surfvol/super_spline.h"
#include "surfvol/trilinear.h"

namespace surfvol {

// A perspective camera. Image rows go from the top (row 0) down.
struct Camera {
  Vec3 eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
  double fov_y_degrees = 40;  // vertical field of view
  int width = 512, height = 512;
  // Lens shift: the image window moved right and up in its plane by these
  // fractions of its height (the view direction stays; as Blender's camera
  // shift, which is in fractions of the fitted side).
  std::array<double, 2> shift{0, 0};
};

// Phong shading with a headlight (light at the eye), two-sided.
struct Shading {
  Vec3 colour{0.9, 0.75, 0.55};
  Vec3 background{0, 0, 0};
  double ambient = 0.12, diffuse = 0.75, specular = 0.35, shininess = 40;
};

struct RaycastOptions {
  double iso = 0;
  Camera camera;
  Shading shading;
  bool skip_empty_space = true;  // the min-max structure; off only to measure or check it
  int threads = 0;               // 0: all cores
  ProgressCallback progress;     // optional
};

struct RayHit {
  bool hit = false;
  double t = std::numeric_limits<double>::infinity();  // origin + t * direction
  Vec3 point{}, normal{};                              // normal = -∇s/|∇s| (out of s >= iso), zero if ∇s = 0
};

struct RaycastImage {
  int width = 0, height = 0;
  std::vector<float> rgb;      // 3 per pixel, linear [0, 1], row 0 at the top
  std::vector<float> depth;    // distance from the eye along the ray; +inf where the ray misses
  std::vector<float> normals;  // 3 per pixel (zero where the ray misses)
  std::size_t hits = 0;
};

namespace detail {
// The two-level min-max structure of the ray casters: the value range of
// every cell (a super spline cube or a trilinear cell) and of every block of
// 4 x 4 x 4 cells. Cell ranges are stored brick by brick (the 64 cells of a
// block together, min and max side by side), so the cells a ray visits in a
// block share pages and cache lines; a row-major layout with power-of-two
// dimensions made the DDA's steps in y and z collide in the same cache sets.
struct RangeBricks {
  std::array<int, 3> cells{}, blocks{};
  using Ranges = HugePageVector<std::array<float, 2>>;
  Ranges cell;   // block b, cell (x, y, z) in it: 64 b + x + 4 y + 16 z
  Ranges block;  // b = bx + blocks[0] (by + blocks[1] bz)
};

// An axis-aligned box in grid units (cell (i, j, k) spans [i, i + 1] x ...); empty if lo > hi on an axis.
struct GridBox {
  std::array<double, 3> lo{}, hi{};
};

}  // namespace detail

class SuperSplineRaycaster {
 public:
  // Builds the min-max structure (cube ranges and 4^3-cube blocks; threads =
  // 0: all cores). Keeps a reference to the spline, which must outlive the ray caster.
  explicit SuperSplineRaycaster(const SuperSpline& spline, int threads = 0);

  // The first point t in [0, t_max] where s = iso along origin + t * direction
  // (direction need not be unit; t is in its units). Thread-safe.
  RayHit cast(const Vec3& origin, const Vec3& direction, double iso, bool skip_empty_space = true,
              double t_max = std::numeric_limits<double>::infinity()) const;

  // A shaded image of the iso-surface, in parallel over 8 x 8 pixel tiles.
  // Throws InvalidInput for a bad camera or a non-finite iso-value.
  RaycastImage render(const RaycastOptions& options) const;
  // The same into `out`, whose arrays are reused when it has the camera's
  // size already: no fresh pages to touch (on this VM a fifth to a third of
  // a 512 x 512 frame of a 256^3 volume, docs/volume.md).
  void render(const RaycastOptions& options, RaycastImage& out) const;

 private:
  // cast() with the ray clipped to `box` (render: the box of the cells that may hold iso).
  RayHit cast_in(const Vec3& origin, const Vec3& direction, double iso, bool skip_empty_space, double t_max,
                 const detail::GridBox& box) const;

  const SuperSpline& spline_;
  Vec3 domain_min_;             // spline_.domain_min(), out of line: once, not per ray
  detail::RangeBricks ranges_;  // of the 65 coefficients of each cube
  uint64_t id_;                 // tags the per-thread coefficient cache
};

// A comparison model whose values in a cell lie between the cell's 8
// samples, ray cast with the same engineering as the super spline, for a fair
// comparison (the thesis compares its frames with a trilinear ray caster):
// the same two-level min-max skipping (a cell's range is the range of its 8
// samples, exact for these models), DDA, tiles and threads. What happens in a
// cell is the model's own (cast_in, specialised per model below).
template <class Model>
class CellRaycaster {
 public:
  // Builds the min-max structure (threads = 0: all cores), as the spline's does.
  explicit CellRaycaster(const Model& model, int threads = 0);

  RayHit cast(const Vec3& origin, const Vec3& direction, double iso, bool skip_empty_space = true,
              double t_max = std::numeric_limits<double>::infinity()) const;
  RaycastImage render(const RaycastOptions& options) const;
  void render(const RaycastOptions& options, RaycastImage& out) const;

 private:
  // cast() with the ray clipped to `box` (render: the box of the cells that may hold iso).
  RayHit cast_in(const Vec3& origin, const Vec3& direction, double iso, bool skip_empty_space, double t_max,
                 const detail::GridBox& box) const;

  const Model& model_;
  detail::RangeBricks ranges_;  // of each cell: its 8 samples, or its coefficients (Freudenthal)
};

// The trilinear model: along a ray in a cell it is a cubic; its first root is
// bracketed between the cubic's critical points and refined by safeguarded
// Newton steps (no closed form is used: Section 8.5 notes that cubics need
// Cardano's formula or iteration). Normals: -∇/|∇| of the model's gradient
// mode (central differences or analytic).
using TrilinearRaycaster = CellRaycaster<Trilinear>;
template <>
RayHit CellRaycaster<Trilinear>::cast_in(const Vec3&, const Vec3&, double, bool, double, const detail::GridBox&) const;
extern template class CellRaycaster<Trilinear>;

// The piecewise linear model on the type-6 partition: in a cell the ray is
// cut into its pieces in the 24 tetrahedra as by the super spline's caster,
// and on each piece the model is linear, so its root is exact. Normals:
// -∇/|∇| of the hit tetrahedron's constant gradient.
using LinearType6Raycaster = CellRaycaster<LinearType6>;
template <>
RayHit CellRaycaster<LinearType6>::cast_in(const Vec3&, const Vec3&, double, bool, double, const detail::GridBox&) const;
extern template class CellRaycaster<LinearType6>;

// Quadratic C0 interpolation on the Freudenthal partition: its cells are the
// model's cubes of 2 x 2 x 2 samples, their ranges the hull of the 6
// tetrahedra's Bernstein–Bézier coefficients (which can leave the samples'
// range). In a cube the ray is cut where the order of its local coordinates
// changes (the planes x = y, y = z, x = z), and on each piece the quadratic
// from the blossom, as the super spline's (8.7), with the same first root
// (8.8). Normals: -∇/|∇| of the model at the hit.
using FreudenthalRaycaster = CellRaycaster<FreudenthalQuadratic>;
template <>
CellRaycaster<FreudenthalQuadratic>::CellRaycaster(const FreudenthalQuadratic& model, int threads);
template <>
RayHit CellRaycaster<FreudenthalQuadratic>::cast_in(const Vec3&, const Vec3&, double, bool, double,
                                                    const detail::GridBox&) const;
extern template class CellRaycaster<FreudenthalQuadratic>;

// Writes the image as an 8-bit RGB PNG: the linear rgb values are encoded
// with the sRGB transfer curve (and an sRGB chunk says so). The zlib stream
// uses stored (uncompressed) deflate blocks, so no compression library is
// needed. Throws ParseError if the file cannot be written.
void write_png(const std::string& path, const RaycastImage& image);

}  // namespace surfvol
