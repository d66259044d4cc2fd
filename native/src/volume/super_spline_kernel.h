// Internal: the 65 Bernstein–Bézier coefficients of the quadratic super
// spline on one cube from its 27 data values, thesis Section 8.3, rules
// (8.1)-(8.5) in the order a_e, a_v, a_m, a_d, a_c, a_g, a_vQ.
//
// The data values are the samples at the centres of the cube and its 26
// neighbours; stencil(x, y, z) with x, y, z in {-1, 0, 1} is the sample of
// the neighbour at that offset. Coefficients go to a[c * stride] with c
// numbered as in type6::q2, so one call can fill a row of cubes in
// structure-of-arrays layout (stride = row length), which vectorises.
//
// Bit-identical shared coefficients. A coefficient on a cube face (a_e, a_v,
// a_m, a_d) is also computed by the neighbouring cubes. Floating-point sums
// of more than two terms depend on their order, so every sum that reaches a
// face coefficient is formed in one global order: pairs along z first, then
// along y, then along x, each pair as (lower, upper) sample. Two-term sums
// are order-free (IEEE addition commutes), and a_d uses the face diagonal
// through the corners with both in-face bits 0 and 1 in every cube. The
// spline is then C0 across cube faces exactly, not only up to rounding, and
// iso-surface extraction sees one sign per shared vertex (watertight).
//
// Operation count per cube from the stencil: 52 additions for the partial
// sums behind the 12 a_e and 8 a_v, then 85 more additions; 66
// multiplications by constants (the thesis: 66 and 121). Along a row of
// cubes most partial sums are shared with the neighbours
// (super_spline_rows.cpp).
#pragma once
#include <cstddef>

#include "surfvol/type6_partition.h"

// The loops below have constant trip counts; fully unrolled, the index
// arithmetic folds away and the SIMD-lane version becomes straight-line code.
#define SURFVOL_UNROLL _Pragma("GCC unroll 16")

namespace surfvol::detail {

// T is double, or a GCC vector of doubles (one lane per cube); constants are
// written T{} + c, which is c for double and c in every lane for vectors.

// The coefficients everything else is averaged from: a_e of the 12 edges
// (edge[axis][bit of o1][bit of o2], o1 < o2 the other axes) and a_v of the
// 8 corners.
template <class T>
struct NodalCoefficients {
  T edge[3][2][2];
  T vertex[8];
};

// (8.1) and (8.2) from the 27-sample stencil, with the canonical sums.
template <class T, class Stencil>
[[gnu::always_inline]] inline NodalCoefficients<T> nodal_from_stencil(const Stencil& stencil) {
  NodalCoefficients<T> n;
  // pz[x][y][h]: the pair of samples along z at offsets (h-1, h), h = 0, 1.
  T pz[3][3][2];
  SURFVOL_UNROLL
  for (int x = 0; x < 3; ++x)
    SURFVOL_UNROLL
    for (int y = 0; y < 3; ++y)
      SURFVOL_UNROLL
      for (int h = 0; h < 2; ++h) pz[x][y][h] = stencil(x - 1, y - 1, h - 1) + stencil(x - 1, y - 1, h);
  // pyz[x][hy][hz]: pairs of pz along y.
  T pyz[3][2][2];
  SURFVOL_UNROLL
  for (int x = 0; x < 3; ++x)
    SURFVOL_UNROLL
    for (int hy = 0; hy < 2; ++hy)
      SURFVOL_UNROLL
      for (int hz = 0; hz < 2; ++hz) pyz[x][hy][hz] = pz[x][hy][hz] + pz[x][hy + 1][hz];
  const T quarter = T{} + 0.25, eighth = T{} + 0.125;
  SURFVOL_UNROLL
  for (int b1 = 0; b1 < 2; ++b1)
    SURFVOL_UNROLL
    for (int b2 = 0; b2 < 2; ++b2) {
      // Along x: the cube's own column (x = 0), four samples in y and z.
      n.edge[0][b1][b2] = quarter * pyz[1][b1][b2];
      // Along y: samples at y = 0, pairs along z, then along x.
      n.edge[1][b1][b2] = quarter * (pz[b1][1][b2] + pz[b1 + 1][1][b2]);
      // Along z: samples at z = 0, pairs along y, then along x.
      const T lower_x = stencil(b1 - 1, b2 - 1, 0) + stencil(b1 - 1, b2, 0);
      const T upper_x = stencil(b1, b2 - 1, 0) + stencil(b1, b2, 0);
      n.edge[2][b1][b2] = quarter * (lower_x + upper_x);
    }
  SURFVOL_UNROLL
  for (int c = 0; c < 8; ++c) {
    const int bx = c & 1, by = (c >> 1) & 1, bz = c >> 2;
    n.vertex[c] = eighth * (pyz[bx][by][bz] + pyz[bx + 1][by][bz]);
  }
  return n;
}

// All 65 coefficients from the nodal ones: a_e, a_v as given, then (8.3),
// (8.4), a_g and (8.5). store(c, value) receives coefficient c.
template <class T, class Store>
[[gnu::always_inline]] inline void cube_coefficients_from_nodal(const NodalCoefficients<T>& n, const Store& store) {
  namespace q2 = type6::q2;
  const T quarter = T{} + 0.25, half = T{} + 0.5, eighth = T{} + 0.125, third = T{} + 1.0 / 3.0;
  SURFVOL_UNROLL
  for (int axis = 0; axis < 3; ++axis)
    SURFVOL_UNROLL
    for (int b1 = 0; b1 < 2; ++b1)
      SURFVOL_UNROLL
      for (int b2 = 0; b2 < 2; ++b2) store(q2::edge(axis, b1, b2), n.edge[axis][b1][b2]);
  SURFVOL_UNROLL
  for (int c = 0; c < 8; ++c) store(q2::vertex(c), n.vertex[c]);
  // The cube edge along `axis` through the corner with bits[3].
  auto edge_at = [&](int axis, const int bits[3]) -> const T& {
    const int o1 = axis == 0 ? 1 : 0, o2 = axis == 2 ? 1 : 2;
    return n.edge[axis][bits[o1]][bits[o2]];
  };
  // (8.3) a_m = (a_e1 + a_e2) / 2 over the face's two edges at the nearest corner,
  // then a_d = (a_m1 + a_m2) / 2 along the diagonal through in-face bits (0,0), (1,1).
  SURFVOL_UNROLL
  for (int f = 0; f < 6; ++f) {
    const int axis = f / 2, side = f % 2;
    const int o1 = axis == 0 ? 1 : 0, o2 = axis == 2 ? 1 : 2;
    T m[2][2];
    SURFVOL_UNROLL
    for (int b1 = 0; b1 < 2; ++b1)
      SURFVOL_UNROLL
      for (int b2 = 0; b2 < 2; ++b2) {
        int bits[3];
        bits[axis] = side;
        bits[o1] = b1;
        bits[o2] = b2;
        m[b1][b2] = half * (edge_at(o1, bits) + edge_at(o2, bits));
        store(q2::face_point(f, b1, b2), m[b1][b2]);
      }
    store(q2::face_centre(f), half * (m[0][0] + m[1][1]));
  }
  // (8.4) a_c = (a_m1 + a_m1*) - (a_v + a_e)/2, which for any choice of the two
  // faces at corner v equals (a_ex + a_ey + a_ez - a_v) / 2 with the cube's
  // three edges at v: the form used here.
  T centre_corner[8];
  SURFVOL_UNROLL
  for (int c = 0; c < 8; ++c) {
    const int bits[3] = {c & 1, (c >> 1) & 1, c >> 2};
    centre_corner[c] = half * (edge_at(0, bits) + edge_at(1, bits) + edge_at(2, bits) - n.vertex[c]);
    store(q2::centre_corner(c), centre_corner[c]);
  }
  // a_g: mean of the a_c at the four corners of the face (the average of two
  // intra-pyramid C1 conditions, Section 8.4).
  T g_sum = T{};
  SURFVOL_UNROLL
  for (int f = 0; f < 6; ++f) {
    const int axis = f / 2, side = f % 2;
    T sum = T{};
    SURFVOL_UNROLL
    for (int c = 0; c < 8; ++c)
      if (((c >> axis) & 1) == side) sum += centre_corner[c];
    const T g = quarter * sum;
    store(q2::centre_face(f), g);
    g_sum += g;
  }
  // (8.5) a_vQ = (1/3) Σ a_g - (1/8) Σ a_c (the average of twelve inter-pyramid conditions).
  T c_sum = T{};
  SURFVOL_UNROLL
  for (int c = 0; c < 8; ++c) c_sum += centre_corner[c];
  store(q2::centre(), third * g_sum - eighth * c_sum);
}

// The 65 coefficients of one cube from its stencil into a[c * stride].
template <class T, class Stencil>
inline void super_spline_coefficients(const Stencil& stencil, T* a, std::size_t stride) {
  cube_coefficients_from_nodal<T>(nodal_from_stencil<T>(stencil),
                                  [&](int c, const T& v) { a[std::size_t(c) * stride] = v; });
}

}  // namespace surfvol::detail

#undef SURFVOL_UNROLL
