#include "volume/volume_io_common.h"

#include <zlib.h>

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

// zlib counts in 32-bit units: its streams are fed and drained at most 1 GiB at a time.
constexpr std::size_t kZlibStep = std::size_t(1) << 30;

std::vector<unsigned char> gzip_bytes(const std::vector<unsigned char>& bytes, const std::string& path) {
  z_stream z{};
  if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error(path + ": zlib could not start");
  std::vector<unsigned char> out;
  std::size_t in = 0;
  int status = Z_OK;
  while (status != Z_STREAM_END) {
    const std::size_t chunk = std::min(bytes.size() - in, kZlibStep);
    z.next_in = const_cast<unsigned char*>(bytes.data()) + in;  // zlib's API is not const-correct
    z.avail_in = uInt(chunk);
    const int flush = in + chunk == bytes.size() ? Z_FINISH : Z_NO_FLUSH;
    do {
      const std::size_t before = out.size(), room = std::max<std::size_t>(1 << 16, chunk / 2);
      out.resize(before + room);
      z.next_out = out.data() + before;
      z.avail_out = uInt(room);
      status = deflate(&z, flush);
      out.resize(before + room - z.avail_out);
      if (status == Z_STREAM_ERROR) {
        deflateEnd(&z);
        throw Error(path + ": zlib failed while compressing");
      }
    } while (z.avail_out == 0 || (flush == Z_FINISH && status != Z_STREAM_END));
    in += chunk - z.avail_in;
  }
  deflateEnd(&z);
  return out;
}

HugePageVector<unsigned char> gunzip(const HugePageVector<unsigned char>& data, std::size_t offset,
                                     std::size_t wanted, const std::string& path) {
  // Deflate expands by at most 1032:1, so a header that asks for more than
  // that cannot be satisfied: no need to allocate it.
  const std::size_t capacity = std::min(wanted, (data.size() - offset) * 1032 + 64);
  HugePageVector<unsigned char> out(capacity);
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) throw Error(path + ": zlib could not start");  // 32: gzip or zlib header
  std::size_t in = offset, produced = 0;
  int status = Z_OK;
  while (status == Z_OK && produced < capacity) {
    z.next_in = const_cast<unsigned char*>(data.data()) + in;  // zlib's API is not const-correct
    z.avail_in = uInt(std::min(data.size() - in, kZlibStep));
    z.next_out = out.data() + produced;
    z.avail_out = uInt(std::min(capacity - produced, kZlibStep));
    status = inflate(&z, Z_NO_FLUSH);
    in = std::size_t(z.next_in - data.data());
    produced = std::size_t(z.next_out - out.data());
    if (status == Z_BUF_ERROR && in == data.size()) break;  // the input ended inside the stream
    if (status == Z_BUF_ERROR) status = Z_OK;                // only a full 1 GiB step
  }
  const std::string message = z.msg ? z.msg : "";
  inflateEnd(&z);
  if (status == Z_DATA_ERROR || status == Z_MEM_ERROR || status == Z_STREAM_ERROR || status == Z_NEED_DICT)
    throw ParseError(path + ": the gzip data are corrupt after " + std::to_string(produced) + " bytes" +
                     (message.empty() ? "" : ": " + message));
  out.resize(produced);
  return out;
}

std::size_t parse_ascii_samples(const HugePageVector<unsigned char>& bytes, std::size_t begin, std::size_t end,
                                std::size_t count, const std::string& where, HugePageVector<float>& out) {
  const std::size_t room = end > begin ? end - begin : 0, most = room / 2 + room % 2;
  if (count > most)
    throw ParseError(where + ": data truncated: expected " + std::to_string(count) + " numbers, but the " +
                     std::to_string(room) + " bytes of text from byte " + std::to_string(begin) + " hold at most " +
                     std::to_string(most));
  out.resize(count);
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
