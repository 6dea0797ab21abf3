#include "waverley/core/threads.hpp"

#include <algorithm>
#include <thread>

namespace waverley::core {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace waverley::core
