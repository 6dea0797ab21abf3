// The Monte Carlo draws' generator: waverley/core/random.hpp (xoshiro256** seeded through
// splitmix64, Box-Muller normals), named here as the energy model's modules and their users
// have always called it.
#pragma once

#include "waverley/core/random.hpp"

namespace waverley::energy {

using core::Rng;
using core::splitmix64;

}  // namespace waverley::energy
