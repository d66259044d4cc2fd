// Internal: adaptive binary range coder (the binary arithmetic coder of
// F&AC, thesis 4.3.2 after Moffat, Neal, Witten 1998), in the LZMA style:
// 32-bit range, carry propagation through a cached byte, and 11-bit
// probabilities that move 1/32 of the way towards each coded bit. The
// leading byte of LZMA's output is always zero and is not stored.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

namespace surfvol::detail {

// P(bit = 0) in units of 2^-11, starting at 1/2.
struct BitModel {
  uint16_t p0 = 1024;
};

inline constexpr int kModelBits = 11, kAdaptShift = 5;
inline constexpr uint32_t kTop = 1u << 24;

// The adaptation stops 31/2048 short of certainty (p0 stays in [31, 2017]),
// so every decision shrinks the range by at least 1.5%, that is by at least
// 0.022 bits, and the decoder reads a byte per 8 bits of shrinkage: `bytes`
// bytes of payload hold at most this many decisions. The stream header is
// checked against it, so that a short stream cannot claim (and make the
// decoder allocate for) millions of nodes.
inline constexpr uint64_t max_decisions(uint64_t bytes) { return 364 * (bytes + 1); }

// The probability range of max_decisions, for coders that bring their own
// probability (context_code.cpp mixes several models).
inline constexpr uint32_t kMinP0 = 31, kMaxP0 = (1u << kModelBits) - 31;

class RangeEncoder {
 public:
  void encode(BitModel& m, bool bit) {
    encode_with(m.p0, bit);
    m.p0 = bit ? uint16_t(m.p0 - (m.p0 >> kAdaptShift)) : uint16_t(m.p0 + (((1u << kModelBits) - m.p0) >> kAdaptShift));
  }
  // A bit with P(0) = p0 / 2^11, p0 in [kMinP0, kMaxP0].
  void encode_with(uint32_t p0, bool bit) {
    const uint32_t bound = (range_ >> kModelBits) * p0;
    if (!bit) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    while (range_ < kTop) {
      range_ <<= 8;
      shift_low();
    }
  }
  std::vector<uint8_t> finish() {
    for (int i = 0; i < 5; ++i) shift_low();
    return std::move(out_);
  }

 private:
  uint64_t low_ = 0;
  uint32_t range_ = 0xffffffffu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;
  bool first_ = true;  // the always-zero leading byte
  std::vector<uint8_t> out_;

  void shift_low() {
    if (uint32_t(low_) < 0xff000000u || (low_ >> 32) != 0) {
      const auto carry = uint8_t(low_ >> 32);
      uint8_t byte = cache_;
      do {
        if (!first_) out_.push_back(uint8_t(byte + carry));
        first_ = false;
        byte = 0xff;
      } while (--cache_size_ != 0);
      cache_ = uint8_t(low_ >> 24);
    }
    ++cache_size_;
    low_ = (low_ & 0x00ffffffu) << 8;
  }
};

// The bit-history context of F&AC (arithmetic_code.cpp): every bit is coded
// with the adaptive model chosen by the 8 bits before it.
class HistoryModel {
 public:
  static constexpr int history_bits = 8;
  BitModel& model() { return models_[history_]; }
  void push(bool bit) { history_ = uint32_t(((history_ << 1) | (bit ? 1 : 0)) & ((1u << history_bits) - 1)); }

 private:
  BitModel models_[1u << history_bits];
  uint32_t history_ = 0;
};

class RangeDecoder {
 public:
  explicit RangeDecoder(std::span<const uint8_t> bytes) : p_(bytes.data()), end_(bytes.data() + bytes.size()) {
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next_byte();
  }
  bool decode(BitModel& m) {
    const bool bit = decode_with(m.p0);
    m.p0 = bit ? uint16_t(m.p0 - (m.p0 >> kAdaptShift)) : uint16_t(m.p0 + (((1u << kModelBits) - m.p0) >> kAdaptShift));
    return bit;
  }
  bool decode_with(uint32_t p0) {
    const uint32_t bound = (range_ >> kModelBits) * p0;
    bool bit;
    if (code_ < bound) {
      range_ = bound;
      bit = false;
    } else {
      code_ -= bound;
      range_ -= bound;
      bit = true;
    }
    while (range_ < kTop) {
      range_ <<= 8;
      code_ = (code_ << 8) | next_byte();
    }
    return bit;
  }
  // True once the decoder needed bytes beyond the input (a valid stream
  // never does: the encoder flushes everything the decoder will read).
  bool exhausted() const { return overrun_; }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
  uint32_t range_ = 0xffffffffu, code_ = 0;
  bool overrun_ = false;

  uint32_t next_byte() {
    if (p_ < end_) return *p_++;
    overrun_ = true;
    return 0;
  }
};

// A bit stream through the range coder with the history contexts: F&AC's
// bits, and the tree bits and unary offsets of tree first and of the
// separate streams.
class HistoryBitWriter {
 public:
  void put(bool bit) {
    rc_.encode(m_.model(), bit);
    m_.push(bit);
  }
  std::vector<uint8_t> finish() { return rc_.finish(); }

 private:
  RangeEncoder rc_;
  HistoryModel m_;
};

class HistoryBitReader {
 public:
  explicit HistoryBitReader(std::span<const uint8_t> bytes) : rc_(bytes) {}
  bool get() {
    const bool bit = rc_.decode(m_.model());
    m_.push(bit);
    return bit;
  }
  // True once the input ran out (see RangeDecoder::exhausted).
  bool exhausted() const { return rc_.exhausted(); }

 private:
  RangeDecoder rc_;
  HistoryModel m_;
};

}  // namespace surfvol::detail
