// The convex hull test of the super spline ray caster's tetrahedra
// (native/src/volume/tetrahedron_hull.h) against min <= iso <= max over each
// tetrahedron's 10 coefficients.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <random>

#include "volume/tetrahedron_hull.h"

using namespace surfvol;

TEST(TetrahedronHull, EveryTetrahedronHasTheCentreAndNineOthers) {
  for (int t = 0; t < type6::kTetrahedraPerCube; ++t) {
    const auto& q = type6::q2::kTetrahedronCoefficients[std::size_t(t)];
    EXPECT_EQ(std::count(q.begin(), q.end(), uint8_t(64)), 1) << "tetrahedron " << t;
    EXPECT_EQ(std::popcount(detail::kTetrahedronMasks[std::size_t(t)]), 9) << "tetrahedron " << t;
  }
}

// Whether off_side(a, iso) agrees with the minimum and maximum of every
// tetrahedron's coefficients, for coefficients and iso-values from a few
// small integers, so that ties (a coefficient, or the centre, equal to iso)
// are frequent.
void expect_agrees_with_minimum_and_maximum(uint64_t (*off_side)(const double*, double)) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(0, 4);
  int passed = 0, failed = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<double, 65> a;
    // Mostly one side of iso with a few coefficients across, the cases a
    // coarse test gets wrong.
    const int base = value(rng);
    for (double& x : a) x = base;
    const int across = std::uniform_int_distribution<int>(0, 3)(rng);
    for (int k = 0; k < across; ++k) a[std::size_t(std::uniform_int_distribution<int>(0, 64)(rng))] = value(rng);
    const double iso = 0.5 * std::uniform_int_distribution<int>(0, 8)(rng);
    const uint64_t off = off_side(a.data(), iso);
    for (int t = 0; t < type6::kTetrahedraPerCube; ++t) {
      double lo = a[64], hi = a[64];
      for (uint8_t q : type6::q2::kTetrahedronCoefficients[std::size_t(t)]) {
        lo = std::min(lo, a[q]);
        hi = std::max(hi, a[q]);
      }
      const bool expected = lo <= iso && iso <= hi;
      ASSERT_EQ(detail::hull_holds_iso(off, t), expected) << "trial " << trial << ", tetrahedron " << t << ", iso " << iso;
      (expected ? passed : failed) += 1;
    }
  }
  // Both outcomes, many times each.
  EXPECT_GT(passed, 50000);
  EXPECT_GT(failed, 50000);
}

TEST(TetrahedronHull, AgreesWithMinimumAndMaximum) {
  // The dispatching function, and the portable path it falls back to.
  expect_agrees_with_minimum_and_maximum(detail::off_centre_side);
  expect_agrees_with_minimum_and_maximum(detail::off_centre_side_portable);
}

#ifdef SURFVOL_HULL_X86
TEST(TetrahedronHull, X86PathsAgreeWithMinimumAndMaximum) {
  expect_agrees_with_minimum_and_maximum(detail::off_centre_side_sse2);
  if (!detail::kCpuHasAvx512) GTEST_SKIP() << "this CPU has no AVX-512F: its path is not tested here";
  expect_agrees_with_minimum_and_maximum(detail::off_centre_side_avx512);
}
#endif
