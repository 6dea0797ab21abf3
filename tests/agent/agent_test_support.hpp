// Shared helpers for the agent tests: the compiled-in vessel presets and a seeded normal source.
#pragma once

#include "waverley/protocol/mission_io.hpp"
#include "waverley/protocol/vessel.hpp"

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace waverley::agent::test {

inline protocol::Vessel preset(const std::string& name) {
  return protocol::parse_vessel(protocol::default_vessel_resolver()(name), name);
}

// Box-Muller on mt19937_64 (whose output is specified), so the noise is the same everywhere.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()(double sigma) {
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace waverley::agent::test
