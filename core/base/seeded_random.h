// SeededRandom: a small, fast, well-mixed 64-bit generator (SplitMix64) whose
// output is defined by its arithmetic alone, so anything drawn from it (studio
// clips, room layouts, the engine's latent codes) is reproducible bit for bit
// on every platform. The standard library's distributions are not: their
// results differ between implementations.
//
// Thread safety: a value type; one instance per thread (or per character).
#ifndef SAMP_CORE_BASE_SEEDED_RANDOM_H_
#define SAMP_CORE_BASE_SEEDED_RANDOM_H_

#include <cmath>
#include <cstdint>

namespace samp::base {

class SeededRandom {
 public:
  explicit SeededRandom(uint64_t seed) : state_(seed) {}

  uint64_t NextBits() {
    // SplitMix64 (Steele, Lea and Flood, 2014): a Weyl sequence through a
    // 64-bit finaliser.
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1) with 24 random bits (exact in float).
  float Uniform() { return static_cast<float>(NextBits() >> 40) * (1.0f / 16777216.0f); }
  // Uniform in [lo, hi).
  float Uniform(float lo, float hi) { return lo + (hi - lo) * Uniform(); }
  // An integer in [lo, hi], lo <= hi (the modulo's bias, about (hi - lo) / 2^64,
  // is far below anything a caller could notice).
  int UniformInt(int lo, int hi) {
    return lo + static_cast<int>(NextBits() % static_cast<uint64_t>(hi - lo + 1));
  }
  // A standard normal draw (Box-Muller on two 53-bit uniforms, computed in
  // double: one draw per call, the second value is discarded so the stream
  // position depends only on the number of calls).
  float Normal() {
    const double u1 = (static_cast<double>(NextBits() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
    const double u2 = static_cast<double>(NextBits() >> 11) * (1.0 / 9007199254740992.0);
    return static_cast<float>(std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2));
  }

 private:
  uint64_t state_;
};

}  // namespace samp::base

#endif  // SAMP_CORE_BASE_SEEDED_RANDOM_H_
