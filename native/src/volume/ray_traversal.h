// Internal: what the ray casters share: clipping to the grid box, 3-d DDA
// over cells (Amanatides & Woo 1987), a block level of the min-max
// structure, and the image loop with camera rays and Phong shading.
#pragma once
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "surfvol/raycast.h"

// The ray casters' cast_in functions are compiled for AVX-512 (x86-64-v4),
// for AVX2 with FMA and BMI (x86-64-v3) and for baseline x86-64, and the
// CPU picks one when the library loads. All casters get the same clones, so
// that their comparison stays fair; their traversal and cell work are inlined
// into each clone (SURFVOL_INLINE). Measured 2026-12-24 (docs/volume.md,
// ninth round): the spline caster's frames are 6-9 % faster from the
// x86-64-v4 clone than from a baseline build, the trilinear's within +-2 %.
// Results may differ between clones by rounding (FMA contraction).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SURFVOL_RAY_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SURFVOL_RAY_CLONES
#endif
// Forces a function or lambda into its caller, so that it is compiled into
// each of the caller's clones: GCC keeps the larger ones out of line
// otherwise, as baseline code.
#define SURFVOL_INLINE __attribute__((always_inline))

namespace surfvol::detail {

// Cells per block edge of the coarse min-max level: 4 (measured, 2026-12-13:
// 4^3 blocks made both casters' frames of 64^3 volumes 5-7 % faster than
// 8^3 and those of 256^3 as fast; 2^3 and 16^3 were slower).
constexpr int kRayBlockBits = 2;
constexpr int kRayBlock = 1 << kRayBlockBits;
constexpr int kBrickCells = kRayBlock * kRayBlock * kRayBlock;

// The whole grid of n cells as a box.
inline GridBox whole_grid(const std::array<int, 3>& n) {
  return {{0, 0, 0}, {double(n[0]), double(n[1]), double(n[2])}};
}

// [t_in, t_out] of g0 + t gd inside the box (grid units), intersected with
// the given interval; false if empty or not finite.
SURFVOL_INLINE inline bool clip_to_box(const double g0[3], const double gd[3], const GridBox& box, double& t_in,
                                       double& t_out) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(g0[a]) || !std::isfinite(gd[a]) || box.lo[a] > box.hi[a]) return false;
    if (gd[a] == 0) {
      if (g0[a] < box.lo[a] || g0[a] > box.hi[a]) return false;
      continue;
    }
    double t1 = (box.lo[a] - g0[a]) / gd[a], t2 = (box.hi[a] - g0[a]) / gd[a];
    if (t1 > t2) std::swap(t1, t2);
    t_in = std::max(t_in, t1);
    t_out = std::min(t_out, t2);
  }
  return t_in <= t_out;
}

// origin + t direction in the grid units of a grid whose cell (0, 0, 0)
// starts at lo, with spacing h: g0 + t gd, clipped to the box and to
// [0, t_max] as [t_in, t_out]; false if it misses the box.
SURFVOL_INLINE inline bool ray_in_grid(const Vec3& origin, const Vec3& direction, const Vec3& lo, const Vec3& h,
                                       const GridBox& box, double t_max, double g0[3], double gd[3], double& t_in,
                                       double& t_out) {
  for (int a = 0; a < 3; ++a) {
    g0[a] = (origin[a] - lo[a]) / h[a];
    gd[a] = direction[a] / h[a];
  }
  t_in = 0;
  t_out = t_max;
  return clip_to_box(g0, gd, box, t_in, t_out);
}

// 3-d DDA over cells of edge `cell` (grid units) along g0 + t gd, t in
// [t_in, t_out]: visit(cell index, t_a, t_b) in ray order; a true return stops it.
template <class Visit>
SURFVOL_INLINE inline bool traverse(const double g0[3], const double gd[3], double t_in, double t_out, int cell,
                                    const std::array<int, 3>& count, const Visit& visit) {
  int idx[3], step[3];
  double t_next[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    const double p = (g0[a] + t_in * gd[a]) / cell;
    int i = int(std::floor(p));
    if (gd[a] < 0 && p == double(i)) --i;  // on a boundary, moving down: the lower cell
    idx[a] = std::clamp(i, 0, count[a] - 1);
    step[a] = gd[a] > 0 ? 1 : -1;
    if (gd[a] == 0) {
      t_next[a] = std::numeric_limits<double>::infinity();
      t_delta[a] = std::numeric_limits<double>::infinity();
    } else {
      const double boundary = double(idx[a] + (gd[a] > 0 ? 1 : 0)) * cell;
      t_next[a] = (boundary - g0[a]) / gd[a];
      t_delta[a] = cell / std::abs(gd[a]);
    }
  }
  double t = t_in;
  while (true) {
    const int axis = t_next[0] <= t_next[1] && t_next[0] <= t_next[2] ? 0 : t_next[1] <= t_next[2] ? 1 : 2;
    const double t_b = std::min(t_next[axis], t_out);
    if (t_b >= t && visit(idx, t, t_b)) return true;
    if (t_b >= t_out) return false;
    t = t_b;
    idx[axis] += step[axis];
    if (idx[axis] < 0 || idx[axis] >= count[axis]) return false;
    t_next[axis] += t_delta[axis];
  }
}

// The largest float <= x, for finite x: a float range built from these (and
// -float_at_most(-x) above) still contains every double it was made from.
// One ulp step down is one step of the bit pattern.
inline float float_at_most(double x) {
  const float f = float(x);
  if (double(f) <= x) return f;
  if (f == 0) return -std::numeric_limits<float>::denorm_min();
  const uint32_t bits = std::bit_cast<uint32_t>(f);
  return std::bit_cast<float>(f > 0 ? bits - 1 : bits + 1);
}

// Whether a [min, max] range of the min-max structure holds iso.
inline bool range_holds(const std::array<float, 2>& range, double iso) {
  return double(range[0]) <= iso && iso <= double(range[1]);
}

// The index of block (bx, by, bz) in RangeBricks::block.
inline std::size_t block_index(const RangeBricks& r, std::size_t bx, std::size_t by, std::size_t bz) {
  return bx + std::size_t(r.blocks[0]) * (by + std::size_t(r.blocks[1]) * bz);
}

// The position of cell (i, j, k) in its block's brick of RangeBricks::cell
// (x fastest; only the low kRayBlockBits bits of each index count).
inline std::size_t cell_in_brick(int i, int j, int k) {
  constexpr int m = kRayBlock - 1;
  return std::size_t((i & m) | (j & m) << kRayBlockBits | (k & m) << (2 * kRayBlockBits));
}

// A row of the cell ranges a min-max structure is built from: row(j, k, lo,
// hi) writes the least and largest value of cells (i, j, k), i < cells[0],
// to lo[i] and hi[i]. Called from several threads at once.
using RangeRow = std::function<void(int j, int k, float* lo, float* hi)>;

// The min-max structure of cells whose ranges `row` gives, built in parallel
// (threads = 0: all cores) over rows of blocks, which own disjoint bricks.
RangeBricks range_bricks(const std::array<int, 3>& cells, int threads, const RangeRow& row);

// The two-level DDA over the cells of r along g0 + t gd, t in [t_in, t_out]
// (grid units): blocks, and cells inside the blocks, whose range contains
// iso (all of them if !skip). visit(cell index, t_a, t_b) in ray order; a
// true return stops it.
template <class Visit>
SURFVOL_INLINE inline void traverse_ranges(const double g0[3], const double gd[3], double t_in, double t_out,
                                           const RangeBricks& r, double iso, bool skip, const Visit& visit) {
  traverse(g0, gd, t_in, t_out, kRayBlock, r.blocks, [&](const int* b, double tb_a, double tb_b) SURFVOL_INLINE {
    const std::size_t block = block_index(r, std::size_t(b[0]), std::size_t(b[1]), std::size_t(b[2]));
    if (skip && !range_holds(r.block[block], iso)) return false;
    const std::array<float, 2>* brick = r.cell.data() + block * std::size_t(kBrickCells);
    return traverse(g0, gd, tb_a, tb_b, 1, r.cells, [&](const int* c, double t_a, double t_b) SURFVOL_INLINE {
      if (skip && !range_holds(brick[cell_in_brick(c[0], c[1], c[2])], iso)) return false;
      return visit(c, t_a, t_b);
    });
  });
}

// The min-max structure of a model whose values in a cell lie between its 8
// corner samples (model.num_cells(), model.sample_row(j, k): samples (., j, k)):
// exact for the trilinear model and linear on Δ (samples are floats, so the
// float range is exact). Each row of cells takes the least and largest of its
// four sample rows per sample column, then of two neighbouring columns.
template <class Model>
RangeBricks corner_range_bricks(const Model& model, int threads) {
  const auto cells = model.num_cells();
  return range_bricks(cells, threads, [&](int j, int k, float* lo, float* hi) {
    const float* rows[4] = {model.sample_row(j, k), model.sample_row(j + 1, k), model.sample_row(j, k + 1),
                            model.sample_row(j + 1, k + 1)};
    float column_lo = 0, column_hi = 0;  // of sample column i - 1
    for (int i = 0; i <= cells[0]; ++i) {
      float l = rows[0][i], h = l;
      for (int r = 1; r < 4; ++r) {
        l = std::min(l, rows[r][i]);
        h = std::max(h, rows[r][i]);
      }
      if (i > 0) {
        lo[i - 1] = std::min(column_lo, l);
        hi[i - 1] = std::max(column_hi, h);
      }
      column_lo = l;
      column_hi = h;
    }
  });
}

// The smallest box of cells that holds every cell whose range contains iso:
// no cell outside it can hold iso, so a frame's rays can start and stop at
// it. Empty if no cell holds iso.
GridBox active_box(const RangeBricks& r, double iso);

// The image loop of RaycastOptions with cast(eye, unit direction) into img
// (its arrays' memory reused where it suffices); throws InvalidInput for a
// bad camera or iso-value.
void render_image(const RaycastOptions& options, const std::function<RayHit(const Vec3&, const Vec3&)>& cast,
                  RaycastImage& img);

// A ray caster's render: its rays start and stop at the box of the cells of
// r that may hold iso (the image is the same), cast by
// cast_in(eye, direction, iso, skip, t_max, box).
template <class CastIn>
void render_in_active_box(const RangeBricks& r, const RaycastOptions& o, const CastIn& cast_in, RaycastImage& img) {
  const GridBox box = o.skip_empty_space ? active_box(r, o.iso) : whole_grid(r.cells);
  render_image(
      o,
      [&](const Vec3& eye, const Vec3& dir) {
        return cast_in(eye, dir, o.iso, o.skip_empty_space, std::numeric_limits<double>::infinity(), box);
      },
      img);
}

}  // namespace surfvol::detail
