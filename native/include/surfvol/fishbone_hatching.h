// Line-art approach 2 of thesis Section 3.5.2 (Rössl & Kobbelt 2000):
// fishbone hatching in image space from the enhanced frame buffer
// (frame_buffer.h).
//
// Segmentation: foreground pixels facing the viewer
// (n·v > 0, so the n·v zero contour, the silhouette, separates regions) are
// joined to their 4-neighbours unless the depth jumps (relative difference >
// depth_break: occluding contours) or the max-curvature direction turns by
// more than direction_break_degrees between them (a strong discontinuity of
// the direction field, e.g. at a crease between a cylinder and a plane).
// With face_patches (one patch id per mesh triangle, e.g. crease_patches or
// FeatureGraph::face_patch of the feature lines, thesis 3.4) pixels whose
// visible triangles lie in different patches are not joined either, so
// regions end at creases and feature lines: the per-vertex directions are
// interpolated smoothly across a crease at typical resolutions, so the
// direction test alone keeps e.g. the fandisk in one region.
// Pixels under drawn boundaries and pixels whose projected directions vanish
// (unless umbilic with synthetic_fields) are left out. Connected components
// of at least min_region_pixels pixels are the regions.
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
// Key ribs (key_rib_every > 0 or picked key_points): only the key ribs are
// traced; the ribs between two key ribs on the backbone are blended from
// their [E0, {alpha_i}] shapes (blend_ribs) with t their position between
// them in rib indices, each half (forward, backward from the backbone)
// separately, and cut where they leave the region.
//
// Interactive editing of the thesis is replaced by options: drawn segment
// boundaries (boundaries), picked start points and key ribs (start_points,
// key_points).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "surfvol/curvature_lines.h"
#include "surfvol/frame_buffer.h"
#include "surfvol/mesh.h"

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
  // Per mesh triangle: its patch; empty: no patch boundaries. Pixels on
  // triangles of different patches (or of patch -1, e.g. inside a node of
  // the feature graph, with any pixel of another patch) are not joined.
  std::vector<int32_t> face_patches;
  // Synthetic direction fields where there is no natural one (thesis: "in
  // the presence of umbilic points ... the user can locally define a
  // synthetic direction field" from bilinear Coons patches): pixels with
  // FrameBuffer::anisotropy < umbilic form regions of their own (joined
  // without the direction test, since their directions are arbitrary), and
  // those regions are hatched along coons_direction_field.
  bool synthetic_fields = false;
  double umbilic = 0.2;  // as CurvatureLineOptions::umbilic
  // Key ribs: every key_rib_every-th rib sample on a backbone (and the
  // last) is a key rib, the others are blended; 0: every rib is traced.
  // key_points (pixels) pick key ribs instead: each snaps to the nearest
  // rib sample of the backbone of the region it lies in (regions without
  // key points fall back to key_rib_every).
  uint32_t key_rib_every = 0;
  std::vector<std::array<double, 2>> key_points;
  // Region boundaries drawn by the user (thesis: "the user can now simply
  // draw the segment boundaries on the screen"), polylines in pixels: every
  // pixel a segment passes through is left out, so regions end there.
  ImagePolylines boundaries;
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
  std::vector<uint8_t> synthetic;                // per region: 1 if hatched along a Coons field
};

// Patches of triangles connected across edges where the face normals turn
// by less than crease_degrees (boundary and non-manifold edges separate):
// face_patches for fishbone_hatching that split the regions at creases.
// 30 degrees is the crease angle of the feature-line defaults
// (crease_options). Throws InvalidInput for a bad mesh or angle.
std::vector<int32_t> crease_patches(MeshView mesh, double crease_degrees = 30);

// The synthetic direction field of one region (labels[i] == region) of a
// width x height label image, written into dir1/dir2 (2 per pixel, unit
// image-space vectors) at the region's pixels only: in the region's
// principal frame (s along its longest extent, t across), its lower and upper
// boundary curves c0(s), c1(s) (the pixels' extents per unit bin of s,
// smoothed twice over 1/8 of the length) and the straight segments joining their ends span a
// bilinear Coons patch S(u, v) — with straight sides it is the ruled patch
// (1 - v) c0(u) + v c1(u) — and dir1 = dS/du (along the boundary curves at
// v = 0 and 1, blended in between), dir2 = dS/dv (across). Throws
// InvalidInput for inconsistent sizes or a region of fewer than 2 pixels.
void coons_direction_field(const std::vector<int32_t>& labels, int width, int height, int32_t region,
                           std::vector<float>& dir1, std::vector<float>& dir2);

// A rib polygon of constant edge length h as [E0, {alpha_i}] (thesis 3.5.2):
// the first edge E0 (a vector of length h) fixes the orientation, the turning
// angles alpha_i between successive edges (in (-pi, pi], one per vertex after
// the second) the shape.
struct RibShape {
  std::array<double, 2> e0{0, 0};
  std::vector<double> alpha;
};

// The shape of polygon p0, p1, ... (its edges are assumed of equal length;
// fewer than 2 points: an empty shape with E0 = 0).
RibShape rib_shape(const std::vector<std::array<double, 2>>& polygon);

// The thesis' reconstruction from p0: p1 = p0 + E0 and
// p_k = p0 + E0 + h sum_{i=1}^{k-1} (cos, sin)(theta_0 + sum_{j<=i} gamma_j),
// theta_0 the angle of E0, h = |E0|.
std::vector<std::array<double, 2>> rib_polygon(const std::array<double, 2>& p0, const RibShape& shape);

// The blended rib [G0, {(1 - t) alpha_i + t beta_i}] of key ribs a, b
// (t in [0, 1]): G0 the weighted average of the orientations E0, F0
// (length the weighted length), round((1 - t) |alpha| + t |beta|) angles, the
// longer key rib's angles continuing past the end of the shorter one; where
// one key rib is empty, the other's shape for t on its side (weight >= 0.5),
// else empty. Throws InvalidInput for t outside [0, 1].
RibShape blend_ribs(const RibShape& a, const RibShape& b, double t);

// The position in the drawing order of every rib: order[j] = the rib drawn
// j-th among count ribs, i.e. the indices 0..count-1 sorted by bit-reversed
// value over ceil(log2 count) bits.
std::vector<uint32_t> bit_reversed_order(uint32_t count);

// `fb` must be render_frame_buffer(..) with `camera` (the camera converts
// pixel widths to world widths). Throws InvalidInput for bad options, an
// empty or inconsistent frame buffer, or a camera of another image size.
FishboneResult fishbone_hatching(const FrameBuffer& fb, const DrawingCamera& camera, const FishboneOptions& options = {});

}  // namespace surfvol
