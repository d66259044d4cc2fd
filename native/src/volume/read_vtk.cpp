// Reader for VTK legacy files with DATASET STRUCTURED_POINTS ("File Formats
// for VTK Version 4.2", Kitware): a version line, a title line, ASCII or
// BINARY, the dataset geometry (DIMENSIONS, SPACING or the version 1.0
// ASPECT_RATIO, ORIGIN), then POINT_DATA n with a SCALARS array. BINARY
// samples are big-endian, as VTK writes them.
#include <cmath>
#include <string>
#include <string_view>

#include "surfvol/errors.h"
#include "surfvol/volume.h"
#include "volume/volume_io_common.h"

namespace surfvol {
namespace {

using detail::lowercase;
using detail::trim;

VoxelType vtk_type(std::string_view name, const std::string& where) {
  const std::string t = lowercase(name);
  if (t == "unsigned_char") return VoxelType::UInt8;
  if (t == "char" || t == "signed_char") return VoxelType::Int8;
  if (t == "unsigned_short") return VoxelType::UInt16;
  if (t == "short") return VoxelType::Int16;
  if (t == "unsigned_int") return VoxelType::UInt32;
  if (t == "int") return VoxelType::Int32;
  // "long" is the writer's C long: 8 bytes on the LP64 systems VTK files come from.
  if (t == "unsigned_long" || t == "vtktypeuint64") return VoxelType::UInt64;
  if (t == "long" || t == "vtktypeint64") return VoxelType::Int64;
  if (t == "float") return VoxelType::Float32;
  if (t == "double") return VoxelType::Float64;
  throw ParseError(where + ": SCALARS type '" + std::string(name) + "' is not supported");
}

}  // namespace

Volume read_vtk(const std::string& path) {
  const detail::HugePageVector<unsigned char> bytes = detail::read_file_bytes(path);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  std::size_t pos = 0, line_no = 0;
  // Next line (without '\n'); `eof` when there is none.
  auto next_line = [&](bool& eof) {
    eof = pos >= text.size();
    if (eof) return std::string_view();
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    const std::string_view line = text.substr(pos, end - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    return line;
  };
  auto where = [&] { return path + ": line " + std::to_string(line_no); };
  bool eof = false;
  const std::string_view version = trim(next_line(eof));
  if (eof || lowercase(version).rfind("# vtk datafile version", 0) != 0)
    throw ParseError(path + ": not a VTK legacy file (the first line must start with '# vtk DataFile Version')");
  next_line(eof);  // title
  if (eof) throw ParseError(path + ": truncated VTK header: no title line");
  const std::string mode = lowercase(trim(next_line(eof)));
  if (eof) throw ParseError(path + ": truncated VTK header: no ASCII/BINARY line");
  if (mode != "ascii" && mode != "binary")
    throw ParseError(where() + ": expected ASCII or BINARY, got '" + mode + "'");
  const bool binary = mode == "binary";

  Volume v;
  bool has_dataset = false, has_dims = false, has_point_data = false;
  std::size_t point_count = 0;
  VoxelType type = VoxelType::Float32;
  while (true) {
    const std::string_view raw = next_line(eof);
    if (eof)
      throw ParseError(path + ": truncated VTK header: ended after line " + std::to_string(line_no) +
                       " before the SCALARS data");
    const auto words = detail::split_words(raw);
    if (words.empty()) continue;
    const std::string key = lowercase(words[0]);
    auto three_numbers = [&](Vec3& out, bool positive) {
      if (words.size() != 4) throw ParseError(where() + ": " + std::string(words[0]) + " needs 3 numbers");
      for (int a = 0; a < 3; ++a) {
        if (!detail::parse_double(words[a + 1], out[a]) || !std::isfinite(out[a]))
          throw ParseError(where() + ": " + std::string(words[0]) + ": '" + std::string(words[a + 1]) +
                           "' is not a finite number");
        if (positive && !(out[a] > 0))
          throw ParseError(where() + ": " + std::string(words[0]) + ": spacing of axis " + std::to_string(a) +
                           " must be > 0");
      }
    };
    if (key == "dataset") {
      if (words.size() != 2 || lowercase(words[1]) != "structured_points")
        throw ParseError(where() + ": only DATASET STRUCTURED_POINTS is supported, got '" + std::string(trim(raw)) +
                         "'");
      has_dataset = true;
    } else if (!has_dataset) {
      throw ParseError(where() + ": expected DATASET STRUCTURED_POINTS, got '" + std::string(trim(raw)) + "'");
    } else if (key == "dimensions") {
      if (words.size() != 4) throw ParseError(where() + ": DIMENSIONS needs 3 whole numbers");
      for (int a = 0; a < 3; ++a)
        if (!detail::parse_size(words[a + 1], v.dims[a]) || v.dims[a] == 0)
          throw ParseError(where() + ": DIMENSIONS: '" + std::string(words[a + 1]) +
                           "' is not a positive whole number");
      has_dims = true;
    } else if (key == "spacing" || key == "aspect_ratio") {
      three_numbers(v.spacing, true);
    } else if (key == "origin") {
      three_numbers(v.origin, false);
    } else if (key == "point_data") {
      if (words.size() != 2 || !detail::parse_size(words[1], point_count))
        throw ParseError(where() + ": POINT_DATA needs one whole number");
      has_point_data = true;
    } else if (key == "scalars") {
      if (!has_point_data) throw ParseError(where() + ": SCALARS before POINT_DATA (cell data is not supported)");
      if (words.size() < 3 || words.size() > 4)
        throw ParseError(where() + ": expected 'SCALARS name type [components]'");
      type = vtk_type(words[2], where());
      if (words.size() == 4 && words[3] != "1")
        throw ParseError(where() + ": SCALARS with " + std::string(words[3]) + " components; only 1 is supported");
      // An optional LOOKUP_TABLE line comes before the samples.
      const std::size_t before = pos, before_line = line_no;
      const auto lut = detail::split_words(next_line(eof));
      if (eof || lut.empty() || lowercase(lut[0]) != "lookup_table") {
        pos = before;
        line_no = before_line;
      }
      break;
    } else {
      throw ParseError(where() + ": unexpected '" + std::string(words[0]) +
                       "' (only the first POINT_DATA SCALARS array of STRUCTURED_POINTS is read)");
    }
  }
  if (!has_dims) throw ParseError(path + ": the header has no DIMENSIONS line");
  const std::size_t n = v.num_samples();
  if (n / v.dims[0] / v.dims[1] != v.dims[2]) throw ParseError(path + ": DIMENSIONS overflow the address space");
  if (point_count != n)
    throw ParseError(path + ": POINT_DATA " + std::to_string(point_count) + " does not match DIMENSIONS " +
                     std::to_string(v.dims[0]) + " x " + std::to_string(v.dims[1]) + " x " + std::to_string(v.dims[2]) +
                     " = " + std::to_string(n));
  if (binary) {
    const std::size_t need = n * voxel_size(type);
    if (need / voxel_size(type) != n || bytes.size() - pos < need)
      throw ParseError(path + ": data truncated: " + std::to_string(n) + " " + voxel_type_name(type) +
                       " samples need bytes " + std::to_string(pos) + " to " + std::to_string(pos + need) +
                       ", but the file ends at byte " + std::to_string(bytes.size()));
    v.values.resize(n);  // only now: the header's sizes may ask for more than the machine has
    detail::decode_samples(bytes.data() + pos, n, type, ByteOrder::Big, v.values.data());
  } else {
    detail::parse_ascii_samples(bytes, pos, bytes.size(), n, path, v.values);
  }
  return v;
}

}  // namespace surfvol
