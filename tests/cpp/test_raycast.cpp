// Exact ray casting of the super spline (thesis 8.5): hits on a quadric
// iso-surface at the analytic ray parameters, agreement with brute-force
// marching on random data, empty-space skipping that changes nothing, and
// rendered images.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "surfvol/errors.h"
#include "surfvol/raycast.h"

#include "sampled_volume.h"

using namespace surfvol;

namespace {

// s of f = -|x|^2 is f - 3h^2/4 (Theorem 8.3), so s = -(R^2 + 3h^2/4) is the sphere |x| = R.
struct SphereCase {
  double h = 0.0625, R = 0.7;
  Volume volume = test::sample({36, 36, 36}, {h, h, h}, {-17 * h, -17 * h, -17 * h},
                               [](double x, double y, double z) { return -(x * x + y * y + z * z); });
  double iso() const { return -(R * R + 0.75 * h * h); }
};

// The ray parameters where o + t d meets |x| = R (d unit), or none.
bool sphere_hits(const Vec3& o, const Vec3& d, double R, double& t_near, double& t_far, double& disc) {
  const double b = o[0] * d[0] + o[1] * d[1] + o[2] * d[2], c = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - R * R;
  disc = b * b - c;
  if (disc < 0) return false;
  t_near = -b - std::sqrt(disc);
  t_far = -b + std::sqrt(disc);
  return true;
}

Vec3 unit(const Vec3& v) {
  const double l = std::hypot(v[0], v[1], v[2]);
  return {v[0] / l, v[1] / l, v[2] / l};
}

// The unit direction of pixel (x, y)'s ray, as RaycastOptions' camera makes it:
// forward f, right = f x up, image up = right x f.
Vec3 pixel_ray(const Camera& cam, int x, int y) {
  auto cross = [](const Vec3& a, const Vec3& b) {
    return Vec3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  const Vec3 f = unit({cam.target[0] - cam.eye[0], cam.target[1] - cam.eye[1], cam.target[2] - cam.eye[2]});
  const Vec3 r = unit(cross(f, cam.up));
  const Vec3 u = cross(r, f);
  const double th = std::tan(0.5 * cam.fov_y_degrees * M_PI / 180), aspect = double(cam.width) / cam.height;
  const double px = (2 * (x + 0.5) / cam.width - 1) * th * aspect + 2 * th * cam.shift[0],
               py = (1 - 2 * (y + 0.5) / cam.height) * th + 2 * th * cam.shift[1];
  return unit({f[0] + px * r[0] + py * u[0], f[1] + px * r[1] + py * u[1], f[2] + px * r[2] + py * u[2]});
}

}  // namespace

TEST(Raycast, SphereHitsAreExact) {
  const SphereCase sc;
  const SuperSpline s(sc.volume, {VolumeBoundary::Interior});
  const SuperSplineRaycaster caster(s, 2);
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  int hits = 0, misses = 0, inside = 0;
  for (int n = 0; n < 3000; ++n) {
    const bool from_inside = n % 5 == 0;
    const Vec3 o = from_inside ? Vec3{0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)} : [&] {
      const Vec3 d = unit({g(rng), g(rng), g(rng)});
      return Vec3{3 * d[0], 3 * d[1], 3 * d[2]};
    }();
    const Vec3 aim{u(rng), u(rng), u(rng)};
    const Vec3 d = unit({aim[0] - o[0], aim[1] - o[1], aim[2] - o[2]});
    double t_near, t_far, disc;
    const bool analytic = sphere_hits(o, d, sc.R, t_near, t_far, disc);
    if (analytic && disc < 1e-6) continue;  // grazing rays: too close to call
    const RayHit hit = caster.cast(o, d, sc.iso());
    ASSERT_EQ(hit.hit, analytic) << "ray " << n;
    if (!analytic) {
      ++misses;
      continue;
    }
    const double expected = from_inside ? t_far : t_near;
    EXPECT_NEAR(hit.t, expected, 1e-11) << "ray " << n;
    EXPECT_NEAR(std::hypot(hit.point[0], hit.point[1], hit.point[2]), sc.R, 1e-12);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(hit.normal[a], hit.point[a] / sc.R, 1e-9);  // outwards
    ++hits;
    inside += from_inside;
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 100);
  EXPECT_GT(inside, 300);
}

TEST(Raycast, AgreesWithBruteForceMarchingOnRandomData) {
  Volume v;
  v.dims = {10, 9, 11};
  v.spacing = {1, 0.5, 1.5};
  v.values.resize(v.num_samples());
  std::mt19937 rng(2);
  for (float& x : v.values) x = std::uniform_real_distribution<float>(0, 1)(rng);
  const SuperSpline s(v, {VolumeBoundary::Clamp});
  const SuperSplineRaycaster caster(s);
  const double iso = 0.55;
  const Vec3 lo = s.domain_min(), hi = s.domain_max();
  int compared = 0;
  for (int n = 0; n < 300; ++n) {
    Vec3 o, target;
    for (int a = 0; a < 3; ++a) {
      o[a] = std::uniform_real_distribution<double>(lo[a] - 2, hi[a] + 2)(rng);
      target[a] = std::uniform_real_distribution<double>(lo[a], hi[a])(rng);
    }
    const Vec3 d = unit({target[0] - o[0], target[1] - o[1], target[2] - o[2]});
    const RayHit hit = caster.cast(o, d, iso);
    // Skipping empty space changes nothing.
    const RayHit plain = caster.cast(o, d, iso, false);
    ASSERT_EQ(hit.hit, plain.hit);
    if (hit.hit) EXPECT_EQ(hit.t, plain.t);
    // Brute force: the first sign change of s - iso in steps of 1e-3 along the ray.
    const double step = 1e-3, t_end = 40;
    double t_first = -1, previous = NAN;
    for (double t = 0; t < t_end; t += step) {
      const double value = s.evaluate({o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]}).value;
      if (std::isnan(value)) continue;
      const bool side = value >= iso;
      if (!std::isnan(previous) && side != (previous >= iso)) {
        t_first = t;
        break;
      }
      previous = value;
    }
    if (t_first >= 0) {
      ASSERT_TRUE(hit.hit) << "ray " << n << " misses a crossing at t = " << t_first;
      EXPECT_LE(hit.t, t_first + 1e-9) << "ray " << n;
      // Unless the ray dips in and out within one step, the hit is in the brute-force step.
      EXPECT_GT(hit.t, t_first - step - 1e-3) << "ray " << n;
      ++compared;
    }
    if (hit.hit) EXPECT_NEAR(s.evaluate(hit.point).value, iso, 1e-9) << "ray " << n;
  }
  EXPECT_GT(compared, 100);
}

TEST(Raycast, RenderedSphere) {
  const SphereCase sc;
  const SuperSpline s(sc.volume, {VolumeBoundary::Interior});
  const SuperSplineRaycaster caster(s);
  RaycastOptions o;
  o.iso = sc.iso();
  o.camera.eye = {0.3, -0.4, 3.0};
  o.camera.target = {0.25, 0.1, 0};  // off-centre: the image is not rotationally symmetric
  o.camera.up = {0, 1, 0};
  o.camera.fov_y_degrees = 35;
  // 17 x 9 tiles of 8 x 8 pixels: the tile groups (8 x 8 tiles) at the
  // image's right and lower edges are partly outside it.
  constexpr int W = 136, H = 72;
  o.camera.width = W;
  o.camera.height = H;
  o.threads = 1;
  const RaycastImage a = caster.render(o);
  o.threads = 2;
  const RaycastImage b = caster.render(o);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.depth, b.depth);
  ASSERT_EQ(a.rgb.size(), std::size_t(3 * W * H));
  // Per pixel against the analytic sphere, without and with a lens shift
  // (the image window moved right by 0.13 and down by 0.07 of its height).
  auto expect_analytic = [&](const RaycastImage& img) {
    std::size_t expected_hits = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const Vec3 d = pixel_ray(o.camera, x, y);
        double tn, tf, disc;
        const bool hit = sphere_hits(o.camera.eye, d, sc.R, tn, tf, disc);
        const std::size_t p = std::size_t(y) * W + std::size_t(x);
        expected_hits += hit;
        if (hit && disc < 1e-6) continue;
        EXPECT_EQ(std::isfinite(img.depth[p]), hit) << "pixel " << x << ", " << y;
        if (hit) EXPECT_NEAR(img.depth[p], tn, 1e-5);
        if (!hit) EXPECT_EQ(img.rgb[3 * p], 0.0f);  // background
      }
    EXPECT_EQ(img.hits, expected_hits);
  };
  expect_analytic(a);
  o.camera.shift = {0.13, -0.07};
  const RaycastImage shifted = caster.render(o);
  expect_analytic(shifted);
  EXPECT_NE(shifted.hits, a.hits);
  o.camera.shift = {NAN, 0};
  EXPECT_THROW(caster.render(o), InvalidInput);
  o.camera.shift = {0, 0};
  // Headlight shading: the pixel facing the eye is the brightest.
  float brightest = 0;
  for (std::size_t p = 0; p < std::size_t(W * H); ++p) brightest = std::max(brightest, a.rgb[3 * p]);
  EXPECT_GT(brightest, 0.9f * float(o.shading.colour[0] * (o.shading.ambient + o.shading.diffuse)));
}

TEST(Raycast, RenderClipsRaysToTheBlocksThatMayHoldIso) {
  // A blob in one corner of a 40^3 grid: render() starts and stops its rays
  // at the box of the cells whose range holds iso; every pixel must be what cast()
  // (the whole grid) gives, for the three casters, and an iso-value outside all
  // ranges gives an empty image.
  const Volume v = test::sample({40, 40, 40}, {1, 1, 1}, {0, 0, 0}, [](double x, double y, double z) {
    return std::exp(-((x - 8) * (x - 8) + (y - 30) * (y - 30) + (z - 9) * (z - 9)) / 80);
  });
  const SuperSpline s(v, {VolumeBoundary::Clamp});
  const Trilinear t(v, TrilinearGradient::CentralDifferences);
  const SuperSplineRaycaster spline_caster(s, 1);
  const TrilinearRaycaster trilinear_caster(t);
  RaycastOptions o;
  o.iso = 0.5;
  o.camera.eye = {40, -10, 40};
  o.camera.target = {8, 30, 9};  // the blob
  o.camera.up = {0, 0, 1};
  o.camera.fov_y_degrees = 40;
  o.camera.width = 48;
  o.camera.height = 40;
  o.threads = 1;
  const LinearType6 linear(v);
  const LinearType6Raycaster linear_caster(linear);
  for (int model = 0; model < 3; ++model) {
    auto cast = [&](const Vec3& d) {
      return model == 0   ? spline_caster.cast(o.camera.eye, d, o.iso)
             : model == 1 ? trilinear_caster.cast(o.camera.eye, d, o.iso)
                          : linear_caster.cast(o.camera.eye, d, o.iso);
    };
    auto render = [&](const RaycastOptions& options) {
      return model == 0 ? spline_caster.render(options)
             : model == 1 ? trilinear_caster.render(options)
                          : linear_caster.render(options);
    };
    const RaycastImage image = render(o);
    EXPECT_GT(image.hits, 100u) << "model " << model;
    for (int y = 0; y < o.camera.height; ++y)
      for (int x = 0; x < o.camera.width; ++x) {
        const RayHit h = cast(pixel_ray(o.camera, x, y));
        const float depth = image.depth[std::size_t(y * o.camera.width + x)];
        ASSERT_EQ(std::isfinite(depth), h.hit) << "model " << model << " pixel " << x << ", " << y;
        if (h.hit) EXPECT_NEAR(depth, h.t, 1e-6 * h.t) << "model " << model << " pixel " << x << ", " << y;
      }
    RaycastOptions above = o;
    above.iso = 2;  // above every sample: no block holds it
    EXPECT_EQ(render(above).hits, 0u);
  }
}

TEST(Raycast, BadInput) {
  const SphereCase sc;
  const SuperSpline s(sc.volume, {VolumeBoundary::Interior});
  const SuperSplineRaycaster caster(s);
  RaycastOptions o;
  o.camera.width = 0;
  EXPECT_THROW(caster.render(o), InvalidInput);
  o.camera.width = 8;
  o.camera.up = {0, 0, 1};  // parallel to the view from (0, 0, 5) to the origin
  EXPECT_THROW(caster.render(o), InvalidInput);
  o.camera.up = {0, 1, 0};
  o.iso = NAN;
  EXPECT_THROW(caster.render(o), InvalidInput);
  EXPECT_THROW(caster.cast({0, 0, 5}, {0, 0, -1}, NAN), InvalidInput);
  EXPECT_FALSE(caster.cast({5, 5, 5}, {1, 0, 0}, sc.iso()).hit);  // leaves the domain
}

TEST(TrilinearRaycast, HyperbolicParaboloidHitsAreExact) {
  // The trilinear model reproduces f = x y, so the hits of x y = iso are the
  // roots of (ox + t dx)(oy + t dy) = iso.
  const Volume v =
      test::sample({17, 17, 9}, {0.125, 0.125, 0.25}, {-1, -1, -1}, [](double x, double y, double) { return x * y; });
  const Trilinear model(v, TrilinearGradient::Analytic);
  const TrilinearRaycaster caster(model);
  const double iso = 0.15;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  int hits = 0;
  for (int n = 0; n < 2000; ++n) {
    const Vec3 o{3 * u(rng), 3 * u(rng), 4.0};
    const Vec3 target{u(rng), u(rng), u(rng)};
    const Vec3 d = unit({target[0] - o[0], target[1] - o[1], target[2] - o[2]});
    // Analytic: first t >= 0 inside the box with (ox + t dx)(oy + t dy) = iso.
    const double A = d[0] * d[1], B = o[0] * d[1] + o[1] * d[0], C = o[0] * o[1] - iso;
    double expected = INFINITY;
    const double disc = B * B - 4 * A * C;
    if (disc >= 0)
      for (double t : {(-B - std::sqrt(disc)) / (2 * A), (-B + std::sqrt(disc)) / (2 * A)}) {
        const Vec3 p{o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
        if (t >= 0 && std::abs(p[0]) <= 1 && std::abs(p[1]) <= 1 && std::abs(p[2]) <= 1)
          expected = std::min(expected, t);
      }
    if (disc >= 0 && disc < 1e-8) continue;  // grazing
    const RayHit hit = caster.cast(o, d, iso);
    ASSERT_EQ(hit.hit, std::isfinite(expected)) << "ray " << n;
    if (!hit.hit) continue;
    EXPECT_NEAR(hit.t, expected, 1e-10) << "ray " << n;
    const double len = std::hypot(hit.point[0], hit.point[1]);  // ∇(xy) = (y, x, 0)
    EXPECT_NEAR(hit.normal[0], -hit.point[1] / len, 1e-8);
    EXPECT_NEAR(hit.normal[1], -hit.point[0] / len, 1e-8);
    ++hits;
  }
  EXPECT_GT(hits, 500);
}

// A model's caster against brute-force marching of model.evaluate along 300
// random rays through random data, with and without empty-space skipping.
template <class Model, class Caster>
void expect_agrees_with_brute_force_marching() {
  Volume v;
  v.dims = {9, 10, 8};
  v.spacing = {1, 0.5, 1.5};
  v.values.resize(v.num_samples());
  std::mt19937 rng(4);
  for (float& x : v.values) x = std::uniform_real_distribution<float>(0, 1)(rng);
  const Model model(v);
  const Caster caster(model);
  const double iso = 0.6;
  int compared = 0;
  for (int n = 0; n < 300; ++n) {
    Vec3 o, target;
    for (int a = 0; a < 3; ++a) {
      o[a] = std::uniform_real_distribution<double>(model.domain_min()[a] - 2, model.domain_max()[a] + 2)(rng);
      target[a] = std::uniform_real_distribution<double>(model.domain_min()[a], model.domain_max()[a])(rng);
    }
    const Vec3 d = unit({target[0] - o[0], target[1] - o[1], target[2] - o[2]});
    const RayHit hit = caster.cast(o, d, iso), plain = caster.cast(o, d, iso, false);
    ASSERT_EQ(hit.hit, plain.hit);
    if (hit.hit) EXPECT_EQ(hit.t, plain.t);
    const double step = 1e-3;
    double t_first = -1, previous = NAN;
    for (double t = 0; t < 40; t += step) {
      const double value = model.evaluate({o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]}).value;
      if (std::isnan(value)) continue;
      if (!std::isnan(previous) && (value >= iso) != (previous >= iso)) {
        t_first = t;
        break;
      }
      previous = value;
    }
    if (t_first >= 0) {
      ASSERT_TRUE(hit.hit) << "ray " << n;
      EXPECT_LE(hit.t, t_first + 1e-9);
      EXPECT_GT(hit.t, t_first - step - 1e-3);
      ++compared;
    }
    if (hit.hit) EXPECT_NEAR(model.evaluate(hit.point).value, iso, 1e-9);
  }
  EXPECT_GT(compared, 100);
}

TEST(TrilinearRaycast, AgreesWithBruteForceMarching) { expect_agrees_with_brute_force_marching<Trilinear, TrilinearRaycaster>(); }

TEST(LinearType6Raycast, AgreesWithBruteForceMarching) {
  expect_agrees_with_brute_force_marching<LinearType6, LinearType6Raycaster>();
}

TEST(FreudenthalRaycast, AgreesWithBruteForceMarching) {
  expect_agrees_with_brute_force_marching<FreudenthalQuadratic, FreudenthalRaycaster>();
}

TEST(FreudenthalRaycast, QuadraticFunctionHitsAreExact) {
  // The model reproduces quadratics, so the hits of |x - c|^2 = r^2 are the
  // ray's first intersections with a sphere (up to the float samples), and
  // the normals -∇f/|∇f| point to its centre.
  const Vec3 centre{0.05, -0.02, 0.03};
  const Volume v = test::sample({11, 9, 13}, {0.2, 0.25, 0.16}, {-1, -1, -1}, [&](double x, double y, double z) {
    return std::pow(x - centre[0], 2) + std::pow(y - centre[1], 2) + std::pow(z - centre[2], 2);
  });
  const FreudenthalQuadratic model(v);
  const FreudenthalRaycaster caster(model);
  const double radius = 0.6;
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  int hits = 0;
  for (int n = 0; n < 1000; ++n) {
    const Vec3 o{u(rng), u(rng), 3.0};
    const Vec3 d = unit({u(rng) - o[0], u(rng) - o[1], u(rng) - o[2]});
    // The analytic first intersection with the sphere.
    const Vec3 oc{o[0] - centre[0], o[1] - centre[1], o[2] - centre[2]};
    const double b = oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2];
    const double disc = b * b - (oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - radius * radius);
    const RayHit hit = caster.cast(o, d, radius * radius);
    if (disc < 1e-6) {  // misses or grazes it
      if (disc < -1e-6) EXPECT_FALSE(hit.hit) << "ray " << n;
      continue;
    }
    ASSERT_TRUE(hit.hit) << "ray " << n;
    EXPECT_NEAR(hit.t, -b - std::sqrt(disc), 1e-5) << "ray " << n;
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(hit.normal[a], -(hit.point[a] - centre[a]) / radius, 1e-4) << "ray " << n;
    ++hits;
  }
  EXPECT_GT(hits, 300);
}

TEST(LinearType6Raycast, LinearFunctionHitsAreExact) {
  // The model reproduces linear functions (face and cell means of linear
  // samples are the function's values), so the hits of f = iso are the
  // ray's intersections with a plane, and the normals are -∇f/|∇f|.
  const Vec3 a{0.3, -0.2, 0.5};
  const Volume v = test::sample({9, 7, 6}, {0.25, 0.5, 0.4}, {-1, -1.5, -1},
                                [&](double x, double y, double z) { return a[0] * x + a[1] * y + a[2] * z; });
  const LinearType6 model(v);
  const LinearType6Raycaster caster(model);
  const double iso = 0.05, length = std::hypot(a[0], a[1], a[2]);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  int hits = 0;
  for (int n = 0; n < 1000; ++n) {
    const Vec3 o{4 * u(rng), 4 * u(rng), 3.0};
    const Vec3 d = unit({u(rng) - o[0], u(rng) - o[1], u(rng) - o[2]});
    const RayHit hit = caster.cast(o, d, iso);
    if (!hit.hit) continue;
    // On the plane (a line crosses it once, so this is the only root).
    EXPECT_NEAR(a[0] * hit.point[0] + a[1] * hit.point[1] + a[2] * hit.point[2], iso, 1e-6) << "ray " << n;
    for (int d2 = 0; d2 < 3; ++d2) EXPECT_NEAR(hit.normal[d2], -a[d2] / length, 1e-5) << "ray " << n;
    ++hits;
  }
  EXPECT_GT(hits, 200);
}
