// Internal: tangent frames and principal curvatures shared by the curvature
// estimators, and the per-vertex result arrays they fill.
//
// Sign convention of every estimator (docs/curvature.md): the shape operator
// is t -> D_t n, so with outward normals convex is positive; k1 >= k2.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/vec3.h"
#include "surfvol/curvature.h"

namespace surfvol::detail {

// Right-handed orthonormal basis (b1, b2) of the plane orthogonal to unit n
// (Duff et al. 2017, "Building an orthonormal basis, revisited"): branchless
// and stable for every direction.
inline void tangent_basis(const V3& n, V3& b1, V3& b2) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double b = n.x() * n.y() * a;
  b1 = V3(1.0 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
  b2 = V3(b, sign + n.y() * n.y() * a, -n.y());
}

// Eigenvectors of the symmetric 2x2 matrix [[a, c], [c, d]] given in the
// orthonormal basis (b1, b2): d1 for the larger eigenvalue, d2 = d1 turned by
// 90 degrees, so that (d1, d2, b1 x b2) is right-handed.
inline void symmetric_eigenvectors(double a, double c, double d, const V3& b1, const V3& b2, V3& d1, V3& d2) {
  const double phi = 0.5 * std::atan2(2 * c, a - d);
  d1 = V3(std::cos(phi) * b1 + std::sin(phi) * b2).normalized();
  d2 = V3(-std::sin(phi) * b1 + std::cos(phi) * b2).normalized();
}

// Principal curvatures and directions of a symmetric shape operator.
struct Principal {
  double k1 = 0, k2 = 0;
  V3 d1 = V3::Zero(), d2 = V3::Zero();
};

// Shape operator [[a, c], [c, d]] (the matrix of t -> D_t n) in the
// orthonormal tangent basis (b1, b2). The eigenvalues come from the
// discriminant form, which stays accurate near umbilics.
inline Principal symmetric_principal(double a, double c, double d, const V3& b1, const V3& b2) {
  Principal p;
  const double mean = 0.5 * (a + d), root = std::hypot(0.5 * (a - d), c);
  p.k1 = mean + root;
  p.k2 = mean - root;
  symmetric_eigenvectors(a, c, d, b1, b2, p.d1, p.d2);
  return p;
}

// Curvature at (0, 0) of the graph p(x, y) = x b1 + y b2 + f(x, y) n over the
// orthonormal frame (b1, b2, n), from the partial derivatives of f there.
// The normal of the graph is the one on the side of n; `graph_normal`
// receives it. This is the classical W = -I^{-1} II of the height field,
// evaluated in an orthonormal basis of its own tangent plane so that the
// matrix is symmetric.
inline Principal graph_principal(const V3& b1, const V3& b2, const V3& n, double fx, double fy, double fxx,
                                 double fxy, double fyy, V3& graph_normal) {
  const V3 g = n - fx * b1 - fy * b2;  // unnormalised normal (-f_x, -f_y, 1)
  const double len = g.norm();
  const V3 N = g / len;
  // D_x N and D_y N: derivatives of g/|g| along the parameter directions.
  const V3 gx = -fxx * b1 - fxy * b2, gy = -fxy * b1 - fyy * b2;
  const V3 Nx = (gx - N * N.dot(gx)) / len, Ny = (gy - N * N.dot(gy)) / len;
  V3 e1, e2;
  tangent_basis(N, e1, e2);
  // A tangent vector e = alpha x_x + beta x_y of the graph has alpha = e·b1
  // and beta = e·b2, because x_x = b1 + f_x n and x_y = b2 + f_y n.
  auto derivative = [&](const V3& e) { return V3(e.dot(b1) * Nx + e.dot(b2) * Ny); };
  const V3 D1 = derivative(e1), D2 = derivative(e2);
  graph_normal = N;
  return symmetric_principal(e1.dot(D1), 0.5 * (e1.dot(D2) + e2.dot(D1)), e2.dot(D2), e1, e2);
}

// Allocates the per-vertex arrays of a CurvatureResult for n vertices, NaN
// (invalid) until a vertex is stored.
inline void init_result(CurvatureResult& r, std::size_t n) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  r.k1.assign(n, nan);
  r.k2.assign(n, nan);
  r.mean.assign(n, nan);
  r.gauss.assign(n, nan);
  r.dir1.assign(3 * n, nan);
  r.dir2.assign(3 * n, nan);
  r.normals.assign(3 * n, nan);
  r.valid.assign(n, 0);
}

// Stores a symmetric estimate at vertex v: H and K from k1 and k2.
inline void store_principal(CurvatureResult& r, std::size_t v, const Principal& p, const V3& normal) {
  r.k1[v] = p.k1;
  r.k2[v] = p.k2;
  r.mean[v] = 0.5 * (p.k1 + p.k2);
  r.gauss[v] = p.k1 * p.k2;
  store_vec3(r.dir1, v, p.d1);
  store_vec3(r.dir2, v, p.d2);
  store_vec3(r.normals, v, normal);
  r.valid[v] = 1;
}

// Counts the invalid vertices once every vertex has been stored.
inline void finish_result(CurvatureResult& r) {
  r.invalid_vertices = std::size_t(std::count(r.valid.begin(), r.valid.end(), 0));
}

}  // namespace surfvol::detail
