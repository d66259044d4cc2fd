// The "enhanced frame buffer" of line-art approach 2 (thesis Section 3.5.2,
// Rössl & Kobbelt 2000): for one view, per pixel the depth, the normal, both
// principal directions and the grey shading, sampled from the per-vertex data
// interpolated linearly over the triangles (the thesis lets the OpenGL
// rasterizer do this by encoding the values as colours; here the core's
// scan conversion interpolates them, perspective-correctly). And silhouettes
// as the zero contour of n·v, extracted by marching squares.
//
// The fishbone strokes, segmentation and tone mapping built on it are in
// fishbone_hatching.h. Not implemented from Section 3.5.2: filtering of the
// buffers and Coons-patch direction fields.
#pragma once
#include <cstdint>
#include <vector>

#include "surfvol/curvature.h"
#include "surfvol/curvature_lines.h"
#include "surfvol/lineart_camera.h"
#include "surfvol/mesh.h"

namespace surfvol {

struct FrameBufferOptions {
  DrawingCamera camera;
  // Lighting of the grey values, as in HatchOptions: light direction (zero:
  // head light) and ambient term; grey = 1 - hatch_darkness.
  std::array<double, 3> light{0, 0, 0};
  double ambient = 0;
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

  std::size_t size() const { return std::size_t(width) * std::size_t(height); }
};

// `curvature` supplies normals, dir1, dir2 (e.g. vertex_curvature of the
// mesh). Throws InvalidInput for bad input.
FrameBuffer render_frame_buffer(MeshView mesh, const CurvatureResult& curvature, const FrameBufferOptions& options);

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
