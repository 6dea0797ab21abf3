#include <gtest/gtest.h>

#include "waverley/core/threads.hpp"

namespace waverley::core {
namespace {

TEST(Threads, ZeroMeansTheHardwareAndIsNeverBelowOne) {
  EXPECT_GE(resolve_threads(0), 1);
  EXPECT_EQ(resolve_threads(3), 3);
  EXPECT_GE(resolve_threads(-1), 1);
}

}  // namespace
}  // namespace waverley::core
