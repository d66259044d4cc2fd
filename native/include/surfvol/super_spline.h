// Quadratic super spline reconstruction of gridded volume data (thesis
// Section 8.3; Rössl, Zeilfelder, Nürnberger, Seidel 2003/2004): a
// piecewise quadratic, C0 spline on the type-6 partition Δ whose 65
// Bernstein–Bézier coefficients per cube come from the 27 samples around the
// cube by repeated averaging, C1 on every plane through cube faces
// (Theorem 8.1), reproducing 1, x, y, z, xy, xz, yz exactly and x², y², z²
// up to the constant h²/4 (Theorem 8.3).
//
// Geometry. The samples are the cube centres: the cube of sample (i, j, k)
// is [i - 1/2, i + 1/2] x [j - 1/2, j + 1/2] x [k - 1/2, k + 1/2] in index
// space (scaled by the spacing, shifted by the origin in world space), the
// thesis' data points ((2i+1)/2 h, ...). Anisotropic spacing is an affine
// map of the thesis' uniform grid: every statement holds per axis with h
// the spacing of that axis.
#pragma once
#include <array>
#include <span>
#include <vector>

#include "surfvol/bernstein_bezier.h"
#include "surfvol/huge_page_allocator.h"
#include "surfvol/progress.h"
#include "surfvol/type6_partition.h"
#include "surfvol/volume.h"

namespace surfvol {

struct SuperSplineOptions {
  VolumeBoundary boundary = VolumeBoundary::Clamp;
};

// The 65 coefficients (numbered as in type6::q2) of the spline on one cube
// from the samples stencil[(x+1) + 3 (y+1) + 9 (z+1)] at offsets x, y, z in
// {-1, 0, 1} from the cube's own sample (stencil[13]).
void super_spline_cube_coefficients(std::span<const double, 27> stencil, std::span<double, 65> coefficients);

// The piece on tetrahedron t of a cube with coefficients a at cube-local
// coordinates (7.4-7.6): value, and gradient in world units for the given
// spacing. For callers that already hold a cube's coefficients.
bb::ValueGradient evaluate_cube_piece(std::span<const double, 65> a, int t, const Vec3& local, const Vec3& spacing);

// The gradient, in world units, of the piece on tetrahedron t from its
// derivatives along the tetrahedron's edges at a point ((7.5) and the chain
// rule of cube-local coordinates): for callers that already hold them.
Vec3 cube_piece_gradient(int t, const std::array<double, 3>& edge_derivatives, const Vec3& spacing);

class SuperSpline {
 public:
  // Throws InvalidInput for invalid volumes (see validate_volume; samples
  // must be finite) and grids too small for the boundary mode.
  explicit SuperSpline(const Volume& volume, const SuperSplineOptions& options = {});

  const std::array<int, 3>& num_cubes() const { return cubes_; }
  const Vec3& spacing() const { return spacing_; }
  VolumeBoundary boundary() const { return boundary_; }
  // The closed box covered by the cubes, in world coordinates.
  Vec3 domain_min() const;
  Vec3 domain_max() const;
  Vec3 cube_centre(int i, int j, int k) const;

  // The 65 coefficients of cube (i, j, k), 0 <= i < num_cubes()[0], ...
  void cube_coefficients(int i, int j, int k, std::span<double, 65> coefficients) const;

  // s at cube corner (i, j, k), 0 <= i <= num_cubes()[0], ... (the corner
  // between cubes i - 1 and i on each axis): its coefficient a_v (8.2), the
  // mean of the 8 samples around it, bit-identical to the a_v of every cube
  // that has the corner. Unchecked: for iso-surfaces on the grid of corners.
  double corner_value(int i, int j, int k) const;

  // Coefficients of the whole row of cubes (., j, k), structure of arrays:
  // coefficient c of cube i goes to out[c * stride + i]; stride >= num_cubes()[0].
  // The bulk path (about 4 ns per cube per core): what iso-surface
  // extraction and the benchmark use.
  void row_coefficients(int j, int k, double* out, std::size_t stride) const;

  // The least and largest of the 65 coefficients of every cube of row
  // (., j, k): lo[i], hi[i] (num_cubes()[0] each), without storing them.
  void row_ranges(int j, int k, double* lo, double* hi) const;

  // The least and largest of the 27 data values (ghost layer included) that
  // cube (i, j, k) of row (., j, k) is built from: lo[i], hi[i]. Every
  // coefficient is an affine combination of them whose negative weights sum
  // to at most kNegativeWeightSum, so it lies in
  // [lo - w (hi - lo), hi + w (hi - lo)] with w = kNegativeWeightSum: a bound
  // for skipping cubes at a few operations per cube (row_ranges costs ~25 ns).
  void row_sample_ranges(int j, int k, double* lo, double* hi) const;
  static constexpr double kNegativeWeightSum = 1.0 / 16;

  // s(p) and ∇s(p) at a world point. Outside the closed domain (or for
  // non-finite p) value and gradient are NaN. On the shared faces of
  // tetrahedra the piece chosen by type6::locate_tetrahedron is used; the
  // value is the same from every side (C0), the gradient too on cube faces.
  bb::ValueGradient evaluate(const Vec3& p) const;

  // The polynomial piece of tetrahedron t of cube (i, j, k) at cube-local
  // coordinates in [-1/2, 1/2]^3 (evaluated as a polynomial, also outside
  // its tetrahedron): to compare neighbouring pieces. Gradient in world units.
  bb::ValueGradient evaluate_piece(const std::array<int, 3>& cube, int t, const Vec3& local) const;

  // Second derivatives (constant on each tetrahedron) at a world point:
  // dxx, dyy, dzz, dxy, dxz, dyz; NaN outside the domain.
  std::array<double, 6> hessian(const Vec3& p) const;

 private:
  struct Located {
    std::array<int, 3> cube;
    Vec3 local;
    bool inside;
  };
  Located locate(const Vec3& p) const;
  void sample_rows(int j, int k, const float* rows[9]) const;
  void gather_tetrahedron(const std::array<int, 3>& cube, int t, double out[10]) const;

  std::array<int, 3> cubes_{};
  std::array<std::size_t, 3> dims_{};  // of data_: cubes_ + 2 per axis
  detail::HugePageVector<float> data_;  // samples with the ghost layer; cube c is centred at data index c + 1
  Vec3 spacing_{}, first_centre_{};    // world position of the centre of cube (0, 0, 0)
  VolumeBoundary boundary_ = VolumeBoundary::Clamp;
};

// A row buffer stride for row_coefficients: at least n, and not a multiple
// of a power of two large enough to make the 65 coefficient streams share
// cache sets (a stride of 256 doubles runs ~3x slower than 264).
std::size_t row_buffer_stride(int cubes_per_row);

// The range of each cube's 65 coefficients. By the convex hull property of
// the Bernstein–Bézier form (Section 8.5), min <= s <= max on the cube, so a
// cube whose range excludes an iso-value holds no part of that iso-surface:
// a min-max structure for empty-space skipping that works for every
// iso-value. Stored as float, rounded outwards (min down, max up).
struct CubeRanges {
  std::array<int, 3> cubes{};
  std::vector<float> min, max;  // cube (i, j, k) at i + cubes[0] * (j + cubes[1] * k)
};
CubeRanges coefficient_ranges(const SuperSpline& spline, int threads = 0, const ProgressCallback& progress = {});
// The ranges of the cubes of row (., j, k) alone, as coefficient_ranges
// stores them: lo[i], hi[i] for i < num_cubes()[0].
void cube_float_ranges(const SuperSpline& spline, int j, int k, float* lo, float* hi);

// s and ∇s at many points (3n coordinates): values (n) and gradients (3n),
// NaN outside the domain. `threads` = 0 uses all cores.
struct SplineSamples {
  std::vector<double> values, gradients;
};
SplineSamples evaluate_super_spline(const SuperSpline& spline, std::span<const double> points, int threads = 0,
                                    const ProgressCallback& progress = {});

}  // namespace surfvol
