// The ray casters' shared internals (native/src/volume/ray_traversal.h):
// the bricked min-max structure and the box of cells a frame's rays are
// clipped to, against brute force over the cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "surfvol/linear_type6.h"
#include "surfvol/trilinear.h"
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
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(k));
  }
  bool holds(int i, int j, int k, double iso) const { return min[index(i, j, k)] <= iso && iso <= max[index(i, j, k)]; }
  // The min-max structure of these ranges, built by `threads` threads.
  detail::RangeBricks bricks(int threads) const {
    return detail::range_bricks(n, threads, [&](int j, int k, float* lo, float* hi) {
      std::copy_n(min.data() + index(0, j, k), n[0], lo);
      std::copy_n(max.data() + index(0, j, k), n[0], hi);
    });
  }
};

}  // namespace

TEST(RayTraversal, BricksHoldEveryCellsRangeAndBlocksTheirUnion) {
  // Built in parallel over rows of blocks: the same structure from 1 and 2
  // threads, on sizes that do and do not fill the last blocks, with random
  // ranges in every cell.
  for (const std::array<int, 3> n : {std::array<int, 3>{16, 16, 16}, {17, 9, 30}, {5, 6, 7}, {33, 1, 12}}) {
    RandomRanges r(n, 7, 0);
    std::mt19937 rng(11);
    for (std::size_t c = 0; c < r.min.size(); ++c) {
      r.min[c] = std::uniform_real_distribution<float>(-1, 1)(rng);
      r.max[c] = r.min[c] + std::uniform_real_distribution<float>(0, 1)(rng);
    }
    for (int threads : {1, 2}) {
      const detail::RangeBricks b = r.bricks(threads);
      ASSERT_EQ(b.cells, n);
      constexpr float inf = std::numeric_limits<float>::infinity();
      for (int bz = 0; bz < b.blocks[2]; ++bz)
        for (int by = 0; by < b.blocks[1]; ++by)
          for (int bx = 0; bx < b.blocks[0]; ++bx) {
            const std::size_t block = detail::block_index(b, std::size_t(bx), std::size_t(by), std::size_t(bz));
            std::array<float, 2> expected_block{inf, -inf};
            for (int dz = 0; dz < detail::kRayBlock; ++dz)
              for (int dy = 0; dy < detail::kRayBlock; ++dy)
                for (int dx = 0; dx < detail::kRayBlock; ++dx) {
                  const int i = bx * detail::kRayBlock + dx, j = by * detail::kRayBlock + dy,
                            k = bz * detail::kRayBlock + dz;
                  const bool inside = i < n[0] && j < n[1] && k < n[2];
                  const std::array<float, 2> expected =
                      inside ? std::array<float, 2>{r.min[r.index(i, j, k)], r.max[r.index(i, j, k)]}
                             : std::array<float, 2>{inf, -inf};  // past the grid's end: empty
                  EXPECT_EQ(b.cell[block * detail::kBrickCells + detail::cell_in_brick(i, j, k)], expected)
                      << i << " " << j << " " << k << ", " << threads << " threads";
                  expected_block = {std::min(expected_block[0], expected[0]), std::max(expected_block[1], expected[1])};
                }
            EXPECT_EQ(b.block[block], expected_block) << bx << " " << by << " " << bz << ", " << threads << " threads";
          }
    }
  }
}

TEST(RayTraversal, ActiveBoxIsTheBoxOfTheCellsThatHoldIso) {
  // Grids whose sizes are and are not multiples of the block edge; one to
  // many clusters, so that the box's faces fall inside blocks and on the grid's faces.
  int checked = 0;
  for (const std::array<int, 3> n : {std::array<int, 3>{16, 16, 16}, {17, 9, 30}, {5, 6, 7}, {33, 1, 12}})
    for (int clusters : {1, 2, 5, 40})
      for (unsigned seed = 1; seed <= 5; ++seed) {
        const RandomRanges r(n, seed, clusters);
        const detail::RangeBricks bricks = r.bricks(2);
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

namespace {

// corner_range_bricks(model) against each cell's 8 corner samples.
template <class Model>
void expect_corner_ranges(const Model& model) {
  const auto n = model.num_cells();
  for (int threads : {1, 2}) {
    const detail::RangeBricks b = detail::corner_range_bricks(model, threads);
    ASSERT_EQ(b.cells, n);
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const auto v = model.cell_corners(i, j, k);
          const std::array<float, 2> expected{float(*std::min_element(v.begin(), v.end())),
                                              float(*std::max_element(v.begin(), v.end()))};
          const std::size_t block =
              detail::block_index(b, std::size_t(i / detail::kRayBlock), std::size_t(j / detail::kRayBlock),
                                  std::size_t(k / detail::kRayBlock));
          ASSERT_EQ(b.cell[block * detail::kBrickCells + detail::cell_in_brick(i, j, k)], expected)
              << i << " " << j << " " << k << ", " << threads << " threads";
        }
  }
}

}  // namespace

TEST(RayTraversal, CornerRangesAreTheLeastAndLargestOfEachCellsEightSamples) {
  Volume v;
  v.dims = {11, 6, 9};
  v.values.resize(v.num_samples());
  std::mt19937 rng(5);
  for (float& x : v.values) x = std::uniform_real_distribution<float>(-3, 3)(rng);
  expect_corner_ranges(Trilinear(v));
  expect_corner_ranges(LinearType6(v));
}
