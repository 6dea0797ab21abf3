// The generator's sequences are part of the answers (scenarios, solver runs): these values were
// taken from the two generators it replaces (energy_model's Rng(seed, stream) and the solver's
// Rng(seed)), so any change to the sequences fails here first.
#include <gtest/gtest.h>

#include "waverley/core/random.hpp"

namespace waverley::core {
namespace {

TEST(Random, PlainSeedMatchesTheSolversFormerGenerator) {
  Rng rng(42);
  EXPECT_EQ(rng.next(), 1546998764402558742ULL);
  EXPECT_EQ(rng.next(), 6990951692964543102ULL);
  EXPECT_EQ(rng.next(), 12544586762248559009ULL);
  EXPECT_EQ(rng.below(1000), 924);
  EXPECT_EQ(rng.between(5, 9), 9);
  EXPECT_EQ(rng.uniform_closed_open(), 0.76973946043424246);
}

TEST(Random, StreamSeedMatchesTheEnergyModelsFormerGenerator) {
  Rng rng(42, 7);
  EXPECT_EQ(rng.next(), 7287392996632778303ULL);
  EXPECT_EQ(rng.next(), 13286414262573841124ULL);
  EXPECT_EQ(rng.next(), 6928642563582079369ULL);
  EXPECT_EQ(rng.uniform(), 0.894568829117385);
  EXPECT_EQ(rng.normal(), -1.1831391380905698);
  EXPECT_EQ(rng.normal(), 1.0985773825756717);
}

TEST(Random, DrawsStayInTheirRanges) {
  Rng rng(1, 2);
  for (int k = 0; k < 10000; ++k) {
    const double u = rng.uniform();
    EXPECT_GT(u, 0.0);
    EXPECT_LT(u, 1.0);
    const double c = rng.uniform_closed_open();
    EXPECT_GE(c, 0.0);
    EXPECT_LT(c, 1.0);
    const int b = rng.between(-3, 3);
    EXPECT_GE(b, -3);
    EXPECT_LE(b, 3);
  }
}

}  // namespace
}  // namespace waverley::core
