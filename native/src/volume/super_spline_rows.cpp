// The quadratic super spline coefficients (thesis Section 8.3) of a whole row
// of cubes: the bulk path behind min-max structures, iso-surface extraction
// and the ≥ 20 million cubes per second target.
//
// Along a row of cubes (fixed j, k) the partial sums of the stencil are
// shared: cube i+1's lower corners are cube i's upper corners, and the
// pairs along y and z of a sample column serve three cubes. So the row is
// done in three sweeps over arrays, each a plain vectorisable loop:
//   A  per sample column: pairs along z, then along y (the canonical order
//      of super_spline_kernel.h, so results are bit-identical to the
//      per-cube path);
//   B  per corner column: the pairs along x, scaled: a_v, and a_e along y, z;
//   C  per cube, 4 cubes per step in SIMD lanes: the other 45 coefficients
//      by cube_coefficients_from_nodal, the same code as the per-cube path.
// coefficient_ranges (the min-max structure) consumes the rows.
// The row function is compiled twice (AVX2 and baseline x86-64) and picked
// at load time; neither clone uses FMA, so both give the same doubles.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <cstring>
#include <string>
#include <vector>

#include "common/parallel.h"
#include "surfvol/errors.h"
#include "surfvol/super_spline.h"
#include "volume/ray_traversal.h"
#include "volume/super_spline_kernel.h"

namespace surfvol {
namespace {

using Lanes = double __attribute__((vector_size(32)));
constexpr int kLanes = 4;

// Sweep arrays, each n + 2 long (sample columns 0 .. n+1; corner column V
// lies between sample columns V and V+1, cube i between corner columns i, i+1).
struct RowSweeps {
  double* ex[2][2];    // a_e along x, by sample column: [bit y][bit z]
  double* ey[2];       // a_e along y, by corner column: [bit z]
  double* ez[2];       // a_e along z, by corner column: [bit y]
  double* vert[2][2];  // a_v, by corner column: [bit y][bit z]
  double* pz1[2];      // sweep A scratch: pairs along z at y offset 0
  double* py0[2];      // pairs along y at z offset 0
};

// Sweeps A and B into the scratch arrays (16 x (n + 2) doubles).
[[gnu::always_inline]] inline RowSweeps row_sweeps(const float* const rows[9], int n, double* scratch) {
  const std::size_t len = std::size_t(n) + 2;
  RowSweeps w;
  double* next = scratch;
  auto take = [&] {
    double* p = next;
    next += len;
    return p;
  };
  for (auto& a : w.ex) for (auto& b : a) b = take();
  for (auto& a : w.vert) for (auto& b : a) b = take();
  for (auto& a : w.ey) a = take();
  for (auto& a : w.ez) a = take();
  for (auto& a : w.pz1) a = take();
  for (auto& a : w.py0) a = take();
  // r(y, z)[X]: the sample at y offset y-1, z offset z-1 in sample column X.
  auto r = [&](int y, int z) { return rows[y + 3 * z]; };

  // A: pairs along z, then y (pyz is stored as a_e along x, scaled below).
  double* pyz[2][2] = {{w.ex[0][0], w.ex[0][1]}, {w.ex[1][0], w.ex[1][1]}};
  for (int hz = 0; hz < 2; ++hz) {
    const float *z0[3] = {r(0, hz), r(1, hz), r(2, hz)}, *z1[3] = {r(0, hz + 1), r(1, hz + 1), r(2, hz + 1)};
    double *p00 = pyz[0][hz], *p10 = pyz[1][hz], *mid = w.pz1[hz];
    for (std::size_t X = 0; X < len; ++X) {
      const double a = double(z0[0][X]) + double(z1[0][X]);  // pz at y offset -1
      const double b = double(z0[1][X]) + double(z1[1][X]);  // pz at y offset  0
      const double c = double(z0[2][X]) + double(z1[2][X]);  // pz at y offset +1
      p00[X] = a + b;
      p10[X] = b + c;
      mid[X] = b;
    }
  }
  for (int hy = 0; hy < 2; ++hy) {
    const float *lo = r(hy, 1), *hi = r(hy + 1, 1);
    double* p = w.py0[hy];
    for (std::size_t X = 0; X < len; ++X) p[X] = double(lo[X]) + double(hi[X]);
  }
  // B: pairs along x per corner column, and the scaling of (8.1), (8.2).
  for (int by = 0; by < 2; ++by)
    for (int bz = 0; bz < 2; ++bz) {
      const double* p = pyz[by][bz];
      double* v = w.vert[by][bz];
      for (std::size_t V = 0; V + 1 < len; ++V) v[V] = 0.125 * (p[V] + p[V + 1]);
    }
  for (int b = 0; b < 2; ++b) {
    const double *y = w.pz1[b], *z = w.py0[b];
    double *ey = w.ey[b], *ez = w.ez[b];
    for (std::size_t V = 0; V + 1 < len; ++V) {
      ey[V] = 0.25 * (y[V] + y[V + 1]);
      ez[V] = 0.25 * (z[V] + z[V + 1]);
    }
  }
  for (int by = 0; by < 2; ++by)
    for (int bz = 0; bz < 2; ++bz) {
      double* e = w.ex[by][bz];  // in place: pyz -> a_e along x
      for (std::size_t X = 0; X < len; ++X) e[X] = 0.25 * e[X];
    }
  return w;
}

// Sweep C: consume(i, nodal) for every cube i of the row, with
// NodalCoefficients<Lanes> for kLanes cubes i .. i+3 at a time, then
// NodalCoefficients<double> for the rest.
template <class Consume>
[[gnu::always_inline]] inline void for_each_cube(const RowSweeps& w, int n, const Consume& consume) {
  // load(dst, p) reads one value (or kLanes consecutive values) at p.
  auto nodal_at = [&](auto& nc, std::size_t i, auto load) {
    for (int b1 = 0; b1 < 2; ++b1)
      for (int b2 = 0; b2 < 2; ++b2) {
        load(nc.edge[0][b1][b2], w.ex[b1][b2] + i + 1);  // the cube's own sample column
        load(nc.edge[1][b1][b2], w.ey[b2] + i + std::size_t(b1));
        load(nc.edge[2][b1][b2], w.ez[b2] + i + std::size_t(b1));
      }
    for (int c = 0; c < 8; ++c) load(nc.vertex[c], w.vert[(c >> 1) & 1][c >> 2] + i + std::size_t(c & 1));
  };
  std::size_t i = 0;
  for (; i + kLanes <= std::size_t(n); i += kLanes) {
    detail::NodalCoefficients<Lanes> nc;
    nodal_at(nc, i, [](Lanes& v, const double* p) { std::memcpy(&v, p, sizeof v); });
    consume(i, nc);
  }
  for (; i < std::size_t(n); ++i) {
    detail::NodalCoefficients<double> nc;
    nodal_at(nc, i, [](double& v, const double* p) { v = *p; });
    consume(i, nc);
  }
}

// The row functions are compiled for AVX2 and for baseline x86-64; the
// helpers above are forced inline so that they are compiled into each clone.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SURFVOL_ROW_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SURFVOL_ROW_CLONES
#endif

// All 65 coefficients of the row into out[c * stride + i].
SURFVOL_ROW_CLONES
void super_spline_row(const float* const rows[9], int n, double* out, std::size_t stride, double* scratch) {
  const RowSweeps w = row_sweeps(rows, n, scratch);
  for_each_cube(w, n, [&]<class T>(std::size_t i, const detail::NodalCoefficients<T>& nc) {
    detail::cube_coefficients_from_nodal<T>(nc, [&](int c, const T& v) {
      std::memcpy(out + std::size_t(c) * stride + i, &v, sizeof v);
    });
  });
}

// Per cube the least and the largest of its 65 coefficients, kept in
// registers (no coefficient reaches memory).
SURFVOL_ROW_CLONES
void super_spline_row_ranges(const float* const rows[9], int n, double* lo, double* hi, double* scratch) {
  const RowSweeps w = row_sweeps(rows, n, scratch);
  for_each_cube(w, n, [&]<class T>(std::size_t i, const detail::NodalCoefficients<T>& nc) {
    T least = nc.vertex[0], largest = nc.vertex[0];
    detail::cube_coefficients_from_nodal<T>(nc, [&](int, const T& v) {
      least = v < least ? v : least;
      largest = v > largest ? v : largest;
    });
    std::memcpy(lo + i, &least, sizeof least);
    std::memcpy(hi + i, &largest, sizeof largest);
  });
}

#undef SURFVOL_ROW_CLONES

}  // namespace

void SuperSpline::row_coefficients(int j, int k, double* out, std::size_t stride) const {
  if (stride < std::size_t(cubes_[0]))
    throw InvalidInput("row_coefficients: stride " + std::to_string(stride) + " is shorter than the row (" +
                       std::to_string(cubes_[0]) + " cubes)");
  const float* rows[9];
  sample_rows(j, k, rows);
  // Per-thread sweep arrays, grown once: no allocation per row or cube.
  thread_local std::vector<double> scratch;
  scratch.resize(std::max(scratch.size(), 16 * (std::size_t(cubes_[0]) + 2)));
  super_spline_row(rows, cubes_[0], out, stride, scratch.data());
}

void SuperSpline::row_ranges(int j, int k, double* lo, double* hi) const {
  const float* rows[9];
  sample_rows(j, k, rows);
  thread_local std::vector<double> scratch;
  scratch.resize(std::max(scratch.size(), 16 * (std::size_t(cubes_[0]) + 2)));
  super_spline_row_ranges(rows, cubes_[0], lo, hi, scratch.data());
}

void SuperSpline::row_sample_ranges(int j, int k, double* lo, double* hi) const {
  const float* rows[9];
  sample_rows(j, k, rows);
  // Separable: the range of the nine samples at each column, then of three columns.
  thread_local std::vector<float> column_lo, column_hi;
  const std::size_t columns = dims_[0];
  column_lo.resize(columns);
  column_hi.resize(columns);
  for (std::size_t x = 0; x < columns; ++x) {
    float l = rows[0][x], h = rows[0][x];
    for (int r = 1; r < 9; ++r) {
      l = std::min(l, rows[r][x]);
      h = std::max(h, rows[r][x]);
    }
    column_lo[x] = l;
    column_hi[x] = h;
  }
  for (int i = 0; i < cubes_[0]; ++i) {
    const std::size_t x = std::size_t(i);
    lo[i] = std::min({column_lo[x], column_lo[x + 1], column_lo[x + 2]});
    hi[i] = std::max({column_hi[x], column_hi[x + 1], column_hi[x + 2]});
  }
}

void SuperSpline::sample_rows(int j, int k, const float* rows[9]) const {
  if (j < 0 || k < 0 || j >= cubes_[1] || k >= cubes_[2])
    throw InvalidInput("row (" + std::to_string(j) + ", " + std::to_string(k) + ") is outside the " +
                       std::to_string(cubes_[1]) + " x " + std::to_string(cubes_[2]) + " rows of cubes");
  // The nine sample rows around the row of cubes, from sample column 0 (the
  // ghost column left of cube 0).
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      rows[y + 3 * z] = data_.data() + dims_[0] * (std::size_t(j + y) + dims_[1] * std::size_t(k + z));
}

}  // namespace surfvol

namespace surfvol {

std::size_t row_buffer_stride(int cubes_per_row) {
  // A multiple of 4 (whole SIMD steps) that is 8 more than a multiple of 8:
  // consecutive coefficient rows then start in different cache sets.
  return (std::size_t(std::max(cubes_per_row, 1)) + 7) / 8 * 8 + 8;
}

void cube_float_ranges(const SuperSpline& spline, int j, int k, float* lo, float* hi) {
  const std::size_t n = std::size_t(spline.num_cubes()[0]);
  thread_local std::vector<double> lo_exact, hi_exact;
  lo_exact.resize(n);
  hi_exact.resize(n);
  spline.row_ranges(j, k, lo_exact.data(), hi_exact.data());
  for (std::size_t i = 0; i < n; ++i) {
    lo[i] = detail::float_at_most(lo_exact[i]);
    hi[i] = -detail::float_at_most(-hi_exact[i]);
  }
}

CubeRanges coefficient_ranges(const SuperSpline& spline, int threads, const ProgressCallback& progress) {
  const auto n = spline.num_cubes();
  CubeRanges r;
  r.cubes = n;
  const std::size_t count = std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]);
  r.min.resize(count);
  r.max.resize(count);
  detail::parallel_for(
      std::size_t(n[1]) * std::size_t(n[2]), threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t jk = begin; jk < end; ++jk)
          cube_float_ranges(spline, int(jk % std::size_t(n[1])), int(jk / std::size_t(n[1])),
                            r.min.data() + jk * std::size_t(n[0]), r.max.data() + jk * std::size_t(n[0]));
      },
      progress);
  return r;
}

}  // namespace surfvol
