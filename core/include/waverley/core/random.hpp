// Reproducible random numbers: xoshiro256** seeded through splitmix64, with the few draws the
// project needs written out (instead of <random> distributions, whose output is
// implementation-defined) so that a seed gives the same answer on every standard library and
// platform. The Monte Carlo draws and the solver's search both use it; their sequences are fixed
// by tests (tests/core/random_test.cpp).
#pragma once

#include <cmath>
#include <cstdint>

namespace waverley::core {

inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  // A plain seed: the four state words are the first four splitmix64 outputs of `seed`.
  explicit Rng(std::uint64_t seed) {
    for (auto& word : s_) word = splitmix64(seed);
  }
  // A stream per (seed, stream id): sample k of a Monte Carlo run uses stream k, so that the
  // draws do not depend on how samples are spread over threads.
  Rng(std::uint64_t seed, std::uint64_t stream)
      : Rng(seed ^ (stream * 0xd1b54a32d192ed03ULL + 0x8cb92ba72f3d8dd7ULL)) {}

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in (0, 1): never exactly 0, so log() is safe (the Monte Carlo draws).
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }
  // Uniform in [0, 1) on the 53-bit grid (the solver's acceptance tests and noise).
  double uniform_closed_open() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [0, n), 0 < n < 2^31 (multiply-shift on 32 bits; the bias is negligible here).
  int below(int n) {
    return static_cast<int>(((next() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }
  int between(int lo, int hi) { return lo + below(hi - lo + 1); }  // inclusive

  // Standard normal by Box-Muller; the second value of each pair is kept for the next call.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double radius = std::sqrt(-2.0 * std::log(uniform()));
    const double angle = 6.283185307179586 * uniform();
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace waverley::core
