// Internal: MSB-first bit streams and LEB128 varints for the connectivity
// stream. Readers never read outside their buffer: past the end they see
// zero bits and remember it, so that a decoder can report truncated input
// at the node where it happens instead of reading garbage.
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "surfvol/errors.h"

namespace surfvol::detail {

class BitWriter {
 public:
  void put(uint32_t value, int bits) {  // the low `bits` (<= 32) bits of value, most significant first
    acc_ = (acc_ << bits) | (uint64_t(value) & ((uint64_t(1) << bits) - 1));
    pending_ += bits;
    count_ += std::size_t(bits);
    while (pending_ >= 8) {
      pending_ -= 8;
      bytes_.push_back(uint8_t(acc_ >> pending_));
    }
  }
  void put_bit(bool bit) { put(bit ? 1 : 0, 1); }
  void put_ones(uint32_t n) {  // n one bits
    for (; n >= 32; n -= 32) put(0xffffffffu, 32);
    put((uint32_t(1) << n) - 1, int(n));
  }
  // Elias gamma code of x >= 1: floor(log2 x) zeros, then x in binary.
  void put_gamma(uint64_t x) {
    const int bits = 64 - std::countl_zero(x);
    for (int zeros = bits - 1; zeros > 0; zeros -= 32) put(0, std::min(zeros, 32));
    for (int i = bits; i > 0; i -= 32) put(uint32_t(x >> std::max(0, i - 32)), std::min(i, 32));
  }
  std::size_t bit_count() const { return count_; }
  std::vector<uint8_t> finish() {  // pads the last byte with zeros
    if (pending_ > 0) bytes_.push_back(uint8_t(acc_ << (8 - pending_)));
    pending_ = 0;
    return std::move(bytes_);
  }

 private:
  std::vector<uint8_t> bytes_;
  uint64_t acc_ = 0;
  int pending_ = 0;
  std::size_t count_ = 0;
};

class BitReader {
 public:
  explicit BitReader(std::span<const uint8_t> bytes) : p_(bytes.data()), end_(bytes.data() + bytes.size()), total_(8 * bytes.size()) {}

  uint32_t peek(int bits) {  // the next `bits` (1..32) bits, zeros past the end
    if (count_ < bits) refill();
    return uint32_t(buffer_ >> (64 - bits));
  }
  void skip(int bits) {
    if (count_ < bits) refill();
    buffer_ <<= bits;
    count_ -= bits;
    position_ += std::size_t(bits);
  }
  uint32_t get(int bits) {
    const uint32_t v = peek(bits);
    skip(bits);
    return v;
  }
  bool get_bit() { return get(1) != 0; }
  // Counts and consumes one bits up to the next zero bit (consumed too),
  // giving up after `limit` ones (then returns limit + 1, zero not consumed).
  uint64_t get_unary(uint64_t limit) {
    uint64_t ones = 0;
    for (;;) {
      const uint32_t word = peek(32);
      const int run = std::countl_one(word);
      if (ones + uint64_t(run) > limit) return limit + 1;
      ones += uint64_t(run);
      if (run < 32) {
        skip(run + 1);
        return ones;
      }
      skip(32);
      if (exhausted()) return limit + 1;
    }
  }
  uint64_t get_gamma(int max_bits) {  // Elias gamma; 0 if longer than max_bits (<= 64) bits
    int zeros = 0;
    while (!get_bit()) {
      if (++zeros >= max_bits || exhausted()) return 0;
    }
    uint64_t x = 1;
    for (int i = 0; i < zeros; ++i) x = (x << 1) | (get_bit() ? 1 : 0);
    return x;
  }
  // True once more bits were consumed than the buffer holds.
  bool exhausted() const { return position_ > total_; }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
  std::size_t total_;
  uint64_t buffer_ = 0;  // next bits, left-aligned
  int count_ = 0;        // valid bits in buffer_ (zeros past the end count as valid)
  std::size_t position_ = 0;

  void refill() {
    while (count_ <= 56) {
      const uint64_t byte = p_ < end_ ? *p_++ : 0;
      buffer_ |= byte << (56 - count_);
      count_ += 8;
    }
  }
};

// LEB128 varints and bytes with bounds checks; errors name the byte offset.
class ByteWriter {
 public:
  void byte(uint8_t b) { bytes.push_back(b); }
  void varint(uint64_t x) {
    for (; x >= 0x80; x >>= 7) bytes.push_back(uint8_t(x | 0x80));
    bytes.push_back(uint8_t(x));
  }
  void append(std::span<const uint8_t> b) { bytes.insert(bytes.end(), b.begin(), b.end()); }
  std::vector<uint8_t> bytes;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const uint8_t> b) : b_(b) {}
  uint8_t byte(const char* what) {
    field_ = pos_;
    if (pos_ >= b_.size()) fail(what, "the stream ends");
    return b_[pos_++];
  }
  uint64_t varint(const char* what) {
    const std::size_t start = pos_;
    uint64_t x = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      const uint8_t b = byte(what);
      field_ = start;
      x |= uint64_t(b & 0x7f) << shift;
      if (!(b & 0x80)) return x;
    }
    fail(what, "varint longer than 64 bits");
  }
  std::span<const uint8_t> bytes(std::size_t n, const char* what) {
    field_ = pos_;
    if (n > b_.size() - pos_) fail(what, "the stream ends");
    const auto out = b_.subspan(pos_, n);
    pos_ += n;
    return out;
  }
  std::size_t remaining() const { return b_.size() - pos_; }
  // Names the byte where the field read last starts.
  [[noreturn]] void fail(const char* what, const std::string& problem) const {
    throw ParseError("connectivity stream, byte " + std::to_string(field_) + " (" + what + "): " + problem);
  }

 private:
  std::span<const uint8_t> b_;
  std::size_t pos_ = 0, field_ = 0;
};

}  // namespace surfvol::detail
