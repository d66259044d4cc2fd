// Line-art approach 2 (thesis 3.5.2): segmentation of the enhanced frame
// buffer, fishbone strokes and their tone mapping. See fishbone_hatching.h.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "surfvol/errors.h"
#include "surfvol/fishbone_hatching.h"

namespace surfvol {

namespace {

using P2 = std::array<double, 2>;

struct Sampler {
  const FrameBuffer& fb;
  const std::vector<int32_t>& labels;

  int label_at(const P2& p) const {
    const double fx = std::floor(p[0]), fy = std::floor(p[1]);
    if (!(fx >= 0 && fy >= 0 && fx < fb.width && fy < fb.height)) return -1;
    return labels[std::size_t(fy) * std::size_t(fb.width) + std::size_t(fx)];
  }

  // Bilinear weights of the (up to 4) pixel centres around p that belong to
  // region r, renormalised; calls f(pixel index, weight).
  template <class F>
  bool for_weights(const P2& p, int r, F&& f) const {
    const double u = p[0] - 0.5, v = p[1] - 0.5;
    const double x0 = std::floor(u), y0 = std::floor(v), ax = u - x0, ay = v - y0;
    std::array<std::pair<std::size_t, double>, 4> taps{};
    int n = 0;
    double total = 0;
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const double x = x0 + dx, y = y0 + dy;
        if (x < 0 || y < 0 || x >= fb.width || y >= fb.height) continue;
        const std::size_t i = std::size_t(y) * std::size_t(fb.width) + std::size_t(x);
        if (labels[i] != r) continue;
        const double w = (dx ? ax : 1 - ax) * (dy ? ay : 1 - ay);
        taps[std::size_t(n++)] = {i, w};
        total += w;
      }
    if (n == 0) return false;
    for (int k = 0; k < n; ++k) f(taps[std::size_t(k)].first, total > 0 ? taps[std::size_t(k)].second / total : 1.0 / n);
    return true;
  }

  // The direction field (dir1 or dir2) at p in region r, signs aligned with
  // `along`, normalised; nullopt where it vanishes.
  std::optional<P2> direction(const std::vector<float>& field, const P2& p, int r, const P2& along) const {
    double x = 0, y = 0;
    for_weights(p, r, [&](std::size_t i, double w) {
      double a = field[2 * i], b = field[2 * i + 1];
      if (a * along[0] + b * along[1] < 0) a = -a, b = -b;
      x += w * a, y += w * b;
    });
    const double len = std::hypot(x, y);
    if (!(len > 0.5)) return std::nullopt;  // cancelling directions: a singularity of the field
    return P2{x / len, y / len};
  }
};

// Traces from p along the field until it leaves region r or closes (comes
// back within h of p); the points after p (edge length h).
std::vector<P2> trace(const Sampler& s, const std::vector<float>& field, P2 p, P2 along, int r, double h,
                      std::size_t max_steps, bool* closed = nullptr) {
  std::vector<P2> out;
  const P2 origin = p;
  for (std::size_t step = 0; step < max_steps; ++step) {
    const auto d0 = s.direction(field, p, r, along);
    if (!d0) break;
    const P2 mid{p[0] + 0.5 * h * (*d0)[0], p[1] + 0.5 * h * (*d0)[1]};
    if (s.label_at(mid) != r) break;
    const auto d1 = s.direction(field, mid, r, *d0);
    if (!d1 || (*d1)[0] * along[0] + (*d1)[1] * along[1] <= 0) break;
    const P2 next{p[0] + h * (*d1)[0], p[1] + h * (*d1)[1]};
    if (s.label_at(next) != r) break;
    if (step > 2 && std::hypot(next[0] - origin[0], next[1] - origin[1]) < h) {
      if (closed) *closed = true;
      break;
    }
    out.push_back(next);
    along = *d1;
    p = next;
  }
  return out;
}

// Both ways from p: the backward points reversed, p, the forward points.
std::vector<P2> trace_both(const Sampler& s, const std::vector<float>& field, const P2& p, int r, double h,
                           std::size_t max_steps) {
  const std::size_t i = std::size_t(std::floor(p[1])) * std::size_t(s.fb.width) + std::size_t(std::floor(p[0]));
  const P2 d{field[2 * i], field[2 * i + 1]};
  bool closed = false;
  std::vector<P2> line{p};
  const std::vector<P2> fwd = trace(s, field, p, d, r, h, max_steps, &closed);
  if (!closed) {  // a closed line is complete without the backward half
    const std::vector<P2> back = trace(s, field, p, {-d[0], -d[1]}, r, h, max_steps);
    line.assign(back.rbegin(), back.rend());
    line.push_back(p);
  }
  line.insert(line.end(), fwd.begin(), fwd.end());
  return line;
}

// Points at arc-length spacing along a polyline, through its point `origin`
// (the start point) and outwards in both directions, in polyline order.
std::vector<P2> resample(const std::vector<P2>& line, std::size_t origin, double spacing) {
  std::vector<double> arc(line.size(), 0);
  for (std::size_t i = 1; i < line.size(); ++i)
    arc[i] = arc[i - 1] + std::hypot(line[i][0] - line[i - 1][0], line[i][1] - line[i - 1][1]);
  const double a0 = arc[origin];
  const auto first = long(std::ceil(-a0 / spacing - 1e-9)), last = long(std::floor((arc.back() - a0) / spacing + 1e-9));
  std::vector<P2> out;
  std::size_t seg = 0;
  for (long k = first; k <= last; ++k) {
    const double a = a0 + double(k) * spacing;
    while (seg + 2 < line.size() && arc[seg + 1] < a) ++seg;
    if (line.size() == 1) return {line[0]};
    const double len = arc[seg + 1] - arc[seg], t = len > 0 ? std::clamp((a - arc[seg]) / len, 0.0, 1.0) : 0;
    out.push_back({line[seg][0] + t * (line[seg + 1][0] - line[seg][0]), line[seg][1] + t * (line[seg + 1][1] - line[seg][1])});
  }
  return out;
}

// Union-find over pixels.
int32_t find(std::vector<int32_t>& parent, int32_t i) {
  while (parent[std::size_t(i)] != i) i = parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
  return i;
}

void validate(const FrameBuffer& fb, const DrawingCamera& camera, const FishboneOptions& o) {
  const std::size_t n = fb.size();
  if (fb.width <= 0 || fb.height <= 0 || fb.depth.size() != n || fb.triangle.size() != n || fb.normal.size() != 3 * n ||
      fb.position.size() != 3 * n || fb.dir1.size() != 2 * n || fb.dir2.size() != 2 * n || fb.n_dot_v.size() != n ||
      fb.grey.size() != n)
    throw InvalidInput("fishbone_hatching: the frame buffer is empty or its arrays do not match " +
                       std::to_string(fb.width) + "x" + std::to_string(fb.height) + " pixels");
  if (camera.width != fb.width || camera.height != fb.height)
    throw InvalidInput("fishbone_hatching: the camera's image is " + std::to_string(camera.width) + "x" +
                       std::to_string(camera.height) + ", the frame buffer's " + std::to_string(fb.width) + "x" +
                       std::to_string(fb.height));
  for (double v : {o.w, o.h, o.spacing, o.c_min, o.c_max, o.silhouette_width, o.direction_break_degrees, o.depth_break})
    if (!std::isfinite(v)) throw InvalidInput("fishbone_hatching: options must be finite");
  if (!(o.w > 0) || !(o.h > 0) || o.spacing < 0 || !(o.silhouette_width > 0))
    throw InvalidInput("fishbone_hatching: w, h and silhouette_width must be positive, spacing >= 0");
  if (!(o.c_min >= 0 && o.c_min < o.c_max && o.c_max <= 1))
    throw InvalidInput("fishbone_hatching: need 0 <= c_min < c_max <= 1, got c_min " + std::to_string(o.c_min) +
                       ", c_max " + std::to_string(o.c_max));
  if (!(o.direction_break_degrees > 0 && o.direction_break_degrees <= 90) || !(o.depth_break > 0))
    throw InvalidInput("fishbone_hatching: direction_break_degrees must be in (0, 90], depth_break positive");
  if (o.synthetic_fields && (fb.anisotropy.size() != n || !(o.umbilic >= 0) || !std::isfinite(o.umbilic)))
    throw InvalidInput("fishbone_hatching: synthetic_fields needs the frame buffer's anisotropy and umbilic >= 0");
  if (o.min_region_pixels < 1) throw InvalidInput("fishbone_hatching: min_region_pixels must be at least 1");
  if (!o.face_patches.empty())
    for (std::size_t i = 0; i < n; ++i)
      if (fb.triangle[i] >= 0 && std::size_t(fb.triangle[i]) >= o.face_patches.size())
        throw InvalidInput("fishbone_hatching: face_patches has " + std::to_string(o.face_patches.size()) +
                           " triangles, pixel " + std::to_string(i) + " shows triangle " +
                           std::to_string(fb.triangle[i]));
  if (o.boundaries.offsets.empty() || o.boundaries.offsets.front() != 0 ||
      o.boundaries.offsets.back() != o.boundaries.num_points() || o.boundaries.points.size() % 2 != 0 ||
      !std::is_sorted(o.boundaries.offsets.begin(), o.boundaries.offsets.end()))
    throw InvalidInput("fishbone_hatching: boundaries: offsets must start at 0, rise and end at the point count");
  for (double v : o.boundaries.points)
    if (!std::isfinite(v)) throw InvalidInput("fishbone_hatching: a boundary point is not finite");
  for (const auto& p : o.key_points)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) throw InvalidInput("fishbone_hatching: a key point is not finite");
  for (std::size_t k = 0; k < o.start_points.size(); ++k)
    if (!std::isfinite(o.start_points[k][0]) || !std::isfinite(o.start_points[k][1]))
      throw InvalidInput("fishbone_hatching: start point " + std::to_string(k) + " is not finite");
}

// Pixels under the drawn boundaries: each segment walked in steps of at
// most 1/4 pixel, so a segment never jumps a pixel.
std::vector<uint8_t> boundary_pixels(const FrameBuffer& fb, const ImagePolylines& lines) {
  std::vector<uint8_t> cut(fb.size(), 0);
  for (std::size_t k = 0; k < lines.size(); ++k)
    for (uint32_t i = lines.offsets[k]; i + 1 < lines.offsets[k + 1]; ++i) {
      const double x0 = lines.points[2 * i], y0 = lines.points[2 * i + 1];
      const double x1 = lines.points[2 * i + 2], y1 = lines.points[2 * i + 3];
      const auto steps = std::size_t(std::ceil(4 * std::hypot(x1 - x0, y1 - y0))) + 1;
      for (std::size_t s = 0; s <= steps; ++s) {
        const double t = double(s) / double(steps), x = std::floor(x0 + t * (x1 - x0)), y = std::floor(y0 + t * (y1 - y0));
        if (x >= 0 && y >= 0 && x < fb.width && y < fb.height) cut[std::size_t(y) * std::size_t(fb.width) + std::size_t(x)] = 1;
      }
    }
  return cut;
}

std::vector<int32_t> segment(const FrameBuffer& fb, const FishboneOptions& o, int& num_regions) {
  const std::size_t n = fb.size(), width = std::size_t(fb.width);
  const std::vector<uint8_t> cut = boundary_pixels(fb, o.boundaries);
  // Umbilic pixels (with synthetic fields) need no directions: theirs are arbitrary.
  const auto umbilic = [&](std::size_t i) { return o.synthetic_fields && fb.anisotropy[i] < o.umbilic; };
  const auto usable = [&](std::size_t i) {
    return fb.triangle[i] >= 0 && fb.n_dot_v[i] > 0 && !cut[i] &&
           (umbilic(i) || ((fb.dir1[2 * i] != 0 || fb.dir1[2 * i + 1] != 0) &&
                           (fb.dir2[2 * i] != 0 || fb.dir2[2 * i + 1] != 0)));
  };
  const double cos_break = std::cos(o.direction_break_degrees * M_PI / 180);
  const auto joined = [&](std::size_t i, std::size_t j) {
    if (!usable(j)) return false;
    const double zi = fb.depth[i], zj = fb.depth[j];
    if (std::abs(zi - zj) > o.depth_break * std::min(zi, zj)) return false;
    if (!o.face_patches.empty() &&
        o.face_patches[std::size_t(fb.triangle[i])] != o.face_patches[std::size_t(fb.triangle[j])])
      return false;
    if (umbilic(i) || umbilic(j)) return umbilic(i) == umbilic(j);  // umbilic areas are regions of their own
    return std::abs(fb.dir1[2 * i] * fb.dir1[2 * j] + fb.dir1[2 * i + 1] * fb.dir1[2 * j + 1]) >= cos_break;
  };
  std::vector<int32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!usable(i)) continue;
    const std::size_t x = i % width;
    for (const std::size_t j : {x + 1 < width ? i + 1 : n, i + width})
      if (j < n && joined(i, j)) parent[std::size_t(find(parent, int32_t(i)))] = find(parent, int32_t(j));
  }
  std::vector<int32_t> size(n, 0), labels(n, -1), id(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (usable(i)) ++size[std::size_t(find(parent, int32_t(i)))];
  num_regions = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!usable(i)) continue;
    const auto root = std::size_t(find(parent, int32_t(i)));
    if (size[root] < o.min_region_pixels) continue;
    if (id[root] < 0) id[root] = num_regions++;
    labels[i] = id[root];
  }
  return labels;
}

}  // namespace

std::vector<uint32_t> bit_reversed_order(uint32_t count) {
  int bits = 0;
  while ((uint64_t(1) << bits) < count) ++bits;
  std::vector<uint32_t> order;
  order.reserve(count);
  for (uint64_t j = 0; j < (uint64_t(1) << bits); ++j) {
    uint64_t r = 0;
    for (int b = 0; b < bits; ++b)
      if (j >> b & 1) r |= uint64_t(1) << (bits - 1 - b);
    if (r < count) order.push_back(uint32_t(r));
  }
  return order;
}

FishboneResult fishbone_hatching(const FrameBuffer& fb, const DrawingCamera& camera, const FishboneOptions& o) {
  validate(fb, camera, o);
  const Projection proj(camera);
  FishboneResult res;
  res.labels = segment(fb, o, res.num_regions);
  const Sampler s{fb, res.labels};
  // The direction fields traced: the frame buffer's, replaced by a Coons
  // field in regions of umbilic pixels (segment keeps them apart).
  res.synthetic.assign(std::size_t(res.num_regions), 0);
  std::vector<float> synthetic1, synthetic2;
  if (o.synthetic_fields) {
    for (std::size_t i = 0; i < fb.size(); ++i)
      if (res.labels[i] >= 0 && fb.anisotropy[i] < o.umbilic) res.synthetic[std::size_t(res.labels[i])] = 1;
    if (std::find(res.synthetic.begin(), res.synthetic.end(), 1) != res.synthetic.end()) {
      synthetic1 = fb.dir1, synthetic2 = fb.dir2;
      for (int32_t r = 0; r < res.num_regions; ++r)
        if (res.synthetic[std::size_t(r)]) coons_direction_field(res.labels, fb.width, fb.height, r, synthetic1, synthetic2);
    }
  }
  const std::vector<float>& dir1 = synthetic1.empty() ? fb.dir1 : synthetic1;
  const std::vector<float>& dir2 = synthetic2.empty() ? fb.dir2 : synthetic2;
  const std::size_t width = std::size_t(fb.width);
  const double spacing = o.spacing > 0 ? o.spacing : o.w;
  Drawing& d = res.drawing;
  d.width = fb.width;
  d.height = fb.height;

  // Appends a point at p with black width `black`; depth and the 3D point by
  // interpolation over the pixels of region r (or, for r < 0, the nearest
  // foreground pixel).
  const auto add_point = [&](const P2& p, int r, double black) {
    double z = 0, pos[3] = {0, 0, 0};
    const auto take = [&](std::size_t i, double w) {
      z += w * fb.depth[i];
      for (int k = 0; k < 3; ++k) pos[k] += w * fb.position[3 * i + std::size_t(k)];
    };
    if (r < 0 || !s.for_weights(p, r, take)) {
      // Silhouette points lie between pixels: the nearest foreground pixel of the 3x3 around.
      double best = std::numeric_limits<double>::infinity();
      std::size_t pick = SIZE_MAX;
      const long cx = long(std::floor(p[0])), cy = long(std::floor(p[1]));
      for (long y = cy - 1; y <= cy + 1; ++y)
        for (long x = cx - 1; x <= cx + 1; ++x) {
          if (x < 0 || y < 0 || x >= fb.width || y >= fb.height) continue;
          const std::size_t i = std::size_t(y) * width + std::size_t(x);
          const double dist = std::hypot(double(x) + 0.5 - p[0], double(y) + 0.5 - p[1]);
          if (fb.triangle[i] >= 0 && dist < best) best = dist, pick = i;
        }
      if (pick == SIZE_MAX) return false;
      take(pick, 1);
    }
    d.points.insert(d.points.end(), {p[0], p[1]});
    d.points3d.insert(d.points3d.end(), {pos[0], pos[1], pos[2]});
    d.depth.push_back(z);
    d.widths.push_back(black);
    d.world_widths.push_back(black * proj.pixel_size(z));
    return true;
  };
  const auto end_stroke = [&](StrokeLayer layer, double band) {
    const std::size_t start = d.offsets.back();
    if (d.num_points() - start >= 2) {
      d.offsets.push_back(uint32_t(d.num_points()));
      d.layers.push_back(layer);
      d.bands.push_back(band);
    } else {
      d.points.resize(2 * start), d.points3d.resize(3 * start), d.depth.resize(start), d.widths.resize(start),
          d.world_widths.resize(start);
    }
  };
  const auto grey = [&](const P2& p, int r) {
    double c = 0;
    s.for_weights(p, r, [&](std::size_t i, double w) { c += w * fb.grey[i]; });
    return c;
  };

  if (o.silhouettes) {
    const ImagePolylines contours = silhouette_contours(fb, 0);
    for (std::size_t k = 0; k < contours.size(); ++k) {
      for (uint32_t i = contours.offsets[k]; i < contours.offsets[k + 1]; ++i)
        if (!add_point({contours.points[2 * i], contours.points[2 * i + 1]}, -1, o.silhouette_width))
          end_stroke(StrokeLayer::Silhouette, 0);
      end_stroke(StrokeLayer::Silhouette, 0);
    }
  }

  // Start points: given ones first, else the region pixel nearest the centroid.
  const auto regions = std::size_t(res.num_regions);
  res.starts.assign(regions, {NAN, NAN});
  for (const P2& p : o.start_points) {
    const int r = s.label_at(p);
    if (r >= 0 && std::isnan(res.starts[std::size_t(r)][0])) res.starts[std::size_t(r)] = p;
  }
  std::vector<std::array<double, 3>> sums(regions, {0, 0, 0});
  for (std::size_t i = 0; i < fb.size(); ++i)
    if (res.labels[i] >= 0) {
      auto& a = sums[std::size_t(res.labels[i])];
      a[0] += double(i % width) + 0.5, a[1] += double(i / width) + 0.5, a[2] += 1;
    }
  // Chamfer distance (in pixels) to the nearest pixel outside the own region:
  // the automatic start is the pixel nearest the centroid among those at
  // least half the region's largest distance from its boundary, so that the
  // backbone does not start on the boundary of a ring or a thin region.
  std::vector<double> inner(fb.size(), 0);
  const std::size_t height = std::size_t(fb.height);
  const auto relax = [&](std::size_t i, long dx, long dy, double cost) {
    const long x = long(i % width) + dx, y = long(i / width) + dy;
    const bool outside = x < 0 || y < 0 || x >= fb.width || y >= fb.height;
    const std::size_t j = outside ? 0 : std::size_t(y) * width + std::size_t(x);
    const double dj = outside || res.labels[j] != res.labels[i] ? 0 : inner[j];
    inner[i] = std::min(inner[i], dj + cost);
  };
  for (std::size_t i = 0; i < fb.size(); ++i)
    if (res.labels[i] >= 0) {
      inner[i] = std::numeric_limits<double>::infinity();
      relax(i, -1, 0, 1), relax(i, 0, -1, 1), relax(i, -1, -1, M_SQRT2), relax(i, 1, -1, M_SQRT2);
    }
  for (std::size_t i = width * height; i-- > 0;)
    if (res.labels[i] >= 0) relax(i, 1, 0, 1), relax(i, 0, 1, 1), relax(i, 1, 1, M_SQRT2), relax(i, -1, 1, M_SQRT2);
  std::vector<double> deepest(regions, 0);
  for (std::size_t i = 0; i < fb.size(); ++i)
    if (res.labels[i] >= 0) deepest[std::size_t(res.labels[i])] = std::max(deepest[std::size_t(res.labels[i])], inner[i]);
  std::vector<uint8_t> given(regions, 0);
  for (std::size_t r = 0; r < regions; ++r) given[r] = !std::isnan(res.starts[r][0]);
  std::vector<double> best(regions, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < fb.size(); ++i) {
    const int r = res.labels[i];
    if (r < 0 || given[std::size_t(r)] || inner[i] < 0.5 * deepest[std::size_t(r)]) continue;
    const auto& a = sums[std::size_t(r)];
    const double x = double(i % width) + 0.5, y = double(i / width) + 0.5;
    const double dist = std::hypot(x - a[0] / a[2], y - a[1] / a[2]);
    if (dist < best[std::size_t(r)]) best[std::size_t(r)] = dist, res.starts[std::size_t(r)] = {x, y};
  }

  // Traces are capped at the region's bounding-box half perimeter each way:
  // near umbilics and in noisy fields streamlines can spiral inside a region.
  std::vector<std::array<double, 4>> box(regions, {INFINITY, INFINITY, -INFINITY, -INFINITY});
  for (std::size_t i = 0; i < fb.size(); ++i)
    if (res.labels[i] >= 0) {
      auto& b = box[std::size_t(res.labels[i])];
      const double x = double(i % width), y = double(i / width);
      b = {std::min(b[0], x), std::min(b[1], y), std::max(b[2], x + 1), std::max(b[3], y + 1)};
    }
  for (std::size_t r = 0; r < regions; ++r) {
    const int ri = int(r);
    const std::size_t max_steps = std::size_t((box[r][2] - box[r][0] + box[r][3] - box[r][1]) / o.h) + 1;
    const P2 start = res.starts[r];
    // Backbone along the min-curvature field.
    const std::vector<P2> backbone = trace_both(s, dir2, start, ri, o.h, max_steps);
    for (const P2& p : backbone) res.backbones.points.insert(res.backbones.points.end(), {p[0], p[1]});
    res.backbones.offsets.push_back(uint32_t(res.backbones.num_points()));
    std::size_t origin = 0;
    for (std::size_t i = 0; i < backbone.size(); ++i)
      if (backbone[i] == start) origin = i;
    const std::vector<P2> samples = resample(backbone, origin, spacing);
    // Ribs along the max-curvature field: traced (all, or the key ribs) ...
    std::vector<uint8_t> is_key(samples.size(), 0);
    bool picked = false;
    for (const P2& q : o.key_points) {
      if (s.label_at(q) != ri || samples.empty()) continue;
      std::size_t nearest = 0;
      for (std::size_t l = 1; l < samples.size(); ++l)
        if (std::hypot(samples[l][0] - q[0], samples[l][1] - q[1]) <
            std::hypot(samples[nearest][0] - q[0], samples[nearest][1] - q[1]))
          nearest = l;
      is_key[nearest] = 1, picked = true;
    }
    if (!picked)
      for (std::size_t l = 0; l < samples.size(); ++l)
        is_key[l] = o.key_rib_every == 0 || l % o.key_rib_every == 0 || l + 1 == samples.size();
    std::vector<std::vector<P2>> ribs(samples.size());
    std::vector<std::array<RibShape, 2>> shapes(samples.size());  // key ribs: forward and backward half
    for (std::size_t l = 0; l < samples.size(); ++l) {
      if (!is_key[l]) continue;
      ribs[l] = trace_both(s, dir1, samples[l], ri, o.h, max_steps);
      const auto at = std::size_t(std::find(ribs[l].begin(), ribs[l].end(), samples[l]) - ribs[l].begin());
      shapes[l][0] = rib_shape({ribs[l].begin() + std::ptrdiff_t(at), ribs[l].end()});
      shapes[l][1] = rib_shape({ribs[l].rend() - std::ptrdiff_t(at) - 1, ribs[l].rend()});
      // The field's sign at the sample is arbitrary: half 0 must be the one
      // to the left of the backbone for every key rib, or blending would mix
      // opposite halves.
      const P2& before = samples[l == 0 ? 0 : l - 1];
      const P2& after = samples[std::min(samples.size() - 1, l + 1)];
      const P2 tangent{after[0] - before[0], after[1] - before[1]};
      const auto side = [&](const RibShape& r) { return tangent[0] * r.e0[1] - tangent[1] * r.e0[0]; };
      const bool forward = shapes[l][0].e0 != std::array<double, 2>{0, 0};
      if (forward ? side(shapes[l][0]) < 0 : side(shapes[l][1]) > 0)
        std::swap(shapes[l][0], shapes[l][1]);
    }
    // ... and blended between the key ribs around them, cut where they leave the region.
    std::size_t previous = SIZE_MAX;
    for (std::size_t l = 0; l < samples.size(); ++l) {
      if (is_key[l]) {
        previous = l;
        continue;
      }
      std::size_t next = l;
      while (next < samples.size() && !is_key[next]) ++next;
      if (previous == SIZE_MAX || next == samples.size()) continue;  // outside the first and last key rib
      const double t = double(l - previous) / double(next - previous);
      std::array<std::vector<P2>, 2> halves;
      for (int k = 0; k < 2; ++k) {
        for (const P2& p : rib_polygon(samples[l], blend_ribs(shapes[previous][std::size_t(k)], shapes[next][std::size_t(k)], t))) {
          if (s.label_at(p) != ri) break;
          halves[std::size_t(k)].push_back(p);
        }
      }
      if (halves[0].empty()) continue;  // the sample itself is outside
      ribs[l].assign(halves[1].rbegin(), halves[1].rend());
      ribs[l].insert(ribs[l].end(), halves[0].begin() + 1, halves[0].end());
    }
    // Drawn in bit-reversed order.
    uint32_t drawn = 0;
    for (uint32_t l : bit_reversed_order(uint32_t(samples.size()))) {
      for (const P2& p : ribs[l]) add_point(p, ri, (1 - std::clamp(grey(p, ri), o.c_min, o.c_max)) * o.w);
      const std::size_t before = d.size();
      end_stroke(StrokeLayer::Hatch, o.w);
      drawn += uint32_t(d.size() - before);
    }
    res.rib_counts.push_back(drawn);
    if (!o.cross_hatching) continue;
    // Cross hatches along the min-curvature field from the rib through the start, where c < c_min.
    const std::vector<P2> key = trace_both(s, dir1, start, ri, o.h, max_steps);
    std::size_t key_origin = 0;
    for (std::size_t i = 0; i < key.size(); ++i)
      if (key[i] == start) key_origin = i;
    for (const P2& q : resample(key, key_origin, spacing)) {
      for (const P2& p : trace_both(s, dir2, q, ri, o.h, max_steps)) {
        const double c = grey(p, ri);
        if (c < o.c_min)
          add_point(p, ri, (o.c_min - c) * o.w);
        else
          end_stroke(StrokeLayer::CrossHatch, 0);
      }
      end_stroke(StrokeLayer::CrossHatch, 0);
    }
  }
  return res;
}

}  // namespace surfvol
