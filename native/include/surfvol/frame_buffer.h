// The "enhanced frame buffer" of line-art approach 2 (thesis Section 3.5.2,
// Rössl & Kobbelt 2000): for one view, per pixel the depth, the normal, both
// principal directions and the grey shading, sampled from the per-vertex data
// interpolated linearly over the triangles (the thesis lets the OpenGL
// rasterizer do this by encoding the values as colours; here the core's
// scan conversion interpolates them, perspective-correctly). And silhouettes
// as the zero contour of n·v, extracted by marching squares.
//
// The fishbone strokes, segmentation and tone mapping built on it are in
// fishbone_hatching.h. As the thesis does before extracting silhouettes and
// strokes, the attribute fields are smoothed by a Gaussian (default) or
// median filter (FrameBufferOptions::filter, filter_frame_buffer).
#pragma once
#include <cstdint>
#include <vector>

#include "surfvol/curvature.h"
#include "surfvol/curvature_lines.h"
#include "surfvol/lineart_camera.h"
#include "surfvol/mesh.h"

namespace surfvol {

enum class BufferFilter { None, Gaussian, Median };

struct FrameBufferOptions {
  DrawingCamera camera;
  // Lighting of the grey values, as in HatchOptions: light direction (zero:
  // head light) and ambient term; grey = 1 - hatch_darkness.
  std::array<double, 3> light{0, 0, 0};
  double ambient = 0;
  // Filtering of the normal, direction and grey fields (filter_frame_buffer):
  // the thesis applies "simple Gaussian or Median filters" to remove the
  // high-frequency noise of the rasterized attributes. Gaussian with sigma
  // filter_radius pixels, or median over the (2 round(filter_radius) + 1)^2
  // window.
  BufferFilter filter = BufferFilter::Gaussian;
  double filter_radius = 1;
};

// Row-major from the top row, width * height pixels. Background pixels have
// depth +infinity, triangle -1, zero normal and directions, n_dot_v = -1
// (treated as facing away, so the object's outline is a zero crossing) and
// grey 1 (paper).
struct FrameBuffer {
  int width = 0, height = 0;
  std::vector<float> depth;       // view depth
  std::vector<int32_t> triangle;  // the visible triangle
  std::vector<float> normal;      // 3 per pixel: interpolated unit normal (world space)
  std::vector<float> position;    // 3 per pixel: the visible surface point (world space, 0 on the background)
  std::vector<float> dir1, dir2;  // 2 per pixel: unit image-space directions of the projected
                                  // principal directions (k1, k2); the vertex directions are
                                  // sign-aligned per triangle before interpolation. Zero where
                                  // a direction projects to (almost) a point.
  std::vector<float> n_dot_v;     // n · (unit vector towards the viewer)
  std::vector<float> grey;        // shading in [0, 1]
  std::vector<float> anisotropy;  // |k1 - k2| times the mesh's bounding-box diagonal (0: umbilic; 0 on the background)

  std::size_t size() const { return std::size_t(width) * std::size_t(height); }
};

// `curvature` supplies normals, dir1, dir2 (e.g. vertex_curvature of the
// mesh). Throws InvalidInput for bad input.
FrameBuffer render_frame_buffer(MeshView mesh, const CurvatureResult& curvature, const FrameBufferOptions& options);

// Filters normal, dir1, dir2 and grey of `fb` (rendered with `camera`) in
// place and recomputes n_dot_v from the filtered normals; depth, triangle and
// position stay. Only foreground pixels whose depth differs by at most 2 %
// from the centre pixel's take part (no blending across occluding contours or
// with the background). Directions are filtered in the double-angle form
// (cos 2θ, sin 2θ), since d and -d are the same direction; zero directions
// stay zero. Gaussian: separable normalised convolution, sigma = radius.
// Median: per channel over the (2 round(radius) + 1)^2 window. None: no-op.
// Throws InvalidInput for radius outside (0, 16] or a camera of another size.
void filter_frame_buffer(FrameBuffer& fb, const DrawingCamera& camera, BufferFilter filter, double radius = 1);

// Polylines in pixel coordinates (x, y: 2 per point); closed contours repeat
// their first point at the end.
struct ImagePolylines {
  std::vector<double> points;
  std::vector<uint32_t> offsets{0};

  std::size_t size() const { return offsets.size() - 1; }
  std::size_t num_points() const { return points.size() / 2; }
};

// The contour n·v = level of the frame buffer by marching squares over the
// pixel centres (linear interpolation along the cell edges; saddle cells are
// resolved by the cell's mean value), chained into polylines. With level 0
// this is the outline and the silhouettes where the visible surface turns
// away; a silhouette in front of a farther front-facing surface is a
// discontinuity of n·v rather than a zero crossing and needs level > 0.
ImagePolylines silhouette_contours(const FrameBuffer& buffer, double level = 0);

}  // namespace surfvol
