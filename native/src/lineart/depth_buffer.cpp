// Cameras and the software z-buffer that solves the visibility of strokes
// (thesis Section 3.5.1 uses the OpenGL z-buffer for it); the scan conversion
// is in rasterize.h.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/vec3.h"
#include "lineart/rasterize.h"
#include "surfvol/errors.h"
#include "surfvol/lineart_camera.h"

namespace surfvol {
using detail::V3;

namespace {

V3 vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<double, 3> arr(const V3& v) { return {v.x(), v.y(), v.z()}; }

constexpr double kMargin = 1.05;  // frame_bounding_box: bounding sphere plus 5%

}  // namespace

DrawingCamera frame_bounding_box(MeshView mesh, int width, int height, double fov_y_degrees, bool orthographic,
                          std::array<double, 3> from) {
  validate_mesh(mesh);
  V3 lo = V3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const V3 p = detail::vec3_at(mesh.positions, v);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const V3 centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-12) * kMargin;
  V3 dir = vec(from);
  if (!(dir.norm() > 0)) throw InvalidInput("frame_bounding_box: the view direction is zero");
  dir.normalize();
  DrawingCamera c;
  c.width = width;
  c.height = height;
  c.fov_y_degrees = fov_y_degrees;
  c.orthographic = orthographic;
  c.up = std::abs(dir.z()) > 0.99 ? std::array<double, 3>{0, 1, 0} : std::array<double, 3>{0, 0, 1};
  const double aspect = double(width) / std::max(height, 1);
  // The bounding sphere must fit into the narrower of the two fields of view.
  const double half_v = 0.5 * fov_y_degrees * M_PI / 180;
  const double half_narrow = aspect >= 1 ? half_v : std::atan(std::tan(half_v) * aspect);
  const double distance = radius / std::sin(half_narrow);
  c.target = arr(centre);
  c.eye = arr(centre + distance * dir);
  c.ortho_height = 2 * radius / std::min(1.0, aspect);
  return c;
}

Projection::Projection(const DrawingCamera& camera) : camera_(camera) {
  if (camera.width <= 0 || camera.height <= 0)
    throw InvalidInput("camera: image size " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                       " is not positive");
  for (double x : {camera.eye[0], camera.eye[1], camera.eye[2], camera.target[0], camera.target[1],
                   camera.target[2], camera.up[0], camera.up[1], camera.up[2]})
    if (!std::isfinite(x)) throw InvalidInput("camera: eye, target and up must be finite");
  const V3 forward = vec(camera.target) - vec(camera.eye);
  if (!(forward.norm() > 0)) throw InvalidInput("camera: eye and target coincide");
  const V3 f = forward.normalized();
  const V3 r = f.cross(vec(camera.up));
  if (!(r.norm() > 1e-9 * vec(camera.up).norm()) || !(vec(camera.up).norm() > 0))
    throw InvalidInput("camera: up is zero or parallel to the view direction");
  const V3 rn = r.normalized();
  forward_ = arr(f);
  right_ = arr(rn);
  up_ = arr(rn.cross(f));
  if (camera.orthographic) {
    if (!(camera.ortho_height > 0)) throw InvalidInput("camera: ortho_height must be positive");
    scale_ = camera.height / camera.ortho_height;
  } else {
    if (!(camera.fov_y_degrees > 0 && camera.fov_y_degrees < 180))
      throw InvalidInput("camera: fov_y_degrees must be in (0, 180), got " + std::to_string(camera.fov_y_degrees));
    scale_ = 0.5 * camera.height / std::tan(0.5 * camera.fov_y_degrees * M_PI / 180);
  }
}

std::array<double, 3> Projection::project(const std::array<double, 3>& p) const {
  const V3 d = vec(p) - vec(camera_.eye);
  const double x = d.dot(vec(right_)), y = d.dot(vec(up_)), z = d.dot(vec(forward_));
  const double s = camera_.orthographic ? scale_ : scale_ / z;
  return {0.5 * camera_.width + s * x, 0.5 * camera_.height - s * y, z};
}

std::array<double, 3> Projection::to_viewer(const std::array<double, 3>& p) const {
  if (camera_.orthographic) return {-forward_[0], -forward_[1], -forward_[2]};
  return arr((vec(camera_.eye) - vec(p)).normalized());
}

bool DepthBuffer::visible(double x, double y, double z, double tolerance) const {
  if (!(x >= 0 && y >= 0 && x < width && y < height)) return false;
  const int i = int(x), j = int(y);
  float deepest = 0;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int a = std::clamp(i + di, 0, width - 1), b = std::clamp(j + dj, 0, height - 1);
      deepest = std::max(deepest, at(a, b));
    }
  return z <= double(deepest) + tolerance;
}

DepthBuffer render_depth(MeshView mesh, const Projection& projection, double near) {
  validate_mesh(mesh);
  const DrawingCamera& camera = projection.camera();
  DepthBuffer buffer;
  buffer.width = camera.width;
  buffer.height = camera.height;
  buffer.depth.assign(std::size_t(camera.width) * std::size_t(camera.height), std::numeric_limits<float>::infinity());
  detail::rasterize(mesh, projection, near, buffer.depth, [](std::size_t, int, int, double, const std::array<double, 3>&) {});
  return buffer;
}

}  // namespace surfvol
