// Internal: the marching tetrahedra case table and the clipping of cap
// triangles, shared by the iso-surfaces of the super spline (on Δ) and of
// the comparison models (on the Kuhn split of the sample cells).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace surfvol::detail {

// Marching tetrahedra cases by inside mask (bit v: vertex v has s >= iso):
// up to two triangles, each corner on the tet edge (u, w).
struct TetCase {
  int triangles = 0;
  std::array<std::array<std::array<int, 2>, 3>, 2> corners{};
};

constexpr bool even_permutation(const std::array<int, 4>& p) {
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inversions += p[i] > p[j];
  return inversions % 2 == 0;
}

constexpr std::array<TetCase, 16> make_tet_cases() {
  std::array<TetCase, 16> cases{};
  for (int mask = 1; mask < 15; ++mask) {
    int inside[4]{}, outside[4]{}, ni = 0, no = 0;
    for (int v = 0; v < 4; ++v) (mask >> v & 1 ? inside[ni++] : outside[no++]) = v;
    TetCase& c = cases[mask];
    if (ni == 1 || ni == 3) {
      // The odd vertex a and the others (b, c, d) as an even permutation of
      // the positively oriented tetrahedron: the triangle (ab, ac, ad) then
      // faces away from a, i.e. outwards when a is the inside one.
      const int a = ni == 1 ? inside[0] : outside[0];
      std::array<int, 4> p{a, 0, 0, 0};
      int k = 1;
      for (int v = 0; v < 4; ++v)
        if (v != a) p[k++] = v;
      if (!even_permutation(p)) std::swap(p[2], p[3]);
      if (ni == 3) std::swap(p[2], p[3]);  // a is outside: face the other way
      c.triangles = 1;
      c.corners[0] = {{{p[0], p[1]}, {p[0], p[2]}, {p[0], p[3]}}};
    } else {
      // Inside (a, b), outside (c, d), even: the quad (ac, ad, bd, bc) faces c, d.
      std::array<int, 4> p{inside[0], inside[1], outside[0], outside[1]};
      if (!even_permutation(p)) std::swap(p[2], p[3]);
      const int a = p[0], b = p[1], cc = p[2], d = p[3];
      c.triangles = 2;
      c.corners[0] = {{{a, cc}, {a, d}, {b, d}}};
      c.corners[1] = {{{a, cc}, {b, d}, {b, cc}}};
    }
  }
  return cases;
}
inline constexpr std::array<TetCase, 16> kTetCases = make_tet_cases();

// The part of a cap triangle (corners counter-clockwise seen from outside)
// inside the region: in[m] whether corner m is inside, corner(m) its key,
// crossing(m, n) the key of the crossing on edge (m, n), the same key the
// tetrahedra use. Appends the keys of 0, 1 or 2 triangles; returns how many.
template <class Corner, class Crossing>
std::size_t clip_cap_triangle(const bool in[3], Corner corner, Crossing crossing, std::vector<uint64_t>& out) {
  const int count = int(in[0]) + int(in[1]) + int(in[2]);
  if (count == 0) return 0;
  if (count == 3) {
    out.insert(out.end(), {corner(0), corner(1), corner(2)});
    return 1;
  }
  // m0: the odd one out (inside alone, or outside alone).
  int m0 = 0;
  for (int m = 0; m < 3; ++m)
    if (in[m] == (count == 1)) m0 = m;
  const int m1 = (m0 + 1) % 3, m2 = (m0 + 2) % 3;
  if (count == 1) {
    out.insert(out.end(), {corner(m0), crossing(m0, m1), crossing(m2, m0)});
    return 1;
  }
  // m0 outside: the quad (m1, m2, crossing m2-m0, crossing m0-m1).
  out.insert(out.end(), {corner(m1), corner(m2), crossing(m2, m0)});
  out.insert(out.end(), {corner(m1), crossing(m2, m0), crossing(m0, m1)});
  return 2;
}

}  // namespace surfvol::detail
