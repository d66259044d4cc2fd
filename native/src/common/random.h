// Internal: a small, fully specified random number generator (SplitMix64,
// Steele, Lea & Flood 2014). The standard library's distributions differ
// between implementations; this makes seeded test data the same everywhere.
#pragma once
#include <cstdint>

namespace surfvol::detail {

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}

  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }

 private:
  uint64_t state_;
};

// Derives an independent seed from a seed and a tag (e.g. a trial number).
inline uint64_t mix_seed(uint64_t seed, uint64_t tag) { return SplitMix64(seed ^ (tag * 0xd1b54a32d192ed03ULL)).next(); }

}  // namespace surfvol::detail
