// Focal surfaces of K and H and principal-direction segments: the
// visualisation of thesis Section 3.2.3 (after Hagen et al. 1992), as
// polylines a renderer can draw (the Blender add-on turns them into curve
// objects). See curvature_glyphs.h for what is drawn.
#include "surfvol/curvature_glyphs.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>

#include "common/given_normals.h"
#include "common/parallel.h"
#include "common/vec3.h"
#include "surfvol/errors.h"

namespace surfvol {
using detail::V3;

namespace {

constexpr double kFocalLift = 0.03;        // auto s_K, s_H: 90th percentile lifts by 3% of the diagonal
constexpr double kFocalPercentile = 0.9;
constexpr double kSegmentFraction = 0.4;   // auto s_L: 40% of the mean edge length

V3 vec(const Vec3& a) { return {a[0], a[1], a[2]}; }

void push_point(Polylines& lines, const V3& p) { lines.points.insert(lines.points.end(), {p.x(), p.y(), p.z()}); }

// Ends the polyline being written to `lines`, or drops it if it has fewer than two points.
void close_polyline(Polylines& lines) {
  const std::size_t start = lines.offsets.back();
  if (lines.num_points() - start >= 2)
    lines.offsets.push_back(uint32_t(lines.num_points()));
  else
    lines.points.resize(3 * start);
}

void append(Polylines& to, const Polylines& from) {
  const auto base = uint32_t(to.num_points());
  to.points.insert(to.points.end(), from.points.begin(), from.points.end());
  for (std::size_t i = 1; i < from.offsets.size(); ++i) to.offsets.push_back(base + from.offsets[i]);
}

void append(CurvatureGlyphs& to, const CurvatureGlyphs& from) {
  append(to.gauss_positive, from.gauss_positive);
  append(to.gauss_negative, from.gauss_negative);
  append(to.mean_positive, from.mean_positive);
  append(to.mean_negative, from.mean_negative);
  append(to.dir1, from.dir1);
  append(to.dir2, from.dir2);
}

// The boundary curve of a focal surface x̃ + s |f| n, fed sample by sample
// and split by the sign of f: runs with f >= 0 go to `positive`, the others
// to `negative`. Between samples of opposite sign the run ends at the zero
// crossing (linear in f), where the focal surface meets the mesh, and the
// next run starts there.
class FocalCurve {
 public:
  FocalCurve(Polylines& positive, Polylines& negative, double scale)
      : positive_(positive), negative_(negative), scale_(scale) {}

  void add(const V3& x, const V3& n, double f) {
    const bool sign = f >= 0;
    if (open_ && sign != sign_) {
      const double t = f_ / (f_ - f);
      const V3 crossing = x_ + t * (x - x_);
      push_point(current(), crossing);
      close_polyline(current());
      sign_ = sign;
      push_point(current(), crossing);
    } else if (!open_) {
      sign_ = sign;
      open_ = true;
    }
    push_point(current(), x + scale_ * std::abs(f) * n);
    x_ = x;
    f_ = f;
  }

  // Ends the curve (its end, or an invalid sample).
  void end() {
    if (open_) close_polyline(current());
    open_ = false;
  }

 private:
  Polylines& current() { return sign_ ? positive_ : negative_; }

  Polylines &positive_, &negative_;
  double scale_;
  bool open_ = false, sign_ = true;
  V3 x_ = V3::Zero();
  double f_ = 0;
};

void add_segment(Polylines& lines, const V3& x, const V3& direction, double half_length) {
  push_point(lines, x - half_length * direction);
  push_point(lines, x + half_length * direction);
  lines.offsets.push_back(uint32_t(lines.num_points()));
}

// Runs make(begin, end, piece) over [0, n) in parallel and concatenates the
// pieces in index order, so the output does not depend on the thread count.
template <class Make>
CurvatureGlyphs gather_in_order(std::size_t n, const GlyphOptions& options, const Make& make) {
  std::mutex mutex;
  std::vector<std::pair<std::size_t, CurvatureGlyphs>> pieces;
  detail::parallel_for(
      n, options.threads,
      [&](std::size_t begin, std::size_t end) {
        CurvatureGlyphs piece;
        make(begin, end, piece);
        const std::lock_guard<std::mutex> lock(mutex);
        pieces.emplace_back(begin, std::move(piece));
      },
      options.progress, 0.2, 1.0);
  std::sort(pieces.begin(), pieces.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  CurvatureGlyphs out;
  for (const auto& piece : pieces) append(out, piece.second);
  return out;
}

double percentile_of_abs(std::span<const double> values, std::span<const uint8_t> valid, double q) {
  std::vector<double> a;
  a.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    if ((valid.empty() || valid[i]) && std::isfinite(values[i])) a.push_back(std::abs(values[i]));
  if (a.empty()) return 0;
  const auto k = std::size_t(q * double(a.size() - 1));
  std::nth_element(a.begin(), a.begin() + std::ptrdiff_t(k), a.end());
  return a[k];
}

struct MeshScales {
  double diagonal = 0, mean_edge = 0;
};

MeshScales mesh_scales(MeshView mesh) {
  V3 lo = V3::Constant(INFINITY), hi = V3::Constant(-INFINITY);
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    lo = lo.cwiseMin(detail::vec3_at(mesh.positions, v));
    hi = hi.cwiseMax(detail::vec3_at(mesh.positions, v));
  }
  double sum = 0;
  for (std::size_t c = 0; c < mesh.triangles.size(); ++c) {
    const std::size_t t = c / 3, k = c % 3;
    sum += (detail::vec3_at(mesh.positions, std::size_t(mesh.triangles[3 * t + k])) -
            detail::vec3_at(mesh.positions, std::size_t(mesh.triangles[3 * t + (k + 1) % 3])))
               .norm();
  }
  return {(hi - lo).norm(), sum / double(mesh.triangles.size())};
}

// The scales to use: given ones, or the automatic choice of GlyphOptions.
void choose_scales(MeshView mesh, std::span<const double> gauss, std::span<const double> mean,
                   std::span<const uint8_t> valid, const GlyphOptions& o, CurvatureGlyphs& g) {
  const MeshScales s = mesh_scales(mesh);
  auto focal = [&](double given, std::span<const double> values) {
    if (given > 0) return given;
    const double typical = percentile_of_abs(values, valid, kFocalPercentile);
    return typical > 0 ? kFocalLift * s.diagonal / typical : 0.0;  // all zero: the focal surface is the mesh
  };
  g.scale_gauss = focal(o.scale_gauss, gauss);
  g.scale_mean = focal(o.scale_mean, mean);
  g.scale_directions = o.scale_directions > 0 ? o.scale_directions : kSegmentFraction * s.mean_edge;
}

void check_options(const GlyphOptions& o) {
  if (o.subdivisions < 1 || o.subdivisions > 64)
    throw InvalidInput("subdivisions must be between 1 and 64, got " + std::to_string(o.subdivisions));
  if (o.direction_subdivisions < 1 || o.direction_subdivisions > 64)
    throw InvalidInput("direction_subdivisions must be between 1 and 64, got " +
                       std::to_string(o.direction_subdivisions));
  for (double s : {o.scale_gauss, o.scale_mean, o.scale_directions})
    if (!(s >= 0) || !std::isfinite(s)) throw InvalidInput("glyph scales must be finite and >= 0 (0: automatic)");
  if (o.threads < 0) throw InvalidInput("threads must be >= 0 (0: all cores)");
}

}  // namespace

CurvatureGlyphs triangle_curvature_glyphs(MeshView mesh, std::span<const double> normals_in,
                                          const GlyphOptions& options) {
  validate_mesh(mesh);
  check_options(options);
  std::vector<double> estimated;
  normals_in = detail::given_or_estimated_normals(mesh, normals_in, options.normal_weighting, options.threads,
                                                  estimated);
  // Automatic scales from the per-vertex averages of the same tensors.
  CurvatureOptions co;
  co.min_alignment = options.min_alignment;
  co.threads = options.threads;
  const CurvatureResult at_vertices = vertex_curvature(mesh, normals_in, co);
  CurvatureGlyphs scales;
  choose_scales(mesh, at_vertices.gauss, at_vertices.mean, at_vertices.valid, options, scales);
  if (options.progress && !options.progress(0.2)) throw Cancelled();

  const int m = options.subdivisions;
  CurvatureGlyphs out = gather_in_order(mesh.num_triangles(), options, [&](std::size_t begin, std::size_t end,
                                                                            CurvatureGlyphs& g) {
    FocalCurve gauss(g.gauss_positive, g.gauss_negative, scales.scale_gauss);
    FocalCurve mean(g.mean_positive, g.mean_negative, scales.scale_mean);
    for (std::size_t t = begin; t < end; ++t) {
      std::array<Vec3, 3> x, n;
      for (std::size_t k = 0; k < 3; ++k) {
        const auto v = std::size_t(mesh.triangles[3 * t + k]);
        x[k] = {mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]};
        n[k] = {normals_in[3 * v], normals_in[3 * v + 1], normals_in[3 * v + 2]};
      }
      auto at = [&](const Vec3& lambda, auto&& use) {
        const TriangleCurvature c = triangle_curvature(x, n, lambda, options.min_alignment);
        const V3 p = lambda[0] * vec(x[0]) + lambda[1] * vec(x[1]) + lambda[2] * vec(x[2]);
        use(c, p);
      };
      if (options.gauss || options.mean) {
        // Around the triangle: 3m samples and the first one again to close it.
        for (int i = 0; i <= 3 * m; ++i) {
          const int edge = (i / m) % 3, step = i % m;
          Vec3 lambda{0, 0, 0};
          lambda[std::size_t(edge)] = 1 - double(step) / m;
          lambda[std::size_t((edge + 1) % 3)] = double(step) / m;
          at(lambda, [&](const TriangleCurvature& c, const V3& p) {
            if (!c.valid) {
              gauss.end();
              mean.end();
              return;
            }
            if (options.gauss) gauss.add(p, vec(c.normal), c.gauss);
            if (options.mean) mean.add(p, vec(c.normal), c.mean);
          });
        }
        gauss.end();
        mean.end();
      }
      if (options.directions) {
        auto draw = [&](const Vec3& lambda) {
          at(lambda, [&](const TriangleCurvature& c, const V3& p) {
            if (!c.valid) return;
            add_segment(g.dir1, p, vec(c.dir1), scales.scale_directions);
            add_segment(g.dir2, p, vec(c.dir2), scales.scale_directions);
          });
        };
        const int d = options.direction_subdivisions;
        if (d < 3) draw({1.0 / 3, 1.0 / 3, 1.0 / 3});
        for (int i = 1; i < d; ++i)
          for (int j = 1; i + j < d; ++j) draw({double(d - i - j) / d, double(i) / d, double(j) / d});
      }
    }
  });
  out.scale_gauss = scales.scale_gauss;
  out.scale_mean = scales.scale_mean;
  out.scale_directions = scales.scale_directions;
  return out;
}

CurvatureGlyphs vertex_curvature_glyphs(MeshView mesh, const CurvatureResult& c, const GlyphOptions& options) {
  validate_mesh(mesh);
  check_options(options);
  const std::size_t n = mesh.num_vertices();
  for (auto [values, width, name] : {std::tuple{&c.gauss, 1u, "gauss"}, std::tuple{&c.mean, 1u, "mean"},
                                     std::tuple{&c.normals, 3u, "normals"}, std::tuple{&c.dir1, 3u, "dir1"},
                                     std::tuple{&c.dir2, 3u, "dir2"}})
    if (values->size() != width * n)
      throw InvalidInput(std::string("per-vertex curvature: ") + name + " has " + std::to_string(values->size()) +
                         " values, expected " + std::to_string(width * n));
  if (c.valid.size() != n) throw InvalidInput("per-vertex curvature: valid must have one flag per vertex");
  CurvatureGlyphs scales;
  choose_scales(mesh, c.gauss, c.mean, c.valid, options, scales);
  if (options.progress && !options.progress(0.1)) throw Cancelled();

  // Every mesh edge once.
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      const int32_t a = mesh.triangles[3 * t + k], b = mesh.triangles[3 * t + (k + 1) % 3];
      if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  if (options.progress && !options.progress(0.2)) throw Cancelled();

  const int m = options.subdivisions;
  auto usable = [&](std::size_t v) {
    return c.valid[v] && std::isfinite(c.gauss[v]) && std::isfinite(c.mean[v]) &&
           detail::vec3_at(c.normals, v).allFinite() && detail::vec3_at(c.dir1, v).allFinite() &&
           detail::vec3_at(c.dir2, v).allFinite();
  };
  // Edges first, then the vertices' directions: one range [0, edges + n).
  CurvatureGlyphs out = gather_in_order(edges.size() + n, options, [&](std::size_t begin, std::size_t end,
                                                                        CurvatureGlyphs& g) {
    FocalCurve gauss(g.gauss_positive, g.gauss_negative, scales.scale_gauss);
    FocalCurve mean(g.mean_positive, g.mean_negative, scales.scale_mean);
    for (std::size_t i = begin; i < end; ++i) {
      if (i >= edges.size()) {
        const std::size_t v = i - edges.size();
        if (!options.directions || !usable(v)) continue;
        add_segment(g.dir1, detail::vec3_at(mesh.positions, v), detail::vec3_at(c.dir1, v), scales.scale_directions);
        add_segment(g.dir2, detail::vec3_at(mesh.positions, v), detail::vec3_at(c.dir2, v), scales.scale_directions);
        continue;
      }
      const auto a = std::size_t(edges[i].first), b = std::size_t(edges[i].second);
      if (!usable(a) || !usable(b)) continue;
      const V3 xa = detail::vec3_at(mesh.positions, a), xb = detail::vec3_at(mesh.positions, b);
      const V3 na = detail::vec3_at(c.normals, a), nb = detail::vec3_at(c.normals, b);
      for (int j = 0; j <= m; ++j) {
        const double mu = double(j) / m;
        const V3 normal = (1 - mu) * na + mu * nb;
        if (!(normal.norm() > 0)) {
          gauss.end();
          mean.end();
          continue;
        }
        const V3 p = (1 - mu) * xa + mu * xb;
        if (options.gauss) gauss.add(p, normal.normalized(), (1 - mu) * c.gauss[a] + mu * c.gauss[b]);
        if (options.mean) mean.add(p, normal.normalized(), (1 - mu) * c.mean[a] + mu * c.mean[b]);
      }
      gauss.end();
      mean.end();
    }
  });
  out.scale_gauss = scales.scale_gauss;
  out.scale_mean = scales.scale_mean;
  out.scale_directions = scales.scale_directions;
  return out;
}

}  // namespace surfvol
