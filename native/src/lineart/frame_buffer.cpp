// The enhanced frame buffer of line-art approach 2 (thesis 3.5.2): per-pixel
// depth, normal, principal directions and grey shading. See frame_buffer.h.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/vec3.h"
#include "lineart/rasterize.h"
#include "surfvol/errors.h"
#include "surfvol/frame_buffer.h"

namespace surfvol {
using detail::V3;

namespace {

std::array<double, 3> arr(const V3& v) { return {v.x(), v.y(), v.z()}; }

// The image-space direction of tangent t at p: the difference of projections
// of p and p + eps t (eps small against the scene), normalised.
std::array<float, 2> image_direction(const Projection& proj, const V3& p, const std::array<double, 3>& sp, const V3& t,
                                     double eps) {
  const auto q = proj.project(arr(p + eps * t));
  const double dx = q[0] - sp[0], dy = q[1] - sp[1], len = std::hypot(dx, dy);
  if (!(len > 1e-9)) return {0, 0};
  return {float(dx / len), float(dy / len)};
}

}  // namespace

FrameBuffer render_frame_buffer(MeshView mesh, const CurvatureResult& c, const FrameBufferOptions& o) {
  validate_mesh(mesh);
  const std::size_t n = mesh.num_vertices();
  if (c.normals.size() != 3 * n || c.dir1.size() != 3 * n || c.dir2.size() != 3 * n)
    throw InvalidInput("render_frame_buffer: the curvature has " + std::to_string(c.normals.size() / 3) +
                       " vertices (normals, dir1, dir2), the mesh " + std::to_string(n));
  const Projection proj(o.camera);
  FrameBuffer fb;
  fb.width = o.camera.width;
  fb.height = o.camera.height;
  const std::size_t pixels = fb.size();
  fb.depth.assign(pixels, std::numeric_limits<float>::infinity());
  fb.triangle.assign(pixels, -1);
  // Pass 1: visibility and barycentrics of the visible triangle per pixel.
  std::vector<std::array<float, 3>> lambda(pixels);
  detail::rasterize(mesh, proj, 1e-6, fb.depth, [&](std::size_t t, int x, int y, double, const std::array<double, 3>& l) {
    const std::size_t i = std::size_t(y) * std::size_t(fb.width) + std::size_t(x);
    fb.triangle[i] = int32_t(t);
    lambda[i] = {float(l[0]), float(l[1]), float(l[2])};
  });
  // Pass 2: interpolate the attributes of the visible points only.
  fb.normal.assign(3 * pixels, 0);
  fb.position.assign(3 * pixels, 0);
  fb.dir1.assign(2 * pixels, 0);
  fb.dir2.assign(2 * pixels, 0);
  fb.n_dot_v.assign(pixels, -1);
  fb.grey.assign(pixels, 1);
  fb.anisotropy.assign(pixels, 0);
  if (c.k1.size() != n || c.k2.size() != n)
    throw InvalidInput("render_frame_buffer: the curvature has " + std::to_string(c.k1.size()) + " k1 and " +
                       std::to_string(c.k2.size()) + " k2 values, the mesh " + std::to_string(n) + " vertices");
  std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k)
      lo[std::size_t(k)] = std::min(lo[std::size_t(k)], mesh.positions[3 * v + std::size_t(k)]),
      hi[std::size_t(k)] = std::max(hi[std::size_t(k)], mesh.positions[3 * v + std::size_t(k)]);
  const double diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  HatchOptions lighting;
  lighting.light = o.light;
  lighting.ambient = o.ambient;
  double extent = 0;
  for (double x : mesh.positions) extent = std::max(extent, std::abs(x));
  const double eps = 1e-4 * std::max(extent, 1e-12);
  for (std::size_t i = 0; i < pixels; ++i) {
    const int32_t t = fb.triangle[i];
    if (t < 0) continue;
    const int32_t* tri = &mesh.triangles[3 * std::size_t(t)];
    V3 p = V3::Zero(), nrm = V3::Zero(), d1 = V3::Zero(), d2 = V3::Zero();
    double spread = 0;
    const V3 ref1 = detail::vec3_at(c.dir1, std::size_t(tri[0])), ref2 = detail::vec3_at(c.dir2, std::size_t(tri[0]));
    for (int k = 0; k < 3; ++k) {
      const auto v = std::size_t(tri[k]);
      const double w = lambda[i][std::size_t(k)];
      p += w * detail::vec3_at(mesh.positions, v);
      spread += w * std::abs(c.k1[v] - c.k2[v]);
      nrm += w * detail::vec3_at(c.normals, v);
      const V3 a = detail::vec3_at(c.dir1, v), b = detail::vec3_at(c.dir2, v);
      d1 += w * (a.dot(ref1) < 0 ? -a : a);  // directions have no sign: align to the first corner
      d2 += w * (b.dot(ref2) < 0 ? -b : b);
    }
    if (nrm.norm() > 0) nrm.normalize();
    for (int k = 0; k < 3; ++k) {
      fb.normal[3 * i + std::size_t(k)] = float(nrm[k]);
      fb.position[3 * i + std::size_t(k)] = float(p[k]);
    }
    const auto sp = proj.project(arr(p));
    const auto e1 = image_direction(proj, p, sp, d1, eps), e2 = image_direction(proj, p, sp, d2, eps);
    fb.dir1[2 * i] = e1[0], fb.dir1[2 * i + 1] = e1[1];
    fb.dir2[2 * i] = e2[0], fb.dir2[2 * i + 1] = e2[1];
    const auto to_viewer = proj.to_viewer(arr(p));
    fb.n_dot_v[i] = float(nrm.dot(V3(to_viewer[0], to_viewer[1], to_viewer[2])));
    fb.anisotropy[i] = std::isfinite(spread) ? float(spread * diagonal) : 0.0f;
    fb.grey[i] = float(std::clamp(1 - hatch_darkness(arr(p), arr(nrm), proj, lighting), 0.0, 1.0));
  }
  filter_frame_buffer(fb, o.camera, o.filter, o.filter_radius);
  return fb;
}

}  // namespace surfvol
