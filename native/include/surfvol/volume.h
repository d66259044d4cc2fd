// Gridded scalar volumes and their file formats (thesis Chapter 8 works on
// such data): NRRD, raw, VTK legacy STRUCTURED_POINTS and OpenVDB.
//
// The related headers of the volume capability:
//   surfvol/bernstein_bezier.h  trivariate polynomials in Bernstein–Bézier form (7.1)
//   surfvol/type6_partition.h   the type-6 tetrahedral partition of a box of cubes (7.2, 7.4)
//   surfvol/super_spline.h      quadratic super spline reconstruction (8.3) and the comparison models
//   surfvol/isosurface.h        iso-surface meshes from a reconstruction model
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "surfvol/huge_page_allocator.h"

namespace surfvol {

using Vec3 = std::array<double, 3>;

// A volume of dims[0] x dims[1] x dims[2] samples; sample (i, j, k) lies at
// origin + (i * spacing[0], j * spacing[1], k * spacing[2]). Values are
// stored x fastest, then y, then z (the order of NRRD, raw and VTK files).
// Samples are converted to float when read, whatever their type on disk.
struct Volume {
  std::array<std::size_t, 3> dims{0, 0, 0};
  Vec3 spacing{1, 1, 1};  // > 0 on every axis
  Vec3 origin{0, 0, 0};
  detail::HugePageVector<float> values;  // dims[0] * dims[1] * dims[2]; in huge pages (huge_page_allocator.h)

  std::size_t num_samples() const { return dims[0] * dims[1] * dims[2]; }
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const { return i + dims[0] * (j + dims[1] * k); }
  float at(std::size_t i, std::size_t j, std::size_t k) const { return values[index(i, j, k)]; }
  Vec3 position(double i, double j, double k) const {
    return {origin[0] + i * spacing[0], origin[1] + j * spacing[1], origin[2] + k * spacing[2]};
  }
};

// Cube-centred reconstructions (the super spline, the triquadratic B-spline)
// put one cube around every sample and read the 3 x 3 x 3 samples around it;
// this says what happens at the border of the grid, where that stencil
// would leave it.
enum class VolumeBoundary {
  // The thesis' setting: only cubes whose stencil lies in the grid, i.e.
  // the cubes of the inner samples 1 .. n-2 per axis (needs n >= 3). The
  // domain is the sample box shrunk by half a spacing on every side.
  Interior,
  // A ghost layer that repeats the border samples: one cube per sample, the
  // domain is the sample box grown by half a spacing. A constant background
  // stays constant up to the border, but near the border only constants
  // are reproduced.
  Clamp,
  // A ghost layer extrapolated linearly per axis (f_{-1} = 2 f_0 - f_1, x
  // first, then y, then z; needs n >= 2): same domain as Clamp. Multilinear
  // data (1, x, y, z, xy, xz, yz, xyz) is reproduced up to the border.
  Linear,
};

// Throws InvalidInput unless every dimension is >= 1, values has
// num_samples() entries, spacing is finite and > 0 and origin is finite.
// With require_finite_values it also rejects NaN/inf samples and names the
// first one as (i, j, k).
void validate_volume(const Volume& volume, bool require_finite_values);

// Sample types on disk.
enum class VoxelType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

std::size_t voxel_size(VoxelType type);
// "int8", "uint8", ..., "float32", "float64".
std::string voxel_type_name(VoxelType type);
// Accepts the names above plus the usual aliases (uchar, short, float,
// double, ...); throws InvalidInput otherwise.
VoxelType parse_voxel_type(const std::string& name);

enum class ByteOrder { Little, Big };

// How a headerless raw file is laid out.
struct RawLayout {
  std::array<std::size_t, 3> dims{0, 0, 0};
  VoxelType type = VoxelType::UInt8;
  ByteOrder byte_order = ByteOrder::Little;
  std::size_t header_bytes = 0;  // bytes to skip before the samples
  Vec3 spacing{1, 1, 1};
  Vec3 origin{0, 0, 0};
};

// Reads a raw file. Its size must be exactly header_bytes + samples x
// voxel_size: a shorter file is "truncated", a longer one means the layout
// is wrong; both are ParseErrors that state the byte counts.
Volume read_raw(const std::string& path, const RawLayout& layout);

// Reads NRRD (NRRD0001..NRRD0005) with attached or detached data ("data
// file", "line skip", "byte skip", including byte skip -1). Supported:
// dimension 3, every scalar type, encodings raw and ascii, endian little
// and big, spacing from "space directions" (which must be diagonal with
// positive entries: axis-aligned volumes only) or "spacings", origin from
// "space origin". Fields that do not affect the samples (kinds, centers,
// units, labels, comments, key:=value pairs) are ignored. Any other problem
// is a ParseError naming the line and field, or the byte offset where data
// is missing.
Volume read_nrrd(const std::string& path);

// Reads VTK legacy files (any version) with DATASET STRUCTURED_POINTS,
// ASCII or BINARY (big-endian, as VTK writes it), DIMENSIONS, SPACING or
// ASPECT_RATIO, ORIGIN and the first POINT_DATA SCALARS array with one
// component. Errors name the line or byte offset.
Volume read_vtk(const std::string& path);

// Reads a scalar grid of an OpenVDB file (.vdb, Blender's volume format):
// `grid`, or "density" when it is empty and the file has a float or double
// grid of that name, or else the first float or double grid. The samples
// are the dense box of its active voxels (voxels inside the box that are
// not active have the grid's inactive value, usually the background). The
// grid's transform must be a scale and a translation (axis-aligned, voxel
// sizes > 0): spacing = voxel size, origin = the box's first voxel. Errors
// name the file and grid, and list the grids when the one asked for is
// missing or not scalar.
Volume read_vdb(const std::string& path, const std::string& grid = "");

// Picks the reader by extension: .nrrd/.nhdr -> read_nrrd, .vtk -> read_vtk,
// .vdb -> read_vdb. Raw files need a RawLayout (read_raw).
Volume read_volume(const std::string& path);

// Writes a single-file NRRD0004: float32, little endian, diagonal space
// directions from the spacing, space origin; the samples raw, or with gzip
// compressed by zlib (encoding: gzip, which teem and 3D Slicer read too).
void write_nrrd(const std::string& path, const Volume& volume, bool gzip = false);

// Writes an OpenVDB file with one float grid named `grid` ("density": what
// Blender's volume shaders read), every sample an active voxel, scaled by
// the spacing and translated to the origin, so that read_vdb gives the
// volume back and Blender places the voxels where surfvol's samples are.
void write_vdb(const std::string& path, const Volume& volume, const std::string& grid = "density");

}  // namespace surfvol
