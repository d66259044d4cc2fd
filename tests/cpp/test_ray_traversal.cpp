// The ray casters' shared internals (native/src/volume/ray_traversal.h):
// the bricked min-max structure and the box of cells a frame's rays are
// clipped to, against brute force over the cells.
#include <gtest/gtest.h>

#include <random>

#include "volume/ray_traversal.h"

using namespace surfvol;

namespace {

// Random cell ranges on a grid of n cells: most far from iso, a few clusters holding it.
struct RandomRanges {
  std::array<int, 3> n;
  std::vector<float> min, max;
  RandomRanges(std::array<int, 3> cells, unsigned seed, int clusters) : n(cells) {
    const std::size_t count = std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]);
    min.assign(count, 2.0f);
    max.assign(count, 3.0f);
    std::mt19937 rng(seed);
    for (int c = 0; c < clusters; ++c) {
      std::array<int, 3> at;
      for (int a = 0; a < 3; ++a) at[a] = std::uniform_int_distribution<int>(0, n[a] - 1)(rng);
      for (int d = 0; d < 4; ++d) {  // a short random walk of cells holding iso = 0.5
        const std::size_t i = std::size_t(at[0]) + std::size_t(n[0]) * (std::size_t(at[1]) + std::size_t(n[1]) * std::size_t(at[2]));
        min[i] = 0.0f;
        max[i] = 1.0f;
        const int a = std::uniform_int_distribution<int>(0, 2)(rng);
        at[a] = std::clamp(at[a] + (rng() % 2 ? 1 : -1), 0, n[a] - 1);
      }
    }
  }
  bool holds(int i, int j, int k, double iso) const {
    const std::size_t c = std::size_t(i) + std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(k));
    return min[c] <= iso && iso <= max[c];
  }
};

}  // namespace

TEST(RayTraversal, ActiveBoxIsTheBoxOfTheCellsThatHoldIso) {
  // Grids whose sizes are and are not multiples of the block edge; one to
  // many clusters, so that the box's faces fall inside blocks and on the grid's faces.
  int checked = 0;
  for (const std::array<int, 3> n : {std::array<int, 3>{16, 16, 16}, {17, 9, 30}, {5, 6, 7}, {33, 1, 12}})
    for (int clusters : {1, 2, 5, 40})
      for (unsigned seed = 1; seed <= 5; ++seed) {
        const RandomRanges r(n, seed, clusters);
        const detail::RangeBricks bricks = detail::range_bricks(n, r.min, r.max);
        for (double iso : {0.5, 2.5}) {  // 2.5: every cell
          std::array<int, 3> lo{n}, hi{-1, -1, -1};
          for (int k = 0; k < n[2]; ++k)
            for (int j = 0; j < n[1]; ++j)
              for (int i = 0; i < n[0]; ++i) {
                if (!r.holds(i, j, k, iso)) continue;
                const int c[3] = {i, j, k};
                for (int a = 0; a < 3; ++a) {
                  lo[a] = std::min(lo[a], c[a]);
                  hi[a] = std::max(hi[a], c[a] + 1);
                }
              }
          const detail::GridBox box = detail::active_box(bricks, iso);
          for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(box.lo[a], double(lo[a])) << "axis " << a << " seed " << seed << " clusters " << clusters;
            EXPECT_EQ(box.hi[a], double(hi[a])) << "axis " << a << " seed " << seed << " clusters " << clusters;
          }
          ++checked;
        }
        // No cell holds iso: an empty box.
        const detail::GridBox none = detail::active_box(bricks, 5.0);
        EXPECT_GT(none.lo[0], none.hi[0]);
      }
  EXPECT_EQ(checked, 4 * 4 * 5 * 2);
}
