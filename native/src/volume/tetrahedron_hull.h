// Internal: the convex hull test of the 24 tetrahedra of a super spline cube
// against an iso-value (thesis Section 8.5), for all 24 from one 64-bit mask
// and then one AND per tetrahedron. Every tetrahedron of the type-6
// partition has the cube centre (coefficient 64) as a vertex, so its 10
// coefficients lie on both sides of iso (min <= iso <= max: the piece may
// hold iso) exactly when one of its other 9 is not strictly on the centre's
// side.
#pragma once
#include <array>
#include <cstdint>
// x86-64 with GCC: the SSE2 and AVX-512 paths below.
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define SURFVOL_HULL_X86 1
#endif

#include "surfvol/type6_partition.h"

namespace surfvol::detail {

// The centre is the last coefficient, so the others fit bits 0..63.
static_assert(type6::q2::centre() == 64 && type6::q2::kCoefficientsPerCube == 65);

// Each tetrahedron's coefficients other than the centre as bits 0..63.
constexpr std::array<uint64_t, type6::kTetrahedraPerCube> make_tetrahedron_masks() {
  std::array<uint64_t, type6::kTetrahedraPerCube> masks{};
  for (int t = 0; t < type6::kTetrahedraPerCube; ++t)
    for (uint8_t q : type6::q2::kTetrahedronCoefficients[std::size_t(t)])
      if (q != type6::q2::centre()) masks[std::size_t(t)] |= uint64_t(1) << q;
  return masks;
}
inline constexpr std::array<uint64_t, type6::kTetrahedraPerCube> kTetrahedronMasks = make_tetrahedron_masks();

// Of the 65 coefficients a of a cube, which of 0..63 are not strictly on the
// side of iso where a[64] is: a[q] <= iso if a[64] > iso, a[q] >= iso if
// a[64] < iso; all of them if a[64] == iso (every tetrahedron holds iso).
// Portable: one comparison per coefficient.
inline uint64_t off_centre_side_portable(const double* a, double iso) {
  const double centre = a[type6::q2::centre()];
  if (centre == iso) return ~uint64_t(0);
  const bool above = centre > iso;
  uint64_t m = 0;
  for (int q = 0; q < 64; ++q) m |= uint64_t(above ? a[q] <= iso : a[q] >= iso) << q;
  return m;
}

#ifdef SURFVOL_HULL_X86
// Two comparisons per instruction (every x86-64 has SSE2): 64 comparisons
// cost about as much as testing one tetrahedron by its minimum and maximum.
inline uint64_t off_centre_side_sse2(const double* a, double iso) {
  const double centre = a[type6::q2::centre()];
  if (centre == iso) return ~uint64_t(0);
  const bool above = centre > iso;
  const __m128d v = _mm_set1_pd(iso);
  uint64_t m = 0;
  for (int q = 0; q < 64; q += 2) {
    const __m128d pair = _mm_loadu_pd(a + q);
    m |= uint64_t(_mm_movemask_pd(above ? _mm_cmple_pd(pair, v) : _mm_cmpge_pd(pair, v))) << q;
  }
  return m;
}

// Eight comparisons per instruction, straight into mask bits: a third of the
// SSE2 path's time, on every cache fill of the ray caster (about 1.5 % of a
// 256^3 frame). Not inlined: the caller is compiled for baseline x86-64.
[[gnu::target("avx512f"), gnu::noinline]] inline uint64_t off_centre_side_avx512(const double* a, double iso) {
  const double centre = a[type6::q2::centre()];
  if (centre == iso) return ~uint64_t(0);
  const __m512d v = _mm512_set1_pd(iso);
  uint64_t m = 0;
  if (centre > iso) {
    for (int q = 0; q < 64; q += 8) m |= uint64_t(_mm512_cmp_pd_mask(_mm512_loadu_pd(a + q), v, _CMP_LE_OQ)) << q;
  } else {
    for (int q = 0; q < 64; q += 8) m |= uint64_t(_mm512_cmp_pd_mask(_mm512_loadu_pd(a + q), v, _CMP_GE_OQ)) << q;
  }
  return m;
}

// Whether this CPU (and its operating system) runs AVX-512F code.
inline const bool kCpuHasAvx512 = [] {
  __builtin_cpu_init();  // this may run in a static constructor, before libgcc's own
  return bool(__builtin_cpu_supports("avx512f"));
}();
#endif

// off_centre_side_portable by the fastest path this CPU has.
inline uint64_t off_centre_side(const double* a, double iso) {
#ifdef SURFVOL_HULL_X86
  return kCpuHasAvx512 ? off_centre_side_avx512(a, iso) : off_centre_side_sse2(a, iso);
#else
  return off_centre_side_portable(a, iso);
#endif
}

// Whether tetrahedron t passes the convex hull test, given off_centre_side.
inline bool hull_holds_iso(uint64_t off_side, int t) { return off_side & kTetrahedronMasks[std::size_t(t)]; }

}  // namespace surfvol::detail
