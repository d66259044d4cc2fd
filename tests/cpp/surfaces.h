// Test surfaces with exact normals and curvatures, triangulated on a grid.
#pragma once
#include <cmath>
#include <functional>
#include <random>

#include "surfvol/mesh.h"

namespace surfvol::test {

struct Sampled {
  Mesh mesh;
  std::vector<double> normals;                    // exact unit normals (outward)
  std::vector<double> gauss, mean, k1, k2;        // exact values per vertex
};

// A closed-in-u grid surface param(u, v) -> (point, normal, K, H) on
// [0, 2pi) x [v0, v1]; `wrap_v` closes v as well (torus).
struct Sample {
  double p[3], n[3], K, H;
};

inline Sampled grid_surface(int nu, int nv, double v0, double v1, bool wrap_v,
                            const std::function<Sample(double, double)>& param, unsigned seed = 0) {
  Sampled s;
  const int rows = wrap_v ? nv : nv + 1;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * M_PI * i / nu, v = v0 + (v1 - v0) * j / nv;
      const Sample x = param(u, v);
      s.mesh.positions.insert(s.mesh.positions.end(), {x.p[0], x.p[1], x.p[2]});
      s.normals.insert(s.normals.end(), {x.n[0], x.n[1], x.n[2]});
      const double root = std::sqrt(std::max(0.0, x.H * x.H - x.K));
      s.gauss.push_back(x.K);
      s.mean.push_back(x.H);
      s.k1.push_back(x.H + root);
      s.k2.push_back(x.H - root);
    }
  std::mt19937 rng(seed);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = j * nu + i, b = j * nu + (i + 1) % nu;
      const int c = ((j + 1) % rows) * nu + i, d = ((j + 1) % rows) * nu + (i + 1) % nu;
      // Counter-clockwise seen from outside for the parametrisations below;
      // a random diagonal per cell (seed 0: always the same one).
      if (seed == 0 || rng() % 2 == 0)
        s.mesh.triangles.insert(s.mesh.triangles.end(), {a, b, d, a, d, c});
      else
        s.mesh.triangles.insert(s.mesh.triangles.end(), {a, b, c, b, d, c});
    }
  return s;
}

inline Sampled torus(double R, double r, int nu, int nv, unsigned seed = 0) {
  return grid_surface(nu, nv, 0, 2 * M_PI, true, [=](double u, double v) {
    const double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
    const double rho = R + r * cv;
    Sample x{{rho * cu, rho * su, r * sv}, {cv * cu, cv * su, sv}, 0, 0};
    const double ka = 1 / r, kb = cv / rho;  // tube circle, parallel circle
    x.K = ka * kb;
    x.H = 0.5 * (ka + kb);
    return x;
  }, seed);
}

// Open cylinder of radius r and height h along z.
inline Sampled cylinder(double r, double h, int nu, int nv) {
  return grid_surface(nu, nv, 0, h, false, [=](double u, double v) {
    return Sample{{r * std::cos(u), r * std::sin(u), v}, {std::cos(u), std::sin(u), 0}, 0, 0.5 / r};
  });
}

// UV sphere of radius r without the poles (the caps stay open).
inline Sampled sphere(double r, int nu, int nv) {
  return grid_surface(nu, nv, 0.15, M_PI - 0.15, false, [=](double u, double v) {
    const double x = std::sin(v) * std::cos(u), y = std::sin(v) * std::sin(u), z = -std::cos(v);
    return Sample{{r * x, r * y, r * z}, {x, y, z}, 1 / (r * r), 1 / r};
  });
}

}  // namespace surfvol::test
