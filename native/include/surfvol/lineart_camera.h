// Cameras and a software depth buffer for the line-art capability (thesis
// Section 3.5). The thesis renders the view into the OpenGL z-buffer to solve
// the visibility of strokes ("hidden lines"); the core has no GPU, so a small
// scan-line rasterizer stands in for it. Image coordinates: x to the right,
// y downwards (as in SVG), pixel (i, j) covers [i, i+1) x [j, j+1).
#pragma once
#include <array>
#include <span>
#include <vector>

#include "surfvol/mesh.h"

namespace surfvol {

struct DrawingCamera {
  std::array<double, 3> eye{0, 0, 5}, target{0, 0, 0}, up{0, 0, 1};
  double fov_y_degrees = 35;       // vertical field of view (perspective)
  bool orthographic = false;
  double ortho_height = 2;       // visible height in world units (orthographic)
  int width = 800, height = 600; // image size in pixels
};

// A camera looking at the centre of the mesh's bounding box from the
// direction `from` (need not be unit; default a three-quarter view from
// +x, -y, +z), far enough that the bounding sphere fits into the image with
// a 5% margin; up is +z unless `from` is (anti)parallel to it.
DrawingCamera frame_bounding_box(MeshView mesh, int width = 800, int height = 600, double fov_y_degrees = 35,
                          bool orthographic = false, std::array<double, 3> from = {1, -1.6, 0.9});

// The projection of a camera, precomputed. Throws InvalidInput for a
// degenerate camera (eye == target, up parallel to the view, fov outside
// (0, 180), non-positive image size or ortho height).
class Projection {
 public:
  explicit Projection(const DrawingCamera& camera);
  // Pixel coordinates and view depth (distance along the view axis, > 0 in
  // front of the eye).
  std::array<double, 3> project(const std::array<double, 3>& p) const;
  // Unit vector from p towards the viewer (-forward for orthographic).
  std::array<double, 3> to_viewer(const std::array<double, 3>& p) const;
  // World length of one pixel at view depth z (perspective: z / focal length).
  double pixel_size(double depth) const { return camera_.orthographic ? 1 / scale_ : depth / scale_; }
  const DrawingCamera& camera() const { return camera_; }

 private:
  DrawingCamera camera_;
  std::array<double, 3> right_{}, up_{}, forward_{};
  double scale_ = 1;  // focal length in pixels (perspective) or pixels per unit (orthographic)
};

// Per pixel the view depth of the nearest triangle (+infinity where none).
// Triangles with a corner at or behind the near plane (depth <= near) are
// left out: the default cameras keep the whole mesh in front of the eye.
struct DepthBuffer {
  int width = 0, height = 0;
  std::vector<float> depth;  // width * height, row-major from the top row

  float at(int x, int y) const { return depth[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  // Whether a point at pixel position (x, y) with view depth z is visible:
  // z <= (largest depth of the 3x3 pixels around it) + tolerance. Taking the
  // largest neighbour keeps points on steep triangles and at silhouettes,
  // where the depth changes within a pixel. Outside the image: false.
  bool visible(double x, double y, double z, double tolerance) const;
};

DepthBuffer render_depth(MeshView mesh, const Projection& projection, double near = 1e-6);

}  // namespace surfvol
