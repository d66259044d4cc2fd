// Iso-surfaces of the super spline by marching tetrahedra on Δ with exact
// edge roots: exactness on quadrics (Theorem 8.3 makes the spline of a
// quadric a quadric), watertight and manifold output, caps at the domain
// boundary, orientation, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "surfvol/errors.h"
#include "surfvol/isosurface.h"

#include "sampled_volume.h"

using namespace surfvol;

namespace {

using test::Fn;
using test::sample;

Vec3 vertex(const IsosurfaceMesh& m, int32_t v) {
  return {m.positions[3 * std::size_t(v)], m.positions[3 * std::size_t(v) + 1], m.positions[3 * std::size_t(v) + 2]};
}

struct Topology {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::size_t boundary_edges = 0;     // used by one triangle
  std::size_t overused_edges = 0;     // used by more than two triangles
  std::size_t misoriented_edges = 0;  // two triangles traversing it the same way
  std::size_t non_manifold_vertices = 0;
  std::size_t unreferenced_vertices = 0;
  long euler() const { return long(vertices) - long(edges) + long(faces); }
  bool closed_manifold() const {
    return boundary_edges == 0 && overused_edges == 0 && misoriented_edges == 0 && non_manifold_vertices == 0 &&
           unreferenced_vertices == 0;
  }
};

Topology topology(const IsosurfaceMesh& m) {
  Topology t;
  t.vertices = m.positions.size() / 3;
  t.faces = m.triangles.size() / 3;
  std::map<std::pair<int32_t, int32_t>, int> directed;
  std::vector<std::vector<std::pair<int32_t, int32_t>>> link(
      t.vertices);  // per vertex: (next, previous) of its triangles
  for (std::size_t f = 0; f < t.faces; ++f)
    for (int c = 0; c < 3; ++c) {
      const int32_t a = m.triangles[3 * f + std::size_t(c)], b = m.triangles[3 * f + std::size_t((c + 1) % 3)],
                    p = m.triangles[3 * f + std::size_t((c + 2) % 3)];
      ++directed[{a, b}];
      link[std::size_t(a)].push_back({b, p});
    }
  std::set<std::pair<int32_t, int32_t>> undirected;
  for (const auto& [e, n] : directed) {
    undirected.insert({std::min(e.first, e.second), std::max(e.first, e.second)});
    if (n > 1) ++t.misoriented_edges;
  }
  t.edges = undirected.size();
  for (const auto& e : undirected) {
    const int forward = directed.count(e) ? directed[e] : 0,
              backward = directed.count({e.second, e.first}) ? directed[{e.second, e.first}] : 0;
    if (forward + backward == 1) ++t.boundary_edges;
    if (forward + backward > 2) ++t.overused_edges;
  }
  // A manifold vertex: its triangles chain into one fan (a cycle when closed).
  for (std::size_t v = 0; v < t.vertices; ++v) {
    const auto& l = link[v];
    if (l.empty()) {
      ++t.unreferenced_vertices;
      continue;
    }
    std::map<int32_t, int32_t> next;
    std::set<int32_t> has_previous;
    for (const auto& [n, p] : l) next[p] = n;  // around v: p -> n
    for (const auto& [n, p] : l) has_previous.insert(n);
    int32_t start = l[0].second;
    for (const auto& [n, p] : l)
      if (!has_previous.count(p)) start = p;  // the start of an open fan
    std::size_t steps = 0;
    int32_t cur = start;
    while (next.count(cur) && steps <= l.size()) {
      cur = next[cur];
      ++steps;
      if (cur == start) break;
    }
    if (steps != l.size()) ++t.non_manifold_vertices;
  }
  return t;
}

double enclosed_volume(const IsosurfaceMesh& m) {
  double vol = 0;
  for (std::size_t f = 0; f < m.triangles.size() / 3; ++f) {
    const Vec3 a = vertex(m, m.triangles[3 * f]), b = vertex(m, m.triangles[3 * f + 1]),
               c = vertex(m, m.triangles[3 * f + 2]);
    vol +=
        (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) /
        6;
  }
  return vol;
}

}  // namespace

namespace {

// s of f = -|x|^2 is f - 3h^2/4 (Theorem 8.3), so the iso-surface
// s = -(R^2 + 3h^2/4) of this spline is the sphere |x| = R = 0.7.
constexpr double kSphereH = 0.0625, kSphereRadius = 0.7;
SuperSpline sphere_spline() {
  const double h = kSphereH;
  return SuperSpline(sample({36, 36, 36}, {h, h, h}, {-17 * h, -17 * h, -17 * h},
                            [](double x, double y, double z) { return -(x * x + y * y + z * z); }),
                     {VolumeBoundary::Interior});
}
IsosurfaceOptions sphere_options() {
  IsosurfaceOptions o;
  o.iso = -(kSphereRadius * kSphereRadius + 0.75 * kSphereH * kSphereH);
  return o;
}

// m is that sphere: vertices on it and normals radial (-∇s / |∇s| points
// outwards) to the tolerances, closed with χ = 2, oriented outwards,
// enclosing less than the ball (an inscribed polyhedron) but more than
// volume_fraction of it.
void expect_sphere(const IsosurfaceMesh& m, double radius_tolerance, double normal_tolerance,
                   double volume_fraction) {
  ASSERT_GT(m.triangles.size(), 3000u);
  const double R = kSphereRadius;
  double worst_radius = 0, worst_normal = 0;
  for (std::size_t i = 0; i < m.positions.size() / 3; ++i) {
    const Vec3 p = vertex(m, int32_t(i));
    const double r = std::hypot(p[0], p[1], p[2]);
    worst_radius = std::max(worst_radius, std::abs(r - R));
    worst_normal = std::max(worst_normal, std::hypot(m.normals[3 * i] - p[0] / r, m.normals[3 * i + 1] - p[1] / r,
                                                     m.normals[3 * i + 2] - p[2] / r));
  }
  EXPECT_LT(worst_radius, radius_tolerance);
  EXPECT_LT(worst_normal, normal_tolerance);
  const Topology t = topology(m);
  EXPECT_TRUE(t.closed_manifold()) << t.boundary_edges << " boundary, " << t.overused_edges << " overused, "
                                   << t.misoriented_edges << " misoriented edges, " << t.non_manifold_vertices
                                   << " non-manifold vertices";
  EXPECT_EQ(t.euler(), 2);
  const double ball = 4.0 / 3.0 * M_PI * R * R * R, vol = enclosed_volume(m);
  EXPECT_GT(vol, volume_fraction * ball);
  EXPECT_LT(vol, ball);
}

}  // namespace

TEST(Isosurface, SphereIsExactAndClosed) {
  // Every crossing, an exact root, lies on the sphere.
  const IsosurfaceMesh m = isosurface(sphere_spline(), sphere_options());
  expect_sphere(m, 1e-12, 1e-9, 0.98);  // the inscribed polyhedron loses O(h^2)
  EXPECT_EQ(m.cap_triangles, 0u);
  EXPECT_LT(m.active_cubes, 34u * 34u * 34u / 2);  // the min-max structure skipped most cubes
}

TEST(Isosurface, KuhnMeshOfTheSplineIsOnItsSurfaceWithFewerTriangles) {
  // The same sphere, meshed on the Kuhn split of the cubes.
  const SuperSpline s = sphere_spline();
  IsosurfaceOptions o = sphere_options();
  const IsosurfaceMesh delta = isosurface(s, o), m = isosurface_kuhn(s, o);
  EXPECT_LT(double(m.triangles.size()), 0.5 * double(delta.triangles.size()));
  // Roots of s itself by regula falsi; larger chords than on Δ, still inscribed.
  expect_sphere(m, 1e-10, 1e-8, 0.97);
  o.threads = 1;
  const IsosurfaceMesh serial = isosurface_kuhn(s, o);
  EXPECT_EQ(serial.triangles, m.triangles);
  EXPECT_EQ(serial.positions, m.positions);
  // Caps: a ball that leaves the domain through three faces is closed by them.
  const double h = kSphereH;
  const SuperSpline corner(sample({12, 12, 12}, {h, h, h}, {0, 0, 0},
                                  [](double x, double y, double z) { return -(x * x + y * y + z * z); }),
                           {VolumeBoundary::Clamp});
  o.iso = -0.25;
  o.close_boundary = true;
  const IsosurfaceMesh capped = isosurface_kuhn(corner, o);
  EXPECT_GT(capped.cap_triangles, 0u);
  EXPECT_TRUE(topology(capped).closed_manifold());
}

TEST(Isosurface, AnisotropicEllipsoidIsExact) {
  const Vec3 h{0.125, 0.0625, 0.25}, axes{1.0, 0.5, 2.0};  // powers of two: the samples are exact floats
  const Volume v = sample({20, 22, 20}, h, {-1.25, -0.6875, -2.5}, [&](double x, double y, double z) {
    return x * x / (axes[0] * axes[0]) + y * y / (axes[1] * axes[1]) + z * z / (axes[2] * axes[2]);
  });
  const SuperSpline s(v, {VolumeBoundary::Interior});
  IsosurfaceOptions o;
  double shift = 0;  // s = f + Σ h_i^2 / (4 a_i^2)
  for (int a = 0; a < 3; ++a) shift += h[a] * h[a] / (4 * axes[a] * axes[a]);
  o.iso = 0.64 + shift;  // the ellipsoid scaled by 0.8; inside (s >= iso) is its outside
  const IsosurfaceMesh m = isosurface(s, o);
  ASSERT_GT(m.triangles.size(), 500u);
  double worst = 0;
  for (std::size_t i = 0; i < m.positions.size() / 3; ++i) {
    const Vec3 p = vertex(m, int32_t(i));
    worst = std::max(worst, std::abs(p[0] * p[0] / (axes[0] * axes[0]) + p[1] * p[1] / (axes[1] * axes[1]) +
                                     p[2] * p[2] / (axes[2] * axes[2]) - 0.64));
  }
  EXPECT_LT(worst, 1e-12);
  const Topology t = topology(m);
  EXPECT_TRUE(t.closed_manifold());
  EXPECT_EQ(t.euler(), 2);
  EXPECT_LT(enclosed_volume(m), 0);  // normals point out of s >= iso: into the ellipsoid
}

TEST(Isosurface, CapsCloseTheDomain) {
  // A plane z = c cuts the domain: open without caps (a disk), a closed box with them.
  const Volume v = sample({9, 7, 8}, {0.25, 0.5, 0.25}, {0, 0, 0}, [](double, double, double z) { return z; });
  const SuperSpline s(v, {VolumeBoundary::Linear});
  IsosurfaceOptions o;
  o.iso = 0.8;
  IsosurfaceMesh open = isosurface(s, o);
  Topology t = topology(open);
  EXPECT_GT(t.boundary_edges, 0u);
  EXPECT_EQ(t.overused_edges + t.misoriented_edges + t.non_manifold_vertices, 0u);
  EXPECT_EQ(t.euler(), 1);
  for (std::size_t i = 0; i < open.positions.size() / 3; ++i) EXPECT_NEAR(open.positions[3 * i + 2], 0.8, 1e-13);
  o.close_boundary = true;
  const IsosurfaceMesh closed = isosurface(s, o);
  t = topology(closed);
  EXPECT_TRUE(t.closed_manifold());
  EXPECT_EQ(t.euler(), 2);
  EXPECT_GT(closed.cap_triangles, 0u);
  // The region z >= 0.8 of the domain box.
  const Vec3 lo = s.domain_min(), hi = s.domain_max();
  EXPECT_NEAR(enclosed_volume(closed), (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - 0.8), 1e-12);
  // Iso below everything: the whole domain box; above everything: nothing.
  o.iso = -10;
  const IsosurfaceMesh box = isosurface(s, o);
  EXPECT_TRUE(topology(box).closed_manifold());
  EXPECT_NEAR(enclosed_volume(box), (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]), 1e-12);
  EXPECT_EQ(box.active_cubes, 0u);
  o.iso = 10;
  EXPECT_TRUE(isosurface(s, o).triangles.empty());
}

TEST(Isosurface, RandomDataIsWatertightAndManifold) {
  // Noise is the hard case: many sign patterns, tiny triangles. With integer
  // samples and an integer iso-value many vertex values equal iso exactly.
  std::mt19937 rng(20);
  for (int trial = 0; trial < 4; ++trial) {
    Volume v;
    v.dims = {11, 9, 10};
    v.spacing = {1, 0.75, 1.5};
    v.values.resize(v.num_samples());
    for (float& x : v.values) x = trial < 2 ? float(rng() % 5) : std::uniform_real_distribution<float>(0, 1)(rng);
    const SuperSpline s(v, {trial % 2 ? VolumeBoundary::Linear : VolumeBoundary::Clamp});
    IsosurfaceOptions o;
    o.iso = trial < 2 ? 2.0 : 0.5;
    o.close_boundary = true;
    const IsosurfaceMesh m = isosurface(s, o);
    ASSERT_GT(m.triangles.size(), 1000u);
    const Topology t = topology(m);
    EXPECT_TRUE(t.closed_manifold()) << "trial " << trial << ": " << t.boundary_edges << " boundary, "
                                     << t.overused_edges << " overused, " << t.misoriented_edges << " misoriented, "
                                     << t.non_manifold_vertices << " non-manifold vertices";
    EXPECT_EQ(t.euler() % 2, 0);
    // Every surface vertex is on the iso-surface of s (cap corners are on the boundary, inside).
    for (std::size_t i = 0; i < m.positions.size() / 3; ++i) {
      const bb::ValueGradient g = s.evaluate(vertex(m, int32_t(i)));
      EXPECT_TRUE(std::abs(g.value - o.iso) < 1e-9 || g.value >= o.iso) << "vertex " << i;
    }
  }
}

TEST(Isosurface, SharedVolumeWatertightAndDeterministic) {
  const auto path = std::filesystem::path(SURFVOL_SHARED_DATA) / "volumes" / "neghip.nrrd";
  ASSERT_TRUE(std::filesystem::exists(path)) << "test data missing: " << path;
  const SuperSpline s(read_nrrd(path.string()), {VolumeBoundary::Clamp});
  IsosurfaceOptions o;
  o.iso = 64.5;
  o.close_boundary = true;
  o.threads = 1;
  const IsosurfaceMesh a = isosurface(s, o);
  o.threads = 2;
  const IsosurfaceMesh b = isosurface(s, o);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.positions, b.positions);
  const Topology t = topology(a);
  EXPECT_TRUE(t.closed_manifold());
  EXPECT_GT(a.triangles.size() / 3, 10000u);
  // Normals agree with the winding: triangle normal · vertex normals > 0 nearly everywhere.
  std::size_t agree = 0;
  for (std::size_t f = 0; f < a.triangles.size() / 3; ++f) {
    const Vec3 p = vertex(a, a.triangles[3 * f]), q = vertex(a, a.triangles[3 * f + 1]),
               r = vertex(a, a.triangles[3 * f + 2]);
    const Vec3 u{q[0] - p[0], q[1] - p[1], q[2] - p[2]}, w{r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    const Vec3 n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    double d = 0;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        d += n[k] * a.normals[3 * std::size_t(a.triangles[3 * f + std::size_t(c)]) + std::size_t(k)];
    agree += d > 0;
  }
  EXPECT_GT(double(agree), 0.99 * double(a.triangles.size() / 3));
}

TEST(Isosurface, BadInputAndCancel) {
  const Volume v = sample({5, 5, 5}, {1, 1, 1}, {0, 0, 0}, [](double x, double, double) { return x; });
  const SuperSpline s(v, {});
  IsosurfaceOptions o;
  o.iso = NAN;
  EXPECT_THROW(isosurface(s, o), InvalidInput);
  o.iso = 2;
  o.progress = [](double f) { return f < 0.5; };
  EXPECT_THROW(isosurface(s, o), Cancelled);
}

// The comparison models' iso-surfaces (marching tetrahedra on the Kuhn split
// of the sample grid, roots of the model on the edges).
template <class Model>
void check_model_sphere(const Model& model, double iso, double radius, double normal_tolerance, double volume_slack) {
  IsosurfaceOptions o;
  o.iso = iso;
  const IsosurfaceMesh m = isosurface(model, o);
  ASSERT_GT(m.triangles.size(), 2000u);
  double worst_value = 0, worst_normal = 0;
  for (std::size_t i = 0; i < m.positions.size() / 3; ++i) {
    const Vec3 p = vertex(m, int32_t(i));
    worst_value = std::max(worst_value, std::abs(model.evaluate(p).value - iso));
    const double r = std::hypot(p[0], p[1], p[2]);
    worst_normal = std::max(worst_normal, std::hypot(m.normals[3 * i] - p[0] / r, m.normals[3 * i + 1] - p[1] / r,
                                                     m.normals[3 * i + 2] - p[2] / r));
  }
  EXPECT_LT(worst_value, 1e-11);  // the vertices are on the model's own iso-surface
  EXPECT_LT(worst_normal, normal_tolerance);
  const Topology t = topology(m);
  EXPECT_TRUE(t.closed_manifold()) << t.boundary_edges << " boundary, " << t.overused_edges << " overused, "
                                   << t.misoriented_edges << " misoriented edges, " << t.non_manifold_vertices
                                   << " non-manifold vertices";
  EXPECT_EQ(t.euler(), 2);
  const double ball = 4.0 / 3.0 * M_PI * radius * radius * radius;
  EXPECT_NEAR(enclosed_volume(m), ball, volume_slack * ball);  // positive: oriented outwards
  o.threads = 1;
  const IsosurfaceMesh serial = isosurface(model, o);
  EXPECT_EQ(serial.triangles, m.triangles);
  EXPECT_EQ(serial.positions, m.positions);
}

TEST(ModelIsosurface, SpheresOfAllComparisonModels) {
  // f = -|x|^2 sampled with h = 1/16; inside (s >= iso) is the ball |x| <= 0.7.
  const double h = 0.0625, R = 0.7;
  const Volume v = sample({33, 33, 33}, {h, h, h}, {-1, -1, -1},
                          [](double x, double y, double z) { return -(x * x + y * y + z * z); });
  // Trilinear interpolation of x^2 overestimates it by at most h^2/4 per axis.
  check_model_sphere(Trilinear(v), -R * R, R, 0.02, 0.02);
  check_model_sphere(Trilinear(v, TrilinearGradient::Analytic), -R * R, R, 0.1, 0.02);
  // The B-spline gives f - 3h^2/4 (x^2 + h^2/4 per axis).
  check_model_sphere(TriquadraticBSpline(v), -(R * R + 0.75 * h * h), R, 1e-9, 0.01);
  check_model_sphere(LinearType6(v), -R * R, R, 0.1, 0.02);
  check_model_sphere(FreudenthalQuadratic(v), -R * R, R, 0.05, 0.01);  // reproduces quadratics
  // Spacings and origins that are not dyadic: the grid's end nodes must still
  // lie in every model's domain (its own rounding of the domain test). The
  // float samples are not exact here (normals to 1e-6); r = 0.6 keeps the
  // sphere away from the clamped border layers.
  const double r = 0.6;
  const Volume w = sample({41, 37, 51}, {0.05, 0.06, 0.04}, {-0.9, -1.1, -0.7},
                          [](double x, double y, double z) { return -(x * x + y * y + z * z); });
  check_model_sphere(Trilinear(w), -r * r, r, 0.02, 0.02);
  check_model_sphere(TriquadraticBSpline(w), -r * r - 0.25 * (0.05 * 0.05 + 0.06 * 0.06 + 0.04 * 0.04), r, 1e-6, 0.01);
  check_model_sphere(LinearType6(w), -r * r, r, 0.1, 0.02);
  check_model_sphere(FreudenthalQuadratic(w), -r * r, r, 0.05, 0.01);
}

TEST(ModelIsosurface, TrilinearPlaneIsExact) {
  // A linear function is reproduced exactly and is linear along every Kuhn edge.
  const Volume v = sample({9, 8, 7}, {0.25, 0.5, 0.125}, {0, 0, 0},
                          [](double x, double y, double z) { return x + 2 * y + 3 * z; });
  IsosurfaceOptions o;
  o.iso = 2.3;
  const IsosurfaceMesh m = isosurface(Trilinear(v), o);
  ASSERT_GT(m.triangles.size(), 50u);
  const double n = std::sqrt(14.0);
  for (std::size_t i = 0; i < m.positions.size() / 3; ++i) {
    EXPECT_NEAR(m.positions[3 * i] + 2 * m.positions[3 * i + 1] + 3 * m.positions[3 * i + 2], 2.3, 1e-13);
    EXPECT_NEAR(m.normals[3 * i], -1 / n, 1e-12);
    EXPECT_NEAR(m.normals[3 * i + 2], -3 / n, 1e-12);
  }
  const Topology t = topology(m);
  EXPECT_EQ(t.overused_edges + t.misoriented_edges + t.non_manifold_vertices, 0u);
  EXPECT_EQ(t.euler(), 1);  // a disk
}

// Caps on the domain faces make every comparison model's surface closed.
// `plane`: the data is z, so the enclosed volume is the model's domain box
// above z = iso.
template <class Model>
void expect_caps_close(const Model& model, double iso, bool plane, const std::string& what) {
  IsosurfaceOptions o;
  o.iso = iso;
  const IsosurfaceMesh open = isosurface(model, o);
  EXPECT_GT(topology(open).boundary_edges, 0u) << what;
  EXPECT_EQ(open.cap_triangles, 0u) << what;
  o.close_boundary = true;
  const IsosurfaceMesh closed = isosurface(model, o);
  const Topology t = topology(closed);
  EXPECT_TRUE(t.closed_manifold()) << what << ": " << t.boundary_edges << " boundary, " << t.overused_edges
                                   << " overused, " << t.misoriented_edges << " misoriented, "
                                   << t.non_manifold_vertices << " non-manifold vertices";
  EXPECT_GT(closed.cap_triangles, 0u) << what;
  if (plane) {
    const Vec3 lo = model.domain_min(), hi = model.domain_max();
    EXPECT_NEAR(enclosed_volume(closed), (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - iso), 1e-9) << what;
  }
}

TEST(ModelIsosurface, CapsCloseTheDomain) {
  // A plane z = 0.8 cuts the domain: these models reproduce linear data, so
  // the closed surface bounds the part of their domain box with z >= 0.8.
  const Volume v = sample({9, 7, 8}, {0.25, 0.5, 0.25}, {0, 0, 0}, [](double, double, double z) { return z; });
  expect_caps_close(Trilinear(v), 0.8, true, "trilinear plane");
  expect_caps_close(LinearType6(v), 0.8, true, "linear on the type-6 partition, plane");
  expect_caps_close(FreudenthalQuadratic(v), 0.8, true, "Freudenthal quadratic, plane");
  // A ball that leaves the domain through three faces; noise, with ties at the iso-value.
  const Volume ball = sample({17, 15, 16}, {0.125, 0.125, 0.125}, {0, 0, 0},
                             [](double x, double y, double z) { return -(x * x + y * y + z * z); });
  expect_caps_close(Trilinear(ball), -1.0, false, "trilinear ball");
  expect_caps_close(TriquadraticBSpline(ball), -1.0, false, "triquadratic ball");
  expect_caps_close(FreudenthalQuadratic(ball), -1.0, false, "Freudenthal ball");
  std::mt19937 rng(21);
  Volume noise;
  noise.dims = {11, 9, 10};
  noise.spacing = {1, 0.75, 1.5};
  noise.values.resize(noise.num_samples());
  for (float& x : noise.values) x = float(rng() % 5);
  expect_caps_close(Trilinear(noise), 2.0, false, "trilinear noise");
  expect_caps_close(LinearType6(noise), 2.0, false, "linear type-6 noise");
  // Iso below everything: the whole domain box.
  IsosurfaceOptions o;
  o.iso = -10;
  o.close_boundary = true;
  const IsosurfaceMesh all = isosurface(Trilinear(v), o);
  EXPECT_TRUE(topology(all).closed_manifold());
  EXPECT_NEAR(enclosed_volume(all), 2.0 * 3.0 * 1.75, 1e-12);
  EXPECT_EQ(all.active_cubes, 0u);
}

TEST(ModelIsosurface, BadInput) {
  const Volume v = sample({5, 5, 5}, {1, 1, 1}, {0, 0, 0}, [](double x, double, double) { return x; });
  const Trilinear model(v);
  IsosurfaceOptions o;
  o.iso = NAN;
  EXPECT_THROW(isosurface(model, o), InvalidInput);
  o.iso = 100;
  EXPECT_TRUE(isosurface(model, o).triangles.empty());
  o.iso = 2.5;
  o.progress = [](double f) { return f < 0.5; };
  EXPECT_THROW(isosurface(model, o), Cancelled);
}
