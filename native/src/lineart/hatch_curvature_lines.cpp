// The per-view part of line-art approach 1 (thesis Section 3.5.1): tone
// mapping by drawn arc length (calibrated by the lines' screen spacing), hidden-line removal against a depth buffer,
// silhouette priority, the silhouette edges and given feature edges. See
// curvature_lines.h.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "common/vec3.h"
#include "lineart/triangle_neighbours.h"
#include "surfvol/curvature_lines.h"
#include "surfvol/errors.h"

namespace surfvol {
using detail::V3;

namespace {

constexpr double kAutoTolerance = 0.005;   // depth tolerance: 0.5% of the diagonal
constexpr double kSilhouetteSpacing = 2;   // pixels between silhouette samples

V3 vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<double, 3> arr(const V3& v) { return {v.x(), v.y(), v.z()}; }

// Collects strokes; a stroke with fewer than two points is dropped.
class StrokeWriter {
 public:
  StrokeWriter(Drawing& d, const Projection& proj) : d_(d), proj_(proj) {}
  void add(const std::array<double, 3>& screen, const V3& p, double width) {
    d_.world_widths.push_back(width * proj_.pixel_size(screen[2]));
    d_.points.insert(d_.points.end(), {screen[0], screen[1]});
    d_.points3d.insert(d_.points3d.end(), {p.x(), p.y(), p.z()});
    d_.depth.push_back(screen[2]);
    d_.widths.push_back(width);
  }
  void end(StrokeLayer layer) {
    const std::size_t start = d_.offsets.back(), count = d_.num_points() - start;
    if (count >= 2) {
      d_.offsets.push_back(uint32_t(d_.num_points()));
      d_.layers.push_back(layer);
    } else if (count > 0) {
      d_.points.resize(2 * start);
      d_.points3d.resize(3 * start);
      d_.depth.resize(start);
      d_.widths.resize(start);
      d_.world_widths.resize(start);
    }
  }

 private:
  Drawing& d_;
  const Projection& proj_;
};

double box_diagonal(MeshView mesh) {
  V3 lo = V3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    lo = lo.cwiseMin(detail::vec3_at(mesh.positions, v));
    hi = hi.cwiseMax(detail::vec3_at(mesh.positions, v));
  }
  return (hi - lo).norm();
}

// Silhouette edges (each once): front/back pairs and boundary edges of front triangles.
std::vector<std::array<int32_t, 2>> silhouette_edges(MeshView mesh, const Projection& proj) {
  const std::vector<int32_t> across = detail::triangle_neighbours(mesh);
  const std::size_t m = mesh.num_triangles();
  auto x = [&](int32_t v) { return detail::vec3_at(mesh.positions, std::size_t(v)); };
  std::vector<int8_t> facing(m, 0);  // +1 front, -1 back, 0 degenerate
  for (std::size_t t = 0; t < m; ++t) {
    const V3 a = x(mesh.triangles[3 * t]), b = x(mesh.triangles[3 * t + 1]), c = x(mesh.triangles[3 * t + 2]);
    const V3 nrm = (b - a).cross(c - a);
    const double s = nrm.dot(vec(proj.to_viewer(arr((a + b + c) / 3))));
    facing[t] = s > 0 ? 1 : (s < 0 ? -1 : 0);
  }
  std::vector<std::array<int32_t, 2>> edges;
  for (std::size_t t = 0; t < m; ++t)
    for (int i = 0; i < 3; ++i) {
      const int32_t other = across[3 * t + std::size_t(i)];
      const int32_t u = mesh.triangles[3 * t + std::size_t(i + 1) % 3], w = mesh.triangles[3 * t + std::size_t(i + 2) % 3];
      if (other < 0 ? facing[t] > 0 : (facing[t] > 0 && facing[std::size_t(other)] <= 0)) edges.push_back({u, w});
    }
  return edges;
}

// Chains mesh edges at vertices with exactly two of them, samples the chains
// every kSilhouetteSpacing pixels and writes the visible runs as strokes.
void draw_edge_chains(MeshView mesh, const std::vector<std::array<int32_t, 2>>& edges, const Projection& proj,
                      const DepthBuffer& depth, double tolerance, double width, StrokeLayer layer,
                      StrokeWriter& writer) {
  auto x = [&](int32_t v) { return detail::vec3_at(mesh.positions, std::size_t(v)); };
  std::vector<std::vector<uint32_t>> at(mesh.num_vertices());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    at[std::size_t(edges[e][0])].push_back(uint32_t(e));
    at[std::size_t(edges[e][1])].push_back(uint32_t(e));
  }
  std::vector<uint8_t> used(edges.size(), 0);
  auto other_end = [&](uint32_t e, int32_t v) { return edges[e][0] == v ? edges[e][1] : edges[e][0]; };
  auto extend = [&](std::vector<int32_t>& chain) {
    for (;;) {
      const int32_t v = chain.back();
      if (at[std::size_t(v)].size() != 2) return;
      uint32_t next = UINT32_MAX;
      for (uint32_t e : at[std::size_t(v)])
        if (!used[e]) next = e;
      if (next == UINT32_MAX) return;
      used[next] = 1;
      chain.push_back(other_end(next, v));
    }
  };
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (used[e]) continue;
    used[e] = 1;
    std::vector<int32_t> chain{edges[e][0], edges[e][1]};
    extend(chain);
    std::reverse(chain.begin(), chain.end());
    extend(chain);
    // Sample and split where hidden.
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
      const V3 a = x(chain[k]), b = x(chain[k + 1]);
      const auto sa = proj.project(arr(a)), sb = proj.project(arr(b));
      const double pixels = std::hypot(sb[0] - sa[0], sb[1] - sa[1]);
      const int pieces = std::max(1, int(std::ceil(pixels / kSilhouetteSpacing)));
      for (int i = (k == 0 ? 0 : 1); i <= pieces; ++i) {
        const V3 p = a + (b - a) * (double(i) / pieces);
        const auto s = proj.project(arr(p));
        if (depth.visible(s[0], s[1], s[2], tolerance))
          writer.add(s, p, width);
        else
          writer.end(layer);
      }
    }
    writer.end(layer);
  }
}

// Per family (Max, Min) the mean world spacing of its lines: surface area over
// total line length, exact for evenly spaced parallel lines; 0 without lines.
std::array<double, 2> family_spacing(MeshView mesh, const CurvatureLines& lines) {
  auto x = [&](int32_t v) { return detail::vec3_at(mesh.positions, std::size_t(v)); };
  double area = 0;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const V3 a = x(mesh.triangles[3 * t]), b = x(mesh.triangles[3 * t + 1]), c = x(mesh.triangles[3 * t + 2]);
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  std::array<double, 2> length{0, 0};
  for (std::size_t line = 0; line < lines.size(); ++line)
    length[std::size_t(lines.family[line])] +=
        lines.arc[lines.lines.offsets[line + 1] - 1] - lines.arc[lines.lines.offsets[line]];
  return {length[0] > 0 ? area / length[0] : 0, length[1] > 0 ? area / length[1] : 0};
}

// The screen distance, across the line's screen direction, to the neighbouring
// line `spacing` away on the surface (tangent and normal need not be unit).
double screen_spacing(const Projection& proj, const V3& p, const V3& tangent, const V3& normal, double spacing) {
  const V3 across = normal.cross(tangent);
  const auto s0 = proj.project(arr(p));
  if (!(across.norm() > 0) || !(tangent.norm() > 0)) return spacing / proj.pixel_size(s0[2]);
  const auto s1 = proj.project(arr(p + across.normalized() * spacing));
  const auto s2 = proj.project(arr(p + tangent.normalized() * spacing));
  const double ax = s1[0] - s0[0], ay = s1[1] - s0[1], tx = s2[0] - s0[0], ty = s2[1] - s0[1];
  const double along = std::hypot(tx, ty);
  return along > 0 ? std::abs(ax * ty - ay * tx) / along : std::hypot(ax, ay);
}

}  // namespace

std::size_t Drawing::count(StrokeLayer layer) const { return std::size_t(std::count(layers.begin(), layers.end(), layer)); }

double hatch_darkness(const std::array<double, 3>& point, const std::array<double, 3>& normal,
                      const Projection& projection, const HatchOptions& o) {
  const V3 l = vec(o.light).norm() > 0 ? vec(o.light).normalized() : vec(projection.to_viewer(point));
  const double lambert = std::max(0.0, vec(normal).dot(l));
  return 1 - (o.ambient + (1 - o.ambient) * lambert);
}

Drawing hatch_curvature_lines(MeshView mesh, const CurvatureLines& lines, const HatchOptions& o) {
  validate_mesh(mesh);
  if (lines.family.size() != lines.size() || lines.seed_points.size() != lines.size() ||
      lines.normals.size() != 3 * lines.lines.num_points() || lines.arc.size() != lines.lines.num_points())
    throw InvalidInput("hatch_curvature_lines: the curvature lines are inconsistent (per-line and per-point arrays)");
  for (double v : {o.light[0], o.light[1], o.light[2], o.ambient, o.highlight, o.cross_threshold, o.silhouette_band,
                   o.stroke_width, o.min_width, o.silhouette_width, o.depth_tolerance})
    if (!std::isfinite(v)) throw InvalidInput("hatch_curvature_lines: options must be finite");
  if (!(o.highlight >= 0 && o.highlight < 1) || !(o.cross_threshold >= 0 && o.cross_threshold < 1))
    throw InvalidInput("hatch_curvature_lines: highlight and cross_threshold must be in [0, 1)");
  if (!(o.ambient >= 0 && o.ambient <= 1) || !(o.min_width >= 0 && o.min_width <= 1))
    throw InvalidInput("hatch_curvature_lines: ambient and min_width must be in [0, 1]");
  if (!(o.stroke_width >= 0) || !(o.silhouette_width > 0) || o.depth_tolerance < 0)
    throw InvalidInput("hatch_curvature_lines: stroke_width must be >= 0 (0: calibrated), silhouette_width > 0, "
                       "depth_tolerance >= 0");

  for (std::size_t e = 0; e < o.feature_edges.size(); ++e)
    for (int32_t v : o.feature_edges[e])
      if (v < 0 || std::size_t(v) >= mesh.num_vertices())
        throw InvalidInput("hatch_curvature_lines: feature edge " + std::to_string(e) + " has vertex " +
                           std::to_string(v) + ", the mesh has " + std::to_string(mesh.num_vertices()));
  const Projection proj(o.camera);
  const DepthBuffer depth = render_depth(mesh, proj);
  const double tolerance = o.depth_tolerance > 0 ? o.depth_tolerance : kAutoTolerance * box_diagonal(mesh);
  Drawing drawing;
  drawing.width = o.camera.width;
  drawing.height = o.camera.height;
  StrokeWriter writer(drawing, proj);
  if (o.silhouettes)
    draw_edge_chains(mesh, silhouette_edges(mesh, proj), proj, depth, tolerance, o.silhouette_width,
                     StrokeLayer::Silhouette, writer);
  draw_edge_chains(mesh, o.feature_edges, proj, depth, tolerance, o.silhouette_width, StrokeLayer::Feature, writer);

  const auto point = [&](std::size_t i) { return V3(lines.lines.points[3 * i], lines.lines.points[3 * i + 1], lines.lines.points[3 * i + 2]); };
  const auto normal = [&](std::size_t i) { return V3(lines.normals[3 * i], lines.normals[3 * i + 1], lines.normals[3 * i + 2]); };
  const std::array<double, 2> spacing = family_spacing(mesh, lines);
  // The width relative to the width at darkness 1.
  const auto relative_width = [&](double dark) { return o.min_width + (1 - o.min_width) * dark; };
  // The stroke width in pixels at p.
  const auto width_at = [&](const V3& p, const V3& unit_normal, const V3& tangent, double family_spacing) {
    const double dark = std::clamp(hatch_darkness(arr(p), arr(unit_normal), proj, o), 0.0, 1.0);
    const double full = o.stroke_width > 0
                            ? o.stroke_width
                            : std::min(kMaxCalibratedWidth, screen_spacing(proj, p, tangent, unit_normal, family_spacing));
    return full * relative_width(dark);
  };
  // Emits a point if visible and facing the viewer, else ends the stroke.
  const auto emit = [&](const V3& p, const V3& nrm, const V3& tangent, double family_spacing, StrokeLayer layer) {
    const auto s = proj.project(arr(p));
    const V3 unit = nrm.normalized();
    if (unit.dot(vec(proj.to_viewer(arr(p)))) > 0 && depth.visible(s[0], s[1], s[2], tolerance)) {
      writer.add(s, p, width_at(p, unit, tangent, family_spacing));
    } else {
      writer.end(layer);
    }
  };
  const double hatch_cap = std::clamp((o.cross_threshold - o.highlight) / (1 - o.highlight), 0.0, 1.0);
  for (std::size_t line = 0; line < lines.size(); ++line) {
    const std::size_t first = lines.lines.offsets[line], last = lines.lines.offsets[line + 1];
    const std::size_t seed = lines.seed_points[line];
    const V3 ps = point(seed), ns = normal(seed);
    const double dark = hatch_darkness(arr(ps), arr(ns), proj, o);
    const bool max_family = lines.family[line] == LineFamily::Max;
    if (!max_family && !o.cross_hatching) continue;
    const StrokeLayer layer = max_family ? StrokeLayer::Hatch : StrokeLayer::CrossHatch;
    const double tone = std::clamp((dark - o.highlight) / (1 - o.highlight), 0.0, 1.0);
    const double ink = !max_family ? std::clamp((dark - o.cross_threshold) / (1 - o.cross_threshold), 0.0, 1.0)
                       : o.cross_hatching ? std::min(tone, hatch_cap)
                                          : tone;
    double fraction = std::min(1.0, ink / relative_width(std::clamp(dark, 0.0, 1.0)));
    if (max_family && std::abs(ns.dot(vec(proj.to_viewer(arr(ps))))) < o.silhouette_band) fraction = 1;
    if (!(fraction > 0)) continue;
    const double family_spacing = spacing[std::size_t(lines.family[line])];
    const auto tangent_at = [&](std::size_t i) -> V3 { return point(std::min(i + 1, last - 1)) - point(i > first ? i - 1 : i); };
    // Round caps add a disc of the stroke width w: a stroke of length l inks
    // about w l + (pi/4) w^2, so each end is pulled in by (pi/8) w (in world
    // units at the seed) for the ink to stay at the fraction of the line.
    const double cap = std::numbers::pi / 8 * width_at(ps, ns.normalized(), tangent_at(seed), family_spacing) *
                       proj.pixel_size(proj.project(arr(ps))[2]);
    const double lo = std::min(0.0, fraction * lines.arc[first] + cap);
    const double hi = std::max(0.0, fraction * lines.arc[last - 1] - cap);
    if (hi - lo <= 0) continue;
    // The part of the polyline with arc in [lo, hi], ends interpolated.
    for (std::size_t i = first; i < last; ++i) {
      const double a = lines.arc[i];
      if (i > first && lines.arc[i - 1] < lo && a > lo) {
        const double w = (lo - lines.arc[i - 1]) / (a - lines.arc[i - 1]);
        emit((1 - w) * point(i - 1) + w * point(i), (1 - w) * normal(i - 1) + w * normal(i), point(i) - point(i - 1),
             family_spacing, layer);
      }
      if (a >= lo && a <= hi) emit(point(i), normal(i), tangent_at(i), family_spacing, layer);
      if (i > first && lines.arc[i - 1] < hi && a > hi) {
        const double w = (hi - lines.arc[i - 1]) / (a - lines.arc[i - 1]);
        emit((1 - w) * point(i - 1) + w * point(i), (1 - w) * normal(i - 1) + w * normal(i), point(i) - point(i - 1),
             family_spacing, layer);
      }
    }
    writer.end(layer);
  }
  return drawing;
}

}  // namespace surfvol
