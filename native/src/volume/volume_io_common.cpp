#include "volume/volume_io_common.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>

#include "surfvol/errors.h"

namespace surfvol::detail {

HugePageVector<unsigned char> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw ParseError(path + ": no such file or not readable");
  const std::streamoff size = in.tellg();
  if (size < 0) throw ParseError(path + ": cannot determine the file size");
  HugePageVector<unsigned char> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size))
    throw ParseError(path + ": read failed after " + std::to_string(in.gcount()) + " bytes");
  return bytes;
}

namespace {

template <class T>
void decode_as(const unsigned char* bytes, std::size_t count, bool swap, float* out) {
  for (std::size_t i = 0; i < count; ++i) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes + i * sizeof(T), sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    out[i] = static_cast<float>(v);
  }
}

}  // namespace

void decode_samples(const unsigned char* bytes, std::size_t count, VoxelType type, ByteOrder order, float* out) {
  const bool host_little = std::endian::native == std::endian::little;
  const bool swap = (order == ByteOrder::Little) != host_little;
  switch (type) {
    case VoxelType::Int8: return decode_as<int8_t>(bytes, count, false, out);
    case VoxelType::UInt8: return decode_as<uint8_t>(bytes, count, false, out);
    case VoxelType::Int16: return decode_as<int16_t>(bytes, count, swap, out);
    case VoxelType::UInt16: return decode_as<uint16_t>(bytes, count, swap, out);
    case VoxelType::Int32: return decode_as<int32_t>(bytes, count, swap, out);
    case VoxelType::UInt32: return decode_as<uint32_t>(bytes, count, swap, out);
    case VoxelType::Int64: return decode_as<int64_t>(bytes, count, swap, out);
    case VoxelType::UInt64: return decode_as<uint64_t>(bytes, count, swap, out);
    case VoxelType::Float32: return decode_as<float>(bytes, count, swap, out);
    case VoxelType::Float64: return decode_as<double>(bytes, count, swap, out);
  }
}

std::size_t parse_ascii_samples(const HugePageVector<unsigned char>& bytes, std::size_t begin, std::size_t end,
                                std::size_t count, const std::string& where, float* out) {
  const char* base = reinterpret_cast<const char*>(bytes.data());
  std::size_t pos = begin;
  for (std::size_t n = 0; n < count; ++n) {
    while (pos < end && (std::isspace(bytes[pos]) || bytes[pos] == ',')) ++pos;
    if (pos >= end)
      throw ParseError(where + ": data truncated: expected " + std::to_string(count) + " numbers, found " +
                       std::to_string(n) + " before the end of the data at byte " + std::to_string(end));
    double v = 0;
    const auto [ptr, ec] = std::from_chars(base + pos, base + end, v);
    const std::size_t stop = std::size_t(ptr - base);
    if (ec != std::errc() || (stop < end && !std::isspace(bytes[stop]) && bytes[stop] != ','))
      throw ParseError(where + ": sample " + std::to_string(n) + " at byte " + std::to_string(pos) +
                       " is not a number");
    out[n] = static_cast<float>(v);
    pos = stop;
  }
  return pos;
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string lowercase(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool parse_size(std::string_view token, std::size_t& out) {
  unsigned long long v = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || ptr != token.data() + token.size()) return false;
  out = std::size_t(v);
  return true;
}

bool parse_long(std::string_view token, long long& out) {
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size();
}

bool parse_double(std::string_view token, double& out) {
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size();
}

}  // namespace surfvol::detail
