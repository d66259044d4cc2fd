// NRRD reader (the format of teem, http://teem.sourceforge.net/nrrd/format.html),
// for the axis-aligned scalar volumes the thesis' reconstruction works on.
//
// Header: a magic line NRRD000[1-5], then "field: value" lines, "# comments"
// and "key:=value" pairs, ended by an empty line (attached data follows it)
// or by the end of a detached header file (.nhdr with "data file").
// Encodings: raw, ascii, and gzip (zlib), the default of many writers (3D
// Slicer, teem's unu). As teem does, "line skip" applies to the file and
// "byte skip" to the decompressed data.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>

#include "surfvol/errors.h"
#include "surfvol/volume.h"
#include "volume/volume_io_common.h"

namespace surfvol {
namespace {

using detail::lowercase;
using detail::trim;

struct NrrdHeader {
  bool has_type = false, has_dimension = false, has_sizes = false, has_encoding = false, has_endian = false;
  VoxelType type = VoxelType::UInt8;
  std::array<std::size_t, 3> sizes{};
  enum class Encoding { Raw, Ascii, Gzip } encoding = Encoding::Raw;
  ByteOrder endian = ByteOrder::Little;
  Vec3 spacing{1, 1, 1}, origin{0, 0, 0};
  std::string data_file;
  std::size_t line_skip = 0;
  long long byte_skip = 0;
  std::size_t data_offset = 0;  // attached data: first byte after the empty line
  bool attached = false;        // an empty line ended the header
};

class HeaderError {
 public:
  HeaderError(const std::string& path, std::size_t line) : prefix_(path + ": line " + std::to_string(line) + ": ") {}
  [[noreturn]] void fail(const std::string& what) const { throw ParseError(prefix_ + what); }

 private:
  std::string prefix_;
};

// "(a,b,c)" vectors of a field value; "none" entries are reported as empty.
std::vector<std::vector<double>> parse_vectors(std::string_view value, const HeaderError& err,
                                               const std::string& field) {
  std::vector<std::vector<double>> out;
  std::size_t i = 0;
  while (i < value.size()) {
    while (i < value.size() && (value[i] == ' ' || value[i] == '\t')) ++i;
    if (i >= value.size()) break;
    if (value.substr(i, 4) == "none") {
      out.emplace_back();
      i += 4;
      continue;
    }
    if (value[i] != '(') err.fail(field + ": expected '(x,y,z)' vectors, got '" + std::string(value) + "'");
    const std::size_t close = value.find(')', i);
    if (close == std::string_view::npos) err.fail(field + ": missing ')' in '" + std::string(value) + "'");
    std::vector<double> v;
    std::string_view inner = value.substr(i + 1, close - i - 1);
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = inner.find(',', start);
      const std::string_view tok =
          trim(inner.substr(start, comma == std::string_view::npos ? inner.npos : comma - start));
      double x = 0;
      if (!detail::parse_double(tok, x))
        err.fail(field + ": '" + std::string(tok) + "' in '(" + std::string(inner) + ")' is not a number");
      v.push_back(x);
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    out.push_back(std::move(v));
    i = close + 1;
  }
  return out;
}

void parse_field(NrrdHeader& h, const std::string& field, std::string_view value, const HeaderError& err) {
  const auto words = detail::split_words(value);
  if (field == "type") {
    const std::string t = lowercase(value);
    if (t == "block") err.fail("type: 'block' samples are not supported (scalar types only)");
    try {
      h.type = parse_voxel_type(t);
    } catch (const InvalidInput&) {
      err.fail("type: unknown sample type '" + std::string(value) + "'");
    }
    h.has_type = true;
  } else if (field == "dimension") {
    std::size_t d = 0;
    if (!detail::parse_size(value, d)) err.fail("dimension: '" + std::string(value) + "' is not a whole number");
    if (d != 3) err.fail("dimension: " + std::to_string(d) + " is not supported (scalar volumes have dimension 3)");
    h.has_dimension = true;
  } else if (field == "sizes") {
    if (words.size() != 3) err.fail("sizes: expected 3 sizes, got '" + std::string(value) + "'");
    for (int a = 0; a < 3; ++a)
      if (!detail::parse_size(words[a], h.sizes[a]) || h.sizes[a] == 0)
        err.fail("sizes: '" + std::string(words[a]) + "' is not a positive whole number");
    h.has_sizes = true;
  } else if (field == "endian") {
    const std::string e = lowercase(value);
    if (e == "little") h.endian = ByteOrder::Little;
    else if (e == "big") h.endian = ByteOrder::Big;
    else err.fail("endian: expected 'little' or 'big', got '" + std::string(value) + "'");
    h.has_endian = true;
  } else if (field == "encoding") {
    const std::string e = lowercase(value);
    if (e == "raw") h.encoding = NrrdHeader::Encoding::Raw;
    else if (e == "ascii" || e == "text" || e == "txt") h.encoding = NrrdHeader::Encoding::Ascii;
    else if (e == "gzip" || e == "gz") h.encoding = NrrdHeader::Encoding::Gzip;
    else err.fail("encoding: '" + std::string(value) + "' is not supported (raw, ascii or gzip)");
    h.has_encoding = true;
  } else if (field == "space") {
    if (lowercase(value).find("time") != std::string::npos)
      err.fail("space: '" + std::string(value) + "' has a time axis; only 3-d spaces are supported");
  } else if (field == "space dimension") {
    std::size_t d = 0;
    if (!detail::parse_size(value, d) || d != 3)
      err.fail("space dimension: must be 3, got '" + std::string(value) + "'");
  } else if (field == "space directions") {
    const auto dirs = parse_vectors(value, err, field);
    if (dirs.size() != 3) err.fail("space directions: expected 3 vectors, got " + std::to_string(dirs.size()));
    for (int a = 0; a < 3; ++a) {
      if (dirs[a].size() != 3) err.fail("space directions: axis " + std::to_string(a) + " needs a 3-d vector");
      for (int b = 0; b < 3; ++b)
        if (b != a && dirs[a][b] != 0)
          err.fail("space directions: only axis-aligned volumes are supported, but the direction of axis " +
                   std::to_string(a) + " has a nonzero component " + std::to_string(b));
      if (!(dirs[a][a] > 0) || !std::isfinite(dirs[a][a]))
        err.fail("space directions: the spacing of axis " + std::to_string(a) + " must be finite and > 0");
      h.spacing[a] = dirs[a][a];
    }
  } else if (field == "spacings") {
    if (words.size() != 3) err.fail("spacings: expected 3 values, got '" + std::string(value) + "'");
    for (int a = 0; a < 3; ++a) {
      double s = 0;
      if (!detail::parse_double(words[a], s)) err.fail("spacings: '" + std::string(words[a]) + "' is not a number");
      if (std::isnan(s)) continue;  // NRRD: spacing unknown; keep 1
      if (!(s > 0) || !std::isfinite(s))
        err.fail("spacings: the spacing of axis " + std::to_string(a) + " must be > 0");
      h.spacing[a] = s;
    }
  } else if (field == "space origin") {
    const auto o = parse_vectors(value, err, field);
    if (o.size() != 1 || o[0].size() != 3) err.fail("space origin: expected one '(x,y,z)' vector");
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(o[0][a])) err.fail("space origin: component " + std::to_string(a) + " is not finite");
      h.origin[a] = o[0][a];
    }
  } else if (field == "data file" || field == "datafile") {
    if (words.size() != 1 || words[0] == "LIST")
      err.fail("data file: only a single detached data file is supported, got '" + std::string(value) + "'");
    h.data_file = std::string(words[0]);
  } else if (field == "line skip" || field == "lineskip") {
    if (!detail::parse_size(value, h.line_skip))
      err.fail("line skip: '" + std::string(value) + "' is not a whole number");
  } else if (field == "byte skip" || field == "byteskip") {
    if (!detail::parse_long(value, h.byte_skip) || h.byte_skip < -1)
      err.fail("byte skip: '" + std::string(value) + "' is not a whole number >= -1");
  }
  // Everything else (kinds, centers, units, labels, content, axis mins,
  // measurement frame, ...) does not change the samples and is ignored.
}

}  // namespace

Volume read_nrrd(const std::string& path) {
  const detail::HugePageVector<unsigned char> bytes = detail::read_file_bytes(path);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  NrrdHeader h;
  std::size_t pos = 0, line_no = 0;
  bool first = true;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    const std::string_view line = trim(text.substr(pos, end - pos));
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    const HeaderError err(path, line_no);
    if (first) {
      if (line.size() != 8 || line.substr(0, 7) != "NRRD000" || line[7] < '1' || line[7] > '5')
        throw ParseError(path + ": not a NRRD file (the first line must be NRRD0001 ... NRRD0005, got '" +
                         std::string(line.substr(0, 40)) + "')");
      first = false;
      continue;
    }
    if (line.empty()) {
      h.attached = true;
      h.data_offset = pos;
      break;
    }
    if (line[0] == '#') continue;
    const std::size_t colon = line.find(':');
    if (colon != std::string_view::npos && colon + 1 < line.size() && line[colon + 1] == '=') continue;  // key:=value
    if (colon == std::string_view::npos || colon + 1 >= line.size() || line[colon + 1] != ' ')
      err.fail("expected 'field: value', got '" + std::string(line.substr(0, 60)) + "'");
    parse_field(h, lowercase(trim(line.substr(0, colon))), trim(line.substr(colon + 2)), err);
  }
  if (first) throw ParseError(path + ": empty file, not a NRRD file");
  const char* required[] = {"type", "dimension", "sizes", "encoding"};
  const bool present[] = {h.has_type, h.has_dimension, h.has_sizes, h.has_encoding};
  for (int i = 0; i < 4; ++i)
    if (!present[i]) throw ParseError(path + ": header lacks the required field '" + std::string(required[i]) + "'");
  const std::size_t sample_size = voxel_size(h.type);
  using Encoding = NrrdHeader::Encoding;
  if (h.encoding != Encoding::Ascii && sample_size > 1 && !h.has_endian)
    throw ParseError(path + ": header lacks the field 'endian', required for binary " + voxel_type_name(h.type) +
                     " samples");

  Volume v;
  v.dims = h.sizes;
  v.spacing = h.spacing;
  v.origin = h.origin;
  const std::size_t n = v.num_samples();
  if (n / v.dims[0] / v.dims[1] != v.dims[2] || (n * sample_size) / sample_size != n)
    throw ParseError(path + ": sizes overflow the address space");

  // The bytes that hold the samples: attached after the header, or a detached file.
  detail::HugePageVector<unsigned char> detached;
  std::string data_path = path;
  std::size_t offset = h.data_offset;
  if (!h.data_file.empty()) {
    std::filesystem::path p(h.data_file);
    if (p.is_relative()) p = std::filesystem::path(path).parent_path() / p;
    data_path = p.string();
    detached = detail::read_file_bytes(data_path);
    offset = 0;
  } else if (!h.attached) {
    throw ParseError(path + ": no data: the header has no 'data file' field and no empty line before attached data");
  }
  const detail::HugePageVector<unsigned char>& data = h.data_file.empty() ? bytes : detached;
  for (std::size_t l = 0; l < h.line_skip; ++l) {
    while (offset < data.size() && data[offset] != '\n') ++offset;
    if (offset >= data.size())
      throw ParseError(data_path + ": data truncated: 'line skip: " + std::to_string(h.line_skip) +
                       "' runs past the end of the file after " + std::to_string(l) + " lines");
    ++offset;
  }
  // The samples are allocated only once the data are known to hold them: a
  // header may ask for more than the machine has.
  const std::size_t data_bytes = n * sample_size;
  if (h.byte_skip == -1 && h.encoding != Encoding::Raw)
    throw ParseError(path + ": 'byte skip: -1' is only allowed with raw encoding");
  if (h.encoding == Encoding::Gzip) {
    const std::size_t skip = std::size_t(h.byte_skip);
    const detail::HugePageVector<unsigned char> inflated =
        detail::gunzip(data, std::min(offset, data.size()), skip + data_bytes, data_path);
    if (inflated.size() < skip + data_bytes)
      throw ParseError(data_path + ": data truncated: " + std::to_string(n) + " " + voxel_type_name(h.type) +
                       " samples need " + std::to_string(skip + data_bytes) + " bytes after decompression" +
                       (skip ? " (with the byte skip)" : "") + ", the gzip data hold " +
                       std::to_string(inflated.size()));
    v.values.resize(n);
    detail::decode_samples(inflated.data() + skip, n, h.type, h.endian, v.values.data());
    return v;
  }
  if (h.byte_skip == -1) {
    if (data.size() < data_bytes)
      throw ParseError(data_path + ": data truncated: " + std::to_string(n) + " " + voxel_type_name(h.type) +
                       " samples need " + std::to_string(data_bytes) + " bytes, the file has " +
                       std::to_string(data.size()));
    offset = data.size() - data_bytes;
  } else {
    offset += std::size_t(h.byte_skip);
  }
  if (h.encoding == Encoding::Ascii) {
    detail::parse_ascii_samples(data, std::min(offset, data.size()), data.size(), n, data_path, v.values);
  } else {
    if (offset > data.size() || data.size() - offset < data_bytes)
      throw ParseError(data_path + ": data truncated: " + std::to_string(n) + " " + voxel_type_name(h.type) +
                       " samples need bytes " + std::to_string(offset) + " to " + std::to_string(offset + data_bytes) +
                       ", but the file ends at byte " + std::to_string(data.size()));
    v.values.resize(n);
    detail::decode_samples(data.data() + offset, n, h.type, h.endian, v.values.data());
  }
  return v;
}

}  // namespace surfvol
