// The .svc file: the connectivity stream of connectivity_stream.cpp, the
// positions (optional, quantized), and a CRC-32 over everything before it.
//
//   4 bytes  magic "SVC" 0x1a (0x1a stops text-mode tools, as in PNG)
//   byte     file version (1)
//   byte     position bits (0: no positions)
//   varint   vertices, triangles (also in the stream; repeated so that
//            tools can show them without decoding)
//   varint   stream bytes, then the stream (it names its coder and traversal)
//   if positions: 6 little-endian doubles (box min xyz, max xyz), then
//            3 * vertices coordinates of `position bits` each, MSB first,
//            in decoded vertex order, padded to a byte
//   4 bytes  CRC-32 (IEEE 802.3, as zlib's), little endian
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "connectivity/bit_io.h"
#include "surfvol/connectivity.h"
#include "surfvol/errors.h"

namespace surfvol {
namespace {

constexpr uint8_t kMagic[4] = {'S', 'V', 'C', 0x1a};
constexpr uint8_t kFileVersion = 1;

uint32_t crc32(std::span<const uint8_t> data) {
  static const auto table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xffffffffu;
  for (uint8_t b : data) c = table[(c ^ b) & 0xff] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

void put_double(detail::ByteWriter& w, double x) {
  const auto bits = std::bit_cast<uint64_t>(x);
  for (int i = 0; i < 8; ++i) w.byte(uint8_t(bits >> (8 * i)));
}

double get_double(detail::ByteReader& r) {
  uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= uint64_t(r.byte("bounding box")) << (8 * i);
  return std::bit_cast<double>(bits);
}

}  // namespace

std::vector<uint8_t> write_svc(MeshView mesh, const SvcOptions& options, EncodedConnectivity* encoded) {
  if (options.position_bits < 0 || options.position_bits > 31)
    throw InvalidInput("position_bits must be in 0..31, got " + std::to_string(options.position_bits));
  ConnectivityEncodeOptions eo;
  eo.stream = options.stream;
  eo.progress = options.progress;
  EncodedConnectivity e = encode_connectivity(mesh, eo);
  detail::ByteWriter w;
  for (uint8_t b : kMagic) w.byte(b);
  w.byte(kFileVersion);
  w.byte(uint8_t(options.position_bits));
  w.varint(mesh.num_vertices());
  w.varint(mesh.num_triangles());
  w.varint(e.stream.size());
  w.append(e.stream);
  if (options.position_bits > 0) {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      lo[i % 3] = std::min(lo[i % 3], mesh.positions[i]);
      hi[i % 3] = std::max(hi[i % 3], mesh.positions[i]);
    }
    for (double x : lo) put_double(w, x);
    for (double x : hi) put_double(w, x);
    const double steps = double((uint64_t(1) << options.position_bits) - 1);
    detail::BitWriter bits;
    for (int32_t v : e.encoding.vertex_order)
      for (int k = 0; k < 3; ++k) {
        const double extent = hi[k] - lo[k];
        const double q = extent > 0 ? std::round((mesh.positions[3 * std::size_t(v) + std::size_t(k)] - lo[k]) / extent * steps) : 0;
        bits.put(uint32_t(q), options.position_bits);
      }
    w.append(bits.finish());
  }
  const uint32_t crc = crc32(w.bytes);
  for (int i = 0; i < 4; ++i) w.byte(uint8_t(crc >> (8 * i)));
  if (encoded) *encoded = std::move(e);
  return std::move(w.bytes);
}

SvcContents read_svc(std::span<const uint8_t> bytes, const ConnectivityDecodeOptions& options) {
  if (bytes.size() < 4 || std::memcmp(bytes.data(), kMagic, 4) != 0)
    throw ParseError("not a .svc file (its first bytes are not the magic \"SVC\\x1a\")");
  if (bytes.size() < 10) throw ParseError(".svc file truncated: " + std::to_string(bytes.size()) + " bytes");
  const std::span<const uint8_t> body = bytes.first(bytes.size() - 4);
  uint32_t stored = 0;
  for (int i = 0; i < 4; ++i) stored |= uint32_t(bytes[bytes.size() - 4 + std::size_t(i)]) << (8 * i);
  if (crc32(body) != stored) throw ParseError(".svc file corrupt: checksum mismatch (truncated or damaged)");
  detail::ByteReader r(body);
  r.bytes(4, "magic");
  const uint8_t version = r.byte("file version");
  if (version != kFileVersion)
    r.fail("file version", ".svc version " + std::to_string(version) + ", this reader reads " + std::to_string(kFileVersion));
  SvcContents out;
  out.position_bits = r.byte("position bits");
  if (out.position_bits > 31) r.fail("position bits", std::to_string(out.position_bits) + " bits per coordinate");
  const uint64_t vertices = r.varint("vertex count"), triangles = r.varint("triangle count");
  const uint64_t stream_size = r.varint("stream size");
  if (stream_size > r.remaining()) r.fail("stream size", "the stream is longer than the file");
  const std::span<const uint8_t> stream = r.bytes(std::size_t(stream_size), "connectivity stream");
  if (stream.size() >= 3) {
    out.coder = ConnectivityCoder(stream[1]);
    out.traversal = StripTraversal(stream[2]);
  }
  out.connectivity = decode_connectivity_stream(stream, options);
  if (out.connectivity.num_vertices != vertices || out.connectivity.triangles.size() != 3 * triangles)
    throw ParseError(".svc file inconsistent: the header says " + std::to_string(vertices) + " vertices and " +
                     std::to_string(triangles) + " triangles, the stream holds " +
                     std::to_string(out.connectivity.num_vertices) + " and " +
                     std::to_string(out.connectivity.triangles.size() / 3));
  if (out.position_bits > 0) {
    double lo[3], hi[3];
    for (double& x : lo) x = get_double(r);
    for (double& x : hi) x = get_double(r);
    const std::size_t count = 3 * std::size_t(vertices);
    if ((count * std::size_t(out.position_bits) + 7) / 8 != r.remaining())
      r.fail("positions", std::to_string(r.remaining()) + " bytes of positions, " +
                              std::to_string((count * std::size_t(out.position_bits) + 7) / 8) + " expected");
    const double steps = double((uint64_t(1) << out.position_bits) - 1);
    detail::BitReader bits(r.bytes(r.remaining(), "positions"));
    out.positions.resize(count);
    for (std::size_t i = 0; i < count; ++i)
      out.positions[i] = lo[i % 3] + double(bits.get(out.position_bits)) / steps * (hi[i % 3] - lo[i % 3]);
  } else if (r.remaining() != 0) {
    r.fail("end", std::to_string(r.remaining()) + " bytes after the stream");
  }
  return out;
}

void save_svc(const std::string& path, std::span<const uint8_t> bytes) {
  std::ofstream out(path, std::ios::binary);
  if (!out || !out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size())))
    throw ParseError("cannot write '" + path + "'");
}

std::vector<uint8_t> load_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError("cannot read '" + path + "': no such file or not readable");
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace surfvol
