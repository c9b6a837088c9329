#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace semloc {

// semloc's own seeded generator (SplitMix64): tiny, fast, and the same sequence on every
// platform and standard library (std::*_distribution are implementation-defined), so RANSAC,
// sampling and noise repeat bit for bit for a given seed.
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}

  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  // Uniform integer in [0, n) (n > 0): modulo with rejection of the biased top range.
  uint64_t below(uint64_t n) {
    const uint64_t threshold = (0 - n) % n;  // = 2^64 mod n
    for (;;) {
      const uint64_t r = next();
      if (r >= threshold) return r % n;
    }
  }
  // Uniform index in [0, n); 0 when n == 0.
  size_t uniformIndex(size_t n) { return n == 0 ? 0 : static_cast<size_t>(below(n)); }

  // Uniform double in [0, 1).
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  // Standard normal (Box-Muller).
  double normal() {
    const double u1 = 1.0 - uniform01(), u2 = uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint64_t state_;
};
using SplitMix64 = Random;

// Mixes a base seed with an index (e.g. a frame number) into an independent stream seed.
inline uint64_t mixSeed(uint64_t seed, uint64_t index) {
  Random r(seed ^ (index * 0xD1B54A32D192ED03ull));
  return r.next();
}

}  // namespace semloc
