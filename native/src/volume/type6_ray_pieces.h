// Internal: a ray through a cube of the type-6 partition Δ, cut into its
// pieces in the cube's tetrahedra (thesis 7.2, 8.5) — the machinery the ray
// casters of the models on Δ share (the super spline, linear on Δ).
#pragma once
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "surfvol/type6_partition.h"
#include "volume/ray_traversal.h"

namespace surfvol::detail {

// The six planes (7.11) of Δ as local-coordinate pairs (u, v, sign): u + sign v = 0.
inline constexpr int kType6Planes[6][3] = {{0, 1, 1}, {0, 1, -1}, {0, 2, 1}, {0, 2, -1}, {1, 2, 1}, {1, 2, -1}};

// What a ray's direction decides about its crossings with the six planes:
// their rates along the ray (inverted once per ray), which planes it moves
// up through and which it is parallel to.
struct Type6RayPlanes {
  double inverse_rate[6];
  int rising = 0, parallel = 0;  // plane-sign bits

  explicit Type6RayPlanes(const double gd[3]) {
    // The six divisions as one vector division (two lanes spare): once per
    // ray that meets a cube, and six scalar divisions cost about 2 % of a
    // small volume's frame.
    typedef double Lanes __attribute__((vector_size(64)));
    Lanes rate{1, 1, 1, 1, 1, 1, 1, 1};
    for (int p = 0; p < 6; ++p) rate[p] = gd[kType6Planes[p][0]] + kType6Planes[p][2] * gd[kType6Planes[p][1]];
    const Lanes inverse = 1 / rate;
    for (int p = 0; p < 6; ++p) {
      inverse_rate[p] = rate[p] != 0 ? inverse[p] : NAN;  // parallel to the plane: no crossing (NaN compares false)
      rising |= int(rate[p] > 0) << p;
      parallel |= int(rate[p] == 0) << p;
    }
  }
};

// The pieces of the ray origin_local + t gd (cube-local coordinates, centre
// 0) in [t_a, t_b], in ray order: piece(tet, s0, s1) for every piece with
// s1 > s0; tet is -1 for a sign pattern no tetrahedron has (crossings that
// rounding put out of order, a piece a few units in the last place long).
// Stops, and returns true, when piece does.
template <class Piece>
SURFVOL_INLINE inline bool for_each_type6_piece(const Type6RayPlanes& r, const Vec3& origin_local, double t_a,
                                                double t_b, const Piece& piece) {
  // cuts[1..6]: the six crossings, those outside (t_a, t_b) moved to t_b
  // (NaN, no crossing, too), sorted by a network of min/max pairs. Both
  // steps are branch-free: which planes a ray crosses in a cube, and in
  // which order, is unpredictable, and an insertion sort's mispredicted
  // branches cost more than the network's 24 min/max operations. Each
  // crossing carries its plane in the 3 lowest bits of its mantissa (it
  // moves by at most 7 units in the last place; t >= 0, so the bits sort
  // as the numbers do), so that the sorted list says which plane sign
  // flips where: every piece's tetrahedron follows from the one at t_a.
  double cuts[8];
  cuts[0] = t_a;
  int ahead = 0;  // planes crossed after t_a
  for (int p = 0; p < 6; ++p) {
    const double t =
        -(origin_local[kType6Planes[p][0]] + kType6Planes[p][2] * origin_local[kType6Planes[p][1]]) * r.inverse_rate[p];
    const bool after = t > t_a;
    ahead |= int(after) << p;
    // t (with p) if t > t_a, else t_b, by a bit mask: GCC turns `t > t_a ? t : t_b` into a branch.
    const uint64_t keep = uint64_t(0) - uint64_t(after);
    const uint64_t tagged = (std::bit_cast<uint64_t>(t) & ~uint64_t(7)) | uint64_t(p);
    const double after_entry = std::bit_cast<double>((tagged & keep) | (std::bit_cast<uint64_t>(t_b) & ~keep));
    cuts[p + 1] = std::min(t_b, after_entry);
  }
  // A 12-comparator network for six values: it sorts all 64 inputs of 0s
  // and 1s, hence every input (the 0-1 principle).
  constexpr int network[12][2] = {{1, 6}, {2, 4}, {3, 5}, {2, 3}, {4, 5}, {1, 4},
                                  {3, 6}, {1, 2}, {3, 4}, {5, 6}, {2, 3}, {4, 5}};
  for (const auto& [i, j] : network) {
    const double first = std::min(cuts[i], cuts[j]), second = std::max(cuts[i], cuts[j]);
    cuts[i] = first;
    cuts[j] = second;
  }
  cuts[7] = t_b;
  // The plane signs just after t_a (1: P >= 0), from the same crossings
  // as the list, so that the two agree whatever the rounding: a plane the
  // ray moves up through is behind it (P > 0) unless it is crossed ahead.
  // A plane parallel to the ray keeps its sign (>= 0 as locate_tetrahedron).
  int code = (ahead ^ r.rising) & ~r.parallel;
  if (r.parallel) {
    for (int p = 0; p < 6; ++p)
      if ((r.parallel >> p & 1) &&
          origin_local[kType6Planes[p][0]] + kType6Planes[p][2] * origin_local[kType6Planes[p][1]] >= 0)
        code |= 1 << p;
  }
  for (int s = 0; s < 7 && cuts[s] < t_b; ++s) {  // the moved crossings sort to the end
    const double s0 = cuts[s], s1 = cuts[s + 1];
    if (s > 0) code ^= 1 << (std::bit_cast<uint64_t>(s0) & 7);
    if (!(s1 > s0)) continue;
    if (piece(int(type6::detail::kLocationTable[std::size_t(code)]), s0, s1)) return true;
  }
  return false;
}

}  // namespace surfvol::detail
