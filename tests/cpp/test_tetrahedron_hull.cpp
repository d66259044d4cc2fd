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

TEST(TetrahedronHull, AgreesWithMinimumAndMaximum) {
  // Coefficients and iso-values from a few small integers, so that ties
  // (a coefficient, or the centre, equal to iso) are frequent.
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
    const uint64_t off = detail::off_centre_side(a.data(), iso);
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
