#include "random_id.hpp"

#include <iomanip>
#include <mutex>
#include <random>
#include <sstream>

namespace waverley::server {

std::string random_id() {
  static std::mutex mutex;
  static std::random_device device;
  std::lock_guard lock(mutex);
  std::ostringstream out;
  for (int i = 0; i < 4; ++i) out << std::hex << std::setw(8) << std::setfill('0') << device();
  return out.str();
}

}  // namespace waverley::server
