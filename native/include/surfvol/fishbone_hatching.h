// Line-art approach 2 of thesis Section 3.5.2 (Rössl & Kobbelt 2000):
// fishbone hatching in image space from the enhanced frame buffer
// (frame_buffer.h).
//
// Segmentation (automatic only): foreground pixels facing the viewer
// (n·v > 0, so the n·v zero contour, the silhouette, separates regions) are
// joined to their 4-neighbours unless the depth jumps (relative difference >
// depth_break: occluding contours) or the max-curvature direction turns by
// more than direction_break_degrees between them (a strong discontinuity of
// the direction field, e.g. at a crease between a cylinder and a plane).
// Pixels whose projected directions vanish are left out. Connected
// components of at least min_region_pixels pixels are the regions.
//
// Fishbone per region: the start point is the given one inside the region or
// the region's pixel nearest its centroid among those at least half the
// region's largest inner distance away from its boundary; the backbone is traced from it
// both ways along the min-curvature field (dir2), the ribs from samples at
// arc-length spacing `spacing` on the backbone both ways along the
// max-curvature field (dir1). Tracing: midpoint rule with step h on the
// field interpolated bilinearly from the region's pixels (signs aligned with
// the travel direction), so every polygon has constant edge length h; a
// trace stops where it would leave the region, the field vanishes or turns by
// more than 90 degrees in one step, or where it closes (back within h of its
// start; then it is not traced backwards).
//
// Tone mapping (thesis): every rib point has the grey value c of its pixel
// clamped to [c_min, c_max]; the rib is a stroke of constant width w of
// which the black portion (1 - c) w is drawn (Drawing::widths) over a white
// band of width w (Drawing::bands), and the ribs of a region are drawn in
// bit-reversed index order (the j-th drawn rib is rev(j) along the backbone),
// so where ribs crowd together the ones surviving the overpainting are evenly
// spread. Cross hatches (layer CrossHatch): lines along dir2 traced from
// samples at `spacing` on the rib through the start point, kept where
// c < c_min, black portion only (no band, drawn in plain order) of width
// -c' w with the offset grey c' = c - c_min (i.e. the rule (1 - g) w with
// g = 1 + c', zero at c_min and c_min w at black).
//
// Not implemented from the thesis: interactive segmentation and start
// points picked with the mouse (start_points stands in), key ribs and
// blended ribs [E0, {alpha_i}], Coons-patch direction fields, filtering of
// the buffers.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "surfvol/curvature_lines.h"
#include "surfvol/frame_buffer.h"

namespace surfvol {

struct FishboneOptions {
  double w = 4;             // stroke width in pixels (constant)
  double h = 2;             // polygon edge length in pixels
  double spacing = 0;       // rib distance along the backbone in pixels; 0: w (then the ink fraction is 1 - c)
  double c_min = 0.3, c_max = 0.9;  // grey clamp, 0 <= c_min < c_max <= 1
  bool cross_hatching = true;
  bool silhouettes = true;  // the n·v zero contour (silhouette_contours) as layer Silhouette
  double silhouette_width = 1.5;  // pixels
  double direction_break_degrees = 30;
  double depth_break = 0.02;
  int min_region_pixels = 200;
  // Start points in pixels (x, y); the first one in a region is its start.
  std::vector<std::array<double, 2>> start_points;
};

struct FishboneResult {
  Drawing drawing;                               // pixel widths; world widths from the camera
  std::vector<int32_t> labels;                   // per pixel: region, -1 none
  int num_regions = 0;
  std::vector<std::array<double, 2>> starts;     // per region: start point (pixels)
  ImagePolylines backbones;                      // per region: its backbone
  std::vector<uint32_t> rib_counts;              // per region: ribs drawn
};

// The position in the drawing order of every rib: order[j] = the rib drawn
// j-th among count ribs, i.e. the indices 0..count-1 sorted by bit-reversed
// value over ceil(log2 count) bits.
std::vector<uint32_t> bit_reversed_order(uint32_t count);

// `fb` must be render_frame_buffer(..) with `camera` (the camera converts
// pixel widths to world widths). Throws InvalidInput for bad options, an
// empty or inconsistent frame buffer, or a camera of another image size.
FishboneResult fishbone_hatching(const FrameBuffer& fb, const DrawingCamera& camera, const FishboneOptions& options = {});

}  // namespace surfvol
