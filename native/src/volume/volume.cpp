// Volume checks, sample types, the raw reader, the NRRD writer and the
// reader dispatch by file extension.
#include "surfvol/volume.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "surfvol/errors.h"
#include "volume/volume_io_common.h"

namespace surfvol {

void validate_volume(const Volume& v, bool require_finite_values) {
  for (int a = 0; a < 3; ++a) {
    if (v.dims[a] == 0) throw InvalidInput("volume dimension " + std::to_string(a) + " is 0");
    if (!(std::isfinite(v.spacing[a]) && v.spacing[a] > 0))
      throw InvalidInput("volume spacing[" + std::to_string(a) + "] = " + std::to_string(v.spacing[a]) +
                         " must be finite and > 0");
    if (!std::isfinite(v.origin[a])) throw InvalidInput("volume origin[" + std::to_string(a) + "] is not finite");
  }
  const std::size_t n = v.num_samples();
  if (n / v.dims[0] / v.dims[1] != v.dims[2]) throw InvalidInput("volume dimensions overflow the address space");
  if (v.values.size() != n)
    throw InvalidInput("volume has " + std::to_string(v.values.size()) + " values, but its dimensions " +
                       std::to_string(v.dims[0]) + " x " + std::to_string(v.dims[1]) + " x " +
                       std::to_string(v.dims[2]) + " need " + std::to_string(n));
  if (!require_finite_values) return;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v.values[i])) {
      const std::size_t x = i % v.dims[0], y = (i / v.dims[0]) % v.dims[1], z = i / (v.dims[0] * v.dims[1]);
      throw InvalidInput("volume sample (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
                         std::to_string(z) + ") is not finite");
    }
}

std::size_t voxel_size(VoxelType type) {
  switch (type) {
    case VoxelType::Int8:
    case VoxelType::UInt8: return 1;
    case VoxelType::Int16:
    case VoxelType::UInt16: return 2;
    case VoxelType::Int32:
    case VoxelType::UInt32:
    case VoxelType::Float32: return 4;
    case VoxelType::Int64:
    case VoxelType::UInt64:
    case VoxelType::Float64: return 8;
  }
  return 0;
}

std::string voxel_type_name(VoxelType type) {
  switch (type) {
    case VoxelType::Int8: return "int8";
    case VoxelType::UInt8: return "uint8";
    case VoxelType::Int16: return "int16";
    case VoxelType::UInt16: return "uint16";
    case VoxelType::Int32: return "int32";
    case VoxelType::UInt32: return "uint32";
    case VoxelType::Int64: return "int64";
    case VoxelType::UInt64: return "uint64";
    case VoxelType::Float32: return "float32";
    case VoxelType::Float64: return "float64";
  }
  return "?";
}

VoxelType parse_voxel_type(const std::string& name) {
  const std::string s = detail::lowercase(name);
  if (s == "int8" || s == "char" || s == "schar" || s == "signed char" || s == "int8_t") return VoxelType::Int8;
  if (s == "uint8" || s == "uchar" || s == "unsigned char" || s == "unsigned_char" || s == "uint8_t")
    return VoxelType::UInt8;
  if (s == "int16" || s == "short" || s == "short int" || s == "signed short" || s == "signed short int" ||
      s == "int16_t")
    return VoxelType::Int16;
  if (s == "uint16" || s == "ushort" || s == "unsigned short" || s == "unsigned_short" ||
      s == "unsigned short int" || s == "uint16_t")
    return VoxelType::UInt16;
  if (s == "int32" || s == "int" || s == "signed int" || s == "int32_t") return VoxelType::Int32;
  if (s == "uint32" || s == "uint" || s == "unsigned int" || s == "unsigned_int" || s == "uint32_t")
    return VoxelType::UInt32;
  if (s == "int64" || s == "longlong" || s == "long long" || s == "long long int" || s == "signed long long" ||
      s == "signed long long int" || s == "int64_t" || s == "vtktypeint64")
    return VoxelType::Int64;
  if (s == "uint64" || s == "ulonglong" || s == "unsigned long long" || s == "unsigned long long int" ||
      s == "uint64_t" || s == "vtktypeuint64")
    return VoxelType::UInt64;
  if (s == "float32" || s == "float") return VoxelType::Float32;
  if (s == "float64" || s == "double") return VoxelType::Float64;
  throw InvalidInput("unknown sample type '" + name +
                     "' (expected int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32 or float64)");
}

Volume read_raw(const std::string& path, const RawLayout& layout) {
  Volume v;
  v.dims = layout.dims;
  v.spacing = layout.spacing;
  v.origin = layout.origin;
  v.values.clear();
  for (int a = 0; a < 3; ++a)
    if (layout.dims[a] == 0) throw InvalidInput("raw layout: dimension " + std::to_string(a) + " is 0");
  const std::size_t n = v.num_samples();
  const std::size_t data_bytes = n * voxel_size(layout.type);
  if (n / layout.dims[0] / layout.dims[1] != layout.dims[2] || data_bytes / voxel_size(layout.type) != n)
    throw InvalidInput("raw layout: dimensions overflow the address space");
  const detail::HugePageVector<unsigned char> bytes = detail::read_file_bytes(path);
  const std::size_t expected = layout.header_bytes + data_bytes;
  if (bytes.size() < expected)
    throw ParseError(path + ": raw data truncated: " + std::to_string(n) + " " + voxel_type_name(layout.type) +
                     " samples need bytes " + std::to_string(layout.header_bytes) + " to " + std::to_string(expected) +
                     ", but the file ends at byte " + std::to_string(bytes.size()));
  if (bytes.size() > expected)
    throw ParseError(path + ": raw file has " + std::to_string(bytes.size()) + " bytes, " +
                     std::to_string(bytes.size() - expected) + " more than " + std::to_string(layout.header_bytes) +
                     " header bytes + " + std::to_string(n) + " " + voxel_type_name(layout.type) +
                     " samples: dimensions, type or header size are wrong");
  v.values.resize(n);
  detail::decode_samples(bytes.data() + layout.header_bytes, n, layout.type, layout.byte_order, v.values.data());
  validate_volume(v, false);
  return v;
}

Volume read_volume(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : detail::lowercase(path.substr(dot));
  if (ext == ".nrrd" || ext == ".nhdr") return read_nrrd(path);
  if (ext == ".vtk") return read_vtk(path);
  if (ext == ".vdb") return read_vdb(path);
  throw ParseError(path + ": unknown volume format '" + ext +
                   "' (expected .nrrd, .nhdr, .vtk or .vdb; raw files need dimensions and a sample type)");
}

void write_nrrd(const std::string& path, const Volume& v, bool gzip) {
  validate_volume(v, false);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw ParseError(path + ": cannot open for writing");
  char line[512];
  out << "NRRD0004\n# written by surfvol\ntype: float\ndimension: 3\nspace dimension: 3\n";
  out << "sizes: " << v.dims[0] << " " << v.dims[1] << " " << v.dims[2] << "\n";
  std::snprintf(line, sizeof line, "space directions: (%.17g,0,0) (0,%.17g,0) (0,0,%.17g)\n", v.spacing[0],
                v.spacing[1], v.spacing[2]);
  out << line;
  std::snprintf(line, sizeof line, "space origin: (%.17g,%.17g,%.17g)\n", v.origin[0], v.origin[1], v.origin[2]);
  out << line;
  out << "kinds: domain domain domain\nendian: little\nencoding: " << (gzip ? "gzip" : "raw") << "\n\n";
  // Samples are written little-endian whatever the host order.
  std::vector<unsigned char> data(v.values.size() * 4);
  for (std::size_t i = 0; i < v.values.size(); ++i) {
    uint32_t bits;
    std::memcpy(&bits, &v.values[i], 4);
    for (int b = 0; b < 4; ++b) data[4 * i + std::size_t(b)] = static_cast<unsigned char>(bits >> (8 * b));
  }
  if (gzip) data = detail::gzip_bytes(data, path);
  out.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size()));
  if (!out) throw ParseError(path + ": write failed");
}

}  // namespace surfvol
