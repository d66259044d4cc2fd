// PNG output of ray-cast images (W3C PNG specification, 2nd edition): IHDR,
// sRGB, IDAT with a zlib stream of stored deflate blocks (RFC 1950/1951),
// IEND; CRC-32 and Adler-32 computed here.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "surfvol/errors.h"
#include "surfvol/raycast.h"

namespace surfvol {
namespace {

std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}

uint32_t crc32(const unsigned char* data, std::size_t n, uint32_t crc = 0xffffffffu) {
  static const std::array<uint32_t, 256> table = make_crc_table();
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xff] ^ (crc >> 8);
  return crc;
}

void put32(std::vector<unsigned char>& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<unsigned char>(v >> s));
}

void chunk(std::vector<unsigned char>& out, const char type[4], const std::vector<unsigned char>& data) {
  put32(out, uint32_t(data.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put32(out, crc32(out.data() + start, out.size() - start) ^ 0xffffffffu);
}

unsigned char srgb8(float linear) {
  const double c = std::clamp(double(linear), 0.0, 1.0);
  const double v = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
  return static_cast<unsigned char>(std::lround(255 * v));
}

}  // namespace

void write_png(const std::string& path, const RaycastImage& image) {
  if (image.width < 1 || image.height < 1 ||
      image.rgb.size() != 3 * std::size_t(image.width) * std::size_t(image.height))
    throw InvalidInput("write_png: the image has no pixels or its rgb size does not match width x height");
  // Scanlines with filter type 0.
  const std::size_t row = 1 + 3 * std::size_t(image.width);
  std::vector<unsigned char> raw(row * std::size_t(image.height));
  for (int y = 0; y < image.height; ++y) {
    unsigned char* r = raw.data() + std::size_t(y) * row;
    r[0] = 0;
    for (std::size_t i = 0; i < 3 * std::size_t(image.width); ++i)
      r[1 + i] = srgb8(image.rgb[std::size_t(y) * 3 * std::size_t(image.width) + i]);
  }
  // zlib: header, stored blocks of at most 65535 bytes, Adler-32.
  std::vector<unsigned char> z = {0x78, 0x01};
  for (std::size_t at = 0; at < raw.size() || at == 0;) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
    const bool last = at + n == raw.size();
    z.push_back(last ? 1 : 0);
    z.push_back(static_cast<unsigned char>(n & 0xff));
    z.push_back(static_cast<unsigned char>(n >> 8));
    z.push_back(static_cast<unsigned char>(~n & 0xff));
    z.push_back(static_cast<unsigned char>((~n >> 8) & 0xff));
    z.insert(z.end(), raw.begin() + std::ptrdiff_t(at), raw.begin() + std::ptrdiff_t(at + n));
    at += n;
    if (last) break;
  }
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  put32(z, (b << 16) | a);

  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<unsigned char> ihdr;
  put32(ihdr, uint32_t(image.width));
  put32(ihdr, uint32_t(image.height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, adaptive filtering, no interlace
  chunk(png, "IHDR", ihdr);
  chunk(png, "sRGB", {0});  // perceptual rendering intent
  chunk(png, "IDAT", z);
  chunk(png, "IEND", {});
  std::ofstream out(path, std::ios::binary);
  if (!out) throw ParseError(path + ": cannot open for writing");
  out.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
  if (!out) throw ParseError(path + ": write failed");
}

}  // namespace surfvol
