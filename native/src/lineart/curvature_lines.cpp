// Lines of curvature as streamlines of the piecewise linear principal
// direction fields, from randomly scattered seeds (thesis Section 3.5.1,
// Rössl, Kobbelt, Seidel 2000). See curvature_lines.h for the stopping rules.
//
// A point on the mesh is a triangle and barycentric coordinates. Moving along
// a direction d in the triangle's plane changes the coordinates linearly
// (dλ_i/ds = ∇λ_i · d), so the exit edge and the exit point are exact; there
// the point continues in the neighbouring triangle with the same coordinates
// on the shared edge. Separation tests use a uniform hash grid of the points
// of accepted lines (cell size = separation).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>

#include "common/random.h"
#include "common/vec3.h"
#include "lineart/triangle_neighbours.h"
#include "surfvol/curvature_lines.h"
#include "surfvol/errors.h"

namespace surfvol {
using detail::V3;

namespace {

constexpr double kAutoSeparation = 0.02, kAutoMaxLength = 0.1;
constexpr double kMinCoherence = 0.5;  // |Σ λ_i s_i d_i| below this: directions cancel (singularity)
constexpr double kTestFraction = 0.5;  // stop at separation/2 of another line
constexpr double kSelfGap = 2.0;       // own points further than 2 separations along the line count
constexpr int kMaxIdleSteps = 8;       // edge crossings without progress (at a vertex) before giving up

struct Geometry {
  MeshView mesh;
  std::vector<V3> x;                 // positions
  std::vector<std::array<V3, 3>> grad;  // per triangle ∇λ_i
  std::vector<V3> face_normal;
  std::vector<double> area;
  std::vector<int32_t> across;       // 3 per triangle: neighbour across the edge opposite corner i, -1 if none
  std::vector<uint8_t> usable;       // per triangle: non-degenerate with valid curvature at all corners
  double diagonal = 0, mean_edge = 0;
};

Geometry build_geometry(MeshView mesh, const CurvatureResult& c) {
  Geometry g;
  g.mesh = mesh;
  const std::size_t n = mesh.num_vertices(), m = mesh.num_triangles();
  g.x.resize(n);
  V3 lo = V3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t v = 0; v < n; ++v) {
    g.x[v] = detail::vec3_at(mesh.positions, v);
    lo = lo.cwiseMin(g.x[v]);
    hi = hi.cwiseMax(g.x[v]);
  }
  g.diagonal = (hi - lo).norm();
  g.grad.resize(m);
  g.face_normal.resize(m);
  g.area.resize(m);
  g.usable.assign(m, 0);
  double edge_sum = 0;
  for (std::size_t t = 0; t < m; ++t) {
    const int32_t* tri = &mesh.triangles[3 * t];
    const V3 &a = g.x[std::size_t(tri[0])], &b = g.x[std::size_t(tri[1])], &cc = g.x[std::size_t(tri[2])];
    const V3 cross = (b - a).cross(cc - a);
    const double twice = cross.norm();
    edge_sum += (b - a).norm() + (cc - b).norm() + (a - cc).norm();
    g.area[t] = 0.5 * twice;
    if (!(twice > 1e-300)) continue;
    const V3 nrm = cross / twice;
    g.face_normal[t] = nrm;
    const std::array<const V3*, 3> p{&a, &b, &cc};
    for (int i = 0; i < 3; ++i) g.grad[t][std::size_t(i)] = nrm.cross(*p[std::size_t(i + 2) % 3] - *p[std::size_t(i + 1) % 3]) / twice;
    bool ok = true;
    for (int i = 0; i < 3; ++i) ok = ok && c.valid[std::size_t(tri[i])];
    g.usable[t] = ok;
  }
  g.mean_edge = edge_sum / double(3 * m);
  g.across = detail::triangle_neighbours(mesh);
  return g;
}

// Points of accepted lines, bucketed by cell.
class PointGrid {
 public:
  explicit PointGrid(double cell) : inv_(1 / cell) {}
  void insert(const V3& p, uint32_t line) { cells_[key(cell_of(p))].push_back({p, line}); }
  // Whether a point of a line other than `self` lies within r (r <= cell).
  bool near(const V3& p, double r, uint32_t self) const {
    const auto c = cell_of(p);
    for (int64_t dz = -1; dz <= 1; ++dz)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (const auto& e : it->second)
            if (e.line != self && (e.p - p).squaredNorm() < r * r) return true;
        }
    return false;
  }

 private:
  struct Entry {
    V3 p;
    uint32_t line;
  };
  std::array<int64_t, 3> cell_of(const V3& p) const {
    return {int64_t(std::floor(p.x() * inv_)), int64_t(std::floor(p.y() * inv_)), int64_t(std::floor(p.z() * inv_))};
  }
  static uint64_t key(const std::array<int64_t, 3>& c) {
    return uint64_t(c[0]) * 73856093ULL ^ uint64_t(c[1]) * 19349663ULL ^ uint64_t(c[2]) * 83492791ULL;
  }
  double inv_;
  std::unordered_map<uint64_t, std::vector<Entry>> cells_;
};

struct TracePoint {
  V3 p, normal;
  int32_t triangle;
  double arc;
};

class Tracer {
 public:
  Tracer(const Geometry& g, const CurvatureResult& c, const CurvatureLineOptions& o, double sep, double step,
         double half_length)
      : g_(g), c_(c), sep_(sep), step_(step), half_(half_length), umbilic_(o.umbilic / std::max(g.diagonal, 1e-300)) {}

  // Interpolated field of `family` at barycentric λ in t, signs aligned to ref.
  // Returns false in umbilic regions or where the directions cancel.
  bool field(int32_t t, const V3& lambda, const V3& ref, LineFamily family, V3& out) const {
    const std::span<const double> dirs = family == LineFamily::Max ? std::span<const double>(c_.dir1)
                                                                    : std::span<const double>(c_.dir2);
    V3 sum = V3::Zero();
    double anisotropy = 0;
    for (int i = 0; i < 3; ++i) {
      const auto v = std::size_t(g_.mesh.triangles[3 * std::size_t(t) + std::size_t(i)]);
      const V3 d = detail::vec3_at(dirs, v);
      sum += lambda[i] * (d.dot(ref) < 0 ? -d : d);
      anisotropy += lambda[i] * std::abs(c_.k1[v] - c_.k2[v]);
    }
    if (anisotropy < umbilic_) return false;
    const V3& nrm = g_.face_normal[std::size_t(t)];
    sum -= sum.dot(nrm) * nrm;
    if (sum.norm() < kMinCoherence) return false;
    out = sum.normalized();
    return true;
  }

  V3 position(int32_t t, const V3& lambda) const {
    const int32_t* tri = &g_.mesh.triangles[3 * std::size_t(t)];
    return lambda[0] * g_.x[std::size_t(tri[0])] + lambda[1] * g_.x[std::size_t(tri[1])] +
           lambda[2] * g_.x[std::size_t(tri[2])];
  }

  V3 normal(int32_t t, const V3& lambda) const {
    V3 s = V3::Zero();
    for (int i = 0; i < 3; ++i)
      s += lambda[i] * detail::vec3_at(c_.normals, std::size_t(g_.mesh.triangles[3 * std::size_t(t) + std::size_t(i)]));
    const double len = s.norm();
    return len > 0 ? V3(s / len) : g_.face_normal[std::size_t(t)];
  }

  // Traces one side from (t, λ) starting along dir; appends points (not the start).
  void trace_side(int32_t t, V3 lambda, V3 dir, LineFamily family, double sign, const PointGrid& grid, uint32_t self,
                  const std::vector<TracePoint>& own, std::vector<TracePoint>& out) const {
    double length = 0;
    int idle = 0;
    while (length < half_) {
      if (!g_.usable[std::size_t(t)]) return;
      V3 d1, d2;
      if (!field(t, lambda, dir, family, d1)) return;
      // Midpoint rule; the field is the triangle's linear one, extended.
      const V3 mid = lambda + 0.5 * step_ * V3(g_.grad[std::size_t(t)][0].dot(d1), g_.grad[std::size_t(t)][1].dot(d1),
                                               g_.grad[std::size_t(t)][2].dot(d1));
      const V3 d = field(t, mid, d1, family, d2) ? d2 : d1;
      const V3 rate(g_.grad[std::size_t(t)][0].dot(d), g_.grad[std::size_t(t)][1].dot(d), g_.grad[std::size_t(t)][2].dot(d));
      double s = std::min(step_, half_ - length);
      int exit_corner = -1;
      for (int i = 0; i < 3; ++i)
        if (rate[i] < 0) {
          const double si = std::max(0.0, lambda[i]) / -rate[i];
          if (si < s) s = si, exit_corner = i;
        }
      lambda += s * rate;
      if (exit_corner >= 0) lambda[exit_corner] = 0;
      for (int i = 0; i < 3; ++i) lambda[i] = std::max(0.0, lambda[i]);
      lambda /= lambda.sum();
      length += s;
      dir = d;
      if (s > 1e-12 * step_) {
        idle = 0;
        const V3 p = position(t, lambda);
        out.push_back({p, normal(t, lambda), t, sign * length});
        if (grid.near(p, kTestFraction * sep_, self)) return;
        for (const std::vector<TracePoint>* list : {&own, static_cast<const std::vector<TracePoint>*>(&out)})
          for (const TracePoint& q : *list)
            if (std::abs(q.arc - sign * length) > kSelfGap * sep_ && (q.p - p).squaredNorm() < sqr(kTestFraction * sep_))
              return;
      } else if (++idle > kMaxIdleSteps) {
        return;
      }
      if (exit_corner < 0) continue;
      // Cross the edge opposite exit_corner into the neighbour.
      const int32_t next = g_.across[3 * std::size_t(t) + std::size_t(exit_corner)];
      if (next < 0) return;  // boundary or non-manifold edge
      const int32_t* tri = &g_.mesh.triangles[3 * std::size_t(t)];
      const int32_t* ntri = &g_.mesh.triangles[3 * std::size_t(next)];
      V3 nl = V3::Zero();
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
          if (ntri[k] == tri[i] && i != exit_corner) nl[k] = lambda[i];
      lambda = nl / nl.sum();
      t = next;
      const V3& nn = g_.face_normal[std::size_t(t)];
      const V3 projected = dir - dir.dot(nn) * nn;
      if (projected.norm() == 0) return;
      dir = projected.normalized();
    }
  }

 private:
  static double sqr(double x) { return x * x; }
  const Geometry& g_;
  const CurvatureResult& c_;
  double sep_, step_, half_, umbilic_;
};

}  // namespace

CurvatureLines curvature_lines(MeshView mesh, const CurvatureResult& curvature, const CurvatureLineOptions& options) {
  validate_mesh(mesh);
  const std::size_t n = mesh.num_vertices();
  if (curvature.dir1.size() != 3 * n || curvature.dir2.size() != 3 * n || curvature.k1.size() != n ||
      curvature.k2.size() != n || curvature.normals.size() != 3 * n || curvature.valid.size() != n)
    throw InvalidInput("curvature_lines: the curvature has " + std::to_string(curvature.k1.size()) +
                       " vertices (with dir1, dir2, k2, normals, valid of matching size), the mesh " +
                       std::to_string(n));
  for (double x : {options.separation, options.max_length, options.step, options.min_length, options.umbilic})
    if (!(x >= 0) || !std::isfinite(x))
      throw InvalidInput("curvature_lines: separation, max_length, step, min_length and umbilic must be finite and >= 0");
  if (options.num_seeds < 0) throw InvalidInput("curvature_lines: num_seeds must be >= 0");

  const Geometry g = build_geometry(mesh, curvature);
  CurvatureLines result;
  result.separation = options.separation > 0 ? options.separation : kAutoSeparation * g.diagonal;
  result.max_length = options.max_length > 0 ? options.max_length : kAutoMaxLength * g.diagonal;
  result.step = options.step > 0 ? options.step : std::min(0.5 * g.mean_edge, 0.5 * result.separation);
  result.min_length = options.min_length > 0 ? options.min_length : result.separation;
  if (!(result.separation > 0) || !(result.step > 0))
    throw InvalidInput("curvature_lines: the mesh has no extent (all vertices coincide)");

  double total_area = 0;
  std::vector<double> cumulative(mesh.num_triangles());
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    total_area += g.usable[t] ? g.area[t] : 0;
    cumulative[t] = total_area;
  }
  if (!(total_area > 0)) return result;
  const std::size_t seeds =
      options.num_seeds > 0
          ? std::size_t(options.num_seeds)
          : std::size_t(std::min(2e7, std::ceil(2 * total_area / (result.separation * result.separation))));

  std::array<PointGrid, 2> grids{PointGrid(result.separation), PointGrid(result.separation)};
  const Tracer tracer(g, curvature, options, result.separation, result.step, 0.5 * result.max_length);
  detail::SplitMix64 random(options.seed);
  std::vector<TracePoint> forward, backward;
  const std::size_t report_every = std::max<std::size_t>(1, seeds / 100);
  for (std::size_t s = 0; s < seeds; ++s) {
    if (options.progress && s % report_every == 0 && !options.progress(double(s) / double(seeds))) throw Cancelled();
    // Area-uniform seed: a triangle by area, then a uniform point in it.
    const double pick = random.uniform() * total_area;
    const auto t = int32_t(std::min<std::size_t>(
        std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()),
        mesh.num_triangles() - 1));
    double r1 = random.uniform(), r2 = random.uniform();
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const V3 lambda(1 - r1 - r2, r1, r2);
    if (!g.usable[std::size_t(t)]) continue;
    for (LineFamily family : {LineFamily::Max, LineFamily::Min}) {
      if ((family == LineFamily::Max && !options.max_family) || (family == LineFamily::Min && !options.min_family))
        continue;
      ++result.seeds_tried;
      const PointGrid& grid = grids[std::size_t(family)];
      const V3 p = tracer.position(t, lambda);
      const auto self = uint32_t(result.size());
      V3 d;
      // Any reference works for the seed: the first vertex's direction.
      const V3 ref = detail::vec3_at(family == LineFamily::Max ? std::span<const double>(curvature.dir1)
                                                               : std::span<const double>(curvature.dir2),
                                     std::size_t(mesh.triangles[3 * std::size_t(t)]));
      if (grid.near(p, result.separation, self) || !tracer.field(t, lambda, ref, family, d)) {
        ++result.seeds_rejected;
        continue;
      }
      forward.clear();
      backward.clear();
      tracer.trace_side(t, lambda, d, family, 1, grid, self, {}, forward);
      tracer.trace_side(t, lambda, -d, family, -1, grid, self, forward, backward);
      const double length = (forward.empty() ? 0 : forward.back().arc) - (backward.empty() ? 0 : backward.back().arc);
      if (length < result.min_length) {
        ++result.seeds_rejected;
        continue;
      }
      auto push = [&](const TracePoint& q) {
        result.lines.points.insert(result.lines.points.end(), {q.p.x(), q.p.y(), q.p.z()});
        result.normals.insert(result.normals.end(), {q.normal.x(), q.normal.y(), q.normal.z()});
        result.point_triangles.push_back(q.triangle);
        result.arc.push_back(q.arc);
        grids[std::size_t(family)].insert(q.p, self);
      };
      for (auto it = backward.rbegin(); it != backward.rend(); ++it) push(*it);
      result.seed_points.push_back(uint32_t(result.lines.num_points()));
      push({p, tracer.normal(t, lambda), t, 0});
      for (const TracePoint& q : forward) push(q);
      result.lines.offsets.push_back(uint32_t(result.lines.num_points()));
      result.family.push_back(family);
    }
  }
  if (options.progress && !options.progress(1.0)) throw Cancelled();
  return result;
}

}  // namespace surfvol
