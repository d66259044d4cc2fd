// Test surfaces and triangulations of the curvature evaluation, thesis
// Section 3.3 ("Triangulations of Test Surfaces"): smooth surfaces with
// exact curvature tensors everywhere, triangulated on a grid with a random
// diagonal per cell (valences 4 to 8) and as perturbed grid points under a 2D
// Delaunay triangulation (mostly valence 6), plus the protocol's noise along
// the normal.
//
// The thesis' second surface (Goldfeather & Interrante's) is not stated, so
// two height fields stand in for it (docs/curvature-evaluation.md): an
// ellipsoid patch (elliptic, without umbilics: those of an ellipsoid lie in
// the plane of its largest and smallest axes, here the patch's rim plane
// z = 0) and a cubic with elliptic, hyperbolic and parabolic points. The
// torus already has all three kinds.
#include <algorithm>
#include <cmath>
#include <string>

#include "common/curvature_frame.h"
#include "common/random.h"
#include "common/vertex_rings.h"
#include "curvature/delaunay_2.h"
#include "surfvol/curvature_evaluation.h"
#include "surfvol/errors.h"

namespace surfvol {
using detail::V3;

namespace {

constexpr double kTorusR = 1.0, kTorusr = 0.4;
constexpr double kEllipsoidA = 1.0, kEllipsoidB = 0.5, kEllipsoidC = 0.75, kEllipsoidExtent = 0.6;
constexpr double kSphereExtent = 0.6;

Vec3 to_array(const V3& v) { return {v.x(), v.y(), v.z()}; }

struct Domain {
  double u0, u1, v0, v1;
  bool periodic;
  double aspect;  // length along u : length along v on the surface, for square cells
};

Domain domain_of(TestSurface s) {
  switch (s) {
    case TestSurface::Torus: return {0, 2 * M_PI, 0, 2 * M_PI, true, kTorusR / kTorusr};
    case TestSurface::Ellipsoid:
      return {-kEllipsoidExtent * kEllipsoidA, kEllipsoidExtent * kEllipsoidA, -kEllipsoidExtent * kEllipsoidB,
              kEllipsoidExtent * kEllipsoidB, false, kEllipsoidA / kEllipsoidB};
    case TestSurface::Cubic: return {-1, 1, -1, 1, false, 1};
    case TestSurface::Sphere: return {-kSphereExtent, kSphereExtent, -kSphereExtent, kSphereExtent, false, 1};
  }
  throw InvalidInput("unknown test surface");
}

// z = f(x, y) with its first and second partial derivatives.
struct HeightField {
  double f, fx, fy, fxx, fxy, fyy;
};

// z = c sqrt(1 - x^2/a^2 - y^2/b^2); the sphere is a = b = c = 1.
HeightField ellipsoid_height(double a, double b, double c, double x, double y) {
  const double s = std::sqrt(1 - x * x / (a * a) - y * y / (b * b));
  const double a2 = a * a, b2 = b * b, s3 = s * s * s;
  return {c * s,
          -c * x / (a2 * s),
          -c * y / (b2 * s),
          -c * (1 / (a2 * s) + x * x / (a2 * a2 * s3)),
          -c * x * y / (a2 * b2 * s3),
          -c * (1 / (b2 * s) + y * y / (b2 * b2 * s3))};
}

HeightField cubic_height(double x, double y) {
  return {0.5 * x * x + 0.25 * y * y + 0.5 * x * y * y, x + 0.5 * y * y, 0.5 * y + x * y, 1, y, 0.5 + x};
}

SurfacePoint height_field_point(double x, double y, const HeightField& h) {
  V3 normal;
  const detail::Principal p =
      detail::graph_principal(V3::UnitX(), V3::UnitY(), V3::UnitZ(), h.fx, h.fy, h.fxx, h.fxy, h.fyy, normal);
  SurfacePoint s;
  s.position = {x, y, h.f};
  s.normal = to_array(normal);
  s.k1 = p.k1;
  s.k2 = p.k2;
  s.dir1 = to_array(p.d1);
  s.dir2 = to_array(p.d2);
  return s;
}

SurfacePoint torus_point(double u, double v) {
  const double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
  const double rho = kTorusR + kTorusr * cv;
  const V3 normal(cv * cu, cv * su, sv);
  const V3 along_v(-sv * cu, -sv * su, cv), along_u(-su, cu, 0);  // unit tangents of the parameter lines
  // The parameter lines are lines of curvature: D_v n = x_v / r, D_u n = cos v x_u / rho.
  const double k_meridian = 1 / kTorusr, k_parallel = cv / rho;
  const bool meridian_first = k_meridian >= k_parallel;
  const V3 d1 = meridian_first ? along_v : along_u;
  SurfacePoint s;
  s.position = {rho * cu, rho * su, kTorusr * sv};
  s.normal = to_array(normal);
  s.k1 = std::max(k_meridian, k_parallel);
  s.k2 = std::min(k_meridian, k_parallel);
  s.dir1 = to_array(d1);
  s.dir2 = to_array(normal.cross(d1));
  return s;
}

struct Grid {
  int nu, nv;  // cells
  bool periodic;
  int columns() const { return periodic ? nu : nu + 1; }
  int rows() const { return periodic ? nv : nv + 1; }
  int32_t index(int i, int j) const {
    if (periodic) i %= nu, j %= nv;
    return int32_t(j * columns() + i);
  }
};

Grid grid_for(const Domain& d, std::size_t target_triangles) {
  const double cells = double(target_triangles) / 2;
  const int nu = std::max(3, int(std::lround(std::sqrt(cells * d.aspect))));
  const int nv = std::max(3, int(std::lround(cells / nu)));
  return {nu, nv, d.periodic};
}

std::vector<int32_t> random_diagonal_triangles(const Grid& g, detail::SplitMix64& random) {
  std::vector<int32_t> t;
  t.reserve(6 * std::size_t(g.nu) * std::size_t(g.nv));
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const int32_t a = g.index(i, j), b = g.index(i + 1, j), c = g.index(i, j + 1), d = g.index(i + 1, j + 1);
      // Counter-clockwise in (u, v), which is outward for every test surface.
      if (random.next() & 1)
        t.insert(t.end(), {a, b, d, a, d, c});
      else
        t.insert(t.end(), {a, b, c, b, d, c});
    }
  return t;
}

// Grid coordinates (cell units) of every vertex, perturbed for Delaunay.
std::vector<double> grid_coordinates(const Grid& g, double perturbation, detail::SplitMix64& random) {
  std::vector<double> xy;
  xy.reserve(2 * std::size_t(g.columns()) * std::size_t(g.rows()));
  auto jitter = [&] { return perturbation * (2 * random.uniform() - 1); };
  for (int j = 0; j < g.rows(); ++j)
    for (int i = 0; i < g.columns(); ++i) {
      double x = i, y = j;
      if (g.periodic) {
        x = std::fmod(x + jitter() + g.nu, double(g.nu));
        y = std::fmod(y + jitter() + g.nv, double(g.nv));
      } else {
        // Boundary points move along the boundary only, corners not at all,
        // so the domain stays the rectangle.
        const bool on_u_side = i == 0 || i == g.nu, on_v_side = j == 0 || j == g.nv;
        const double du = jitter(), dv = jitter();
        if (!on_u_side) x += du;
        if (!on_v_side) y += dv;
      }
      xy.insert(xy.end(), {x, y});
    }
  return xy;
}

// 1 for vertices at edge distance >= 2 from the boundary (all on a closed mesh).
std::vector<uint8_t> interior_mask(MeshView mesh) {
  const std::size_t n = mesh.num_vertices();
  // Boundary edges are those used by one triangle: count undirected edges.
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = mesh.triangles[3 * t + std::size_t(k)], b = mesh.triangles[3 * t + std::size_t(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::vector<uint8_t> near_boundary(n, 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) near_boundary[std::size_t(edges[i].first)] = near_boundary[std::size_t(edges[i].second)] = 1;
    i = j;
  }
  const detail::VertexNeighbours adjacency(mesh);
  std::vector<uint8_t> mask(n, 1);
  for (std::size_t v = 0; v < n; ++v) {
    if (!near_boundary[v]) continue;
    mask[v] = 0;
    for (const uint32_t* w = adjacency.begin(v); w != adjacency.end(v); ++w) mask[*w] = 0;
  }
  return mask;
}

}  // namespace

std::string to_string(TestSurface surface) {
  switch (surface) {
    case TestSurface::Torus: return "torus";
    case TestSurface::Ellipsoid: return "ellipsoid";
    case TestSurface::Cubic: return "cubic";
    case TestSurface::Sphere: return "sphere";
  }
  return "?";
}

std::string to_string(TestTriangulation triangulation) {
  return triangulation == TestTriangulation::RandomDiagonals ? "grid" : "delaunay";
}

TestSurface parse_test_surface(const std::string& name) {
  for (auto s : {TestSurface::Torus, TestSurface::Ellipsoid, TestSurface::Cubic, TestSurface::Sphere})
    if (name == to_string(s)) return s;
  throw InvalidInput("test surface must be torus, ellipsoid, cubic or sphere, got '" + name + "'");
}

TestTriangulation parse_test_triangulation(const std::string& name) {
  for (auto t : {TestTriangulation::RandomDiagonals, TestTriangulation::PerturbedDelaunay})
    if (name == to_string(t)) return t;
  throw InvalidInput("test triangulation must be grid or delaunay, got '" + name + "'");
}

SurfacePoint test_surface_point(TestSurface surface, double u, double v) {
  switch (surface) {
    case TestSurface::Torus: return torus_point(u, v);
    case TestSurface::Ellipsoid:
      return height_field_point(u, v, ellipsoid_height(kEllipsoidA, kEllipsoidB, kEllipsoidC, u, v));
    case TestSurface::Cubic: return height_field_point(u, v, cubic_height(u, v));
    case TestSurface::Sphere: return height_field_point(u, v, ellipsoid_height(1, 1, 1, u, v));
  }
  throw InvalidInput("unknown test surface");
}

TestMesh make_test_mesh(const TestMeshOptions& options) {
  const std::size_t target =
      options.triangles ? options.triangles : (options.surface == TestSurface::Torus ? 20000 : 10000);
  if (target < 50) throw InvalidInput("a test mesh needs at least 50 triangles, got " + std::to_string(target));
  if (!(options.perturbation >= 0 && options.perturbation < 0.5))
    throw InvalidInput("perturbation must be in [0, 0.5), got " + std::to_string(options.perturbation));
  const Domain domain = domain_of(options.surface);
  const Grid grid = grid_for(domain, target);
  detail::SplitMix64 random(options.seed);

  TestMesh m;
  std::vector<double> cell_xy;
  if (options.triangulation == TestTriangulation::RandomDiagonals) {
    cell_xy = grid_coordinates(grid, 0.0, random);
    m.mesh.triangles = random_diagonal_triangles(grid, random);
  } else {
    cell_xy = grid_coordinates(grid, options.perturbation, random);
    m.mesh.triangles = grid.periodic ? detail::periodic_delaunay_triangles(cell_xy, grid.nu, grid.nv, 3.0)
                                     : detail::delaunay_triangles(cell_xy);
  }
  const std::size_t n = cell_xy.size() / 2;
  m.parameters.resize(2 * n);
  m.mesh.positions.resize(3 * n);
  detail::init_result(m.exact, n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = domain.u0 + (domain.u1 - domain.u0) * cell_xy[2 * i] / grid.nu;
    const double v = domain.v0 + (domain.v1 - domain.v0) * cell_xy[2 * i + 1] / grid.nv;
    m.parameters[2 * i] = u;
    m.parameters[2 * i + 1] = v;
    const SurfacePoint p = test_surface_point(options.surface, u, v);
    for (int k = 0; k < 3; ++k) m.mesh.positions[3 * i + std::size_t(k)] = p.position[std::size_t(k)];
    detail::Principal principal;
    principal.k1 = p.k1;
    principal.k2 = p.k2;
    principal.d1 = V3(p.dir1[0], p.dir1[1], p.dir1[2]);
    principal.d2 = V3(p.dir2[0], p.dir2[1], p.dir2[2]);
    detail::store_principal(m.exact, i, principal, V3(p.normal[0], p.normal[1], p.normal[2]));
  }
  m.evaluated = interior_mask(m.mesh.view());
  V3 lo = V3::Constant(INFINITY), hi = V3::Constant(-INFINITY);
  for (std::size_t i = 0; i < n; ++i) {
    lo = lo.cwiseMin(detail::vec3_at(m.mesh.positions, i));
    hi = hi.cwiseMax(detail::vec3_at(m.mesh.positions, i));
  }
  m.bbox_diagonal = (hi - lo).norm();
  return m;
}

void add_normal_noise(TestMesh& m, double max_length, uint64_t seed) {
  if (!(max_length >= 0) || !std::isfinite(max_length))
    throw InvalidInput("noise length must be finite and >= 0, got " + std::to_string(max_length));
  detail::SplitMix64 random(seed);
  for (std::size_t i = 0; i < m.mesh.view().num_vertices(); ++i) {
    const double length = max_length * random.uniform();
    for (std::size_t k = 0; k < 3; ++k) m.mesh.positions[3 * i + k] += length * m.exact.normals[3 * i + k];
  }
}

}  // namespace surfvol
