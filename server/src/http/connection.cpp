#include "connection.hpp"

namespace waverley::server::http {
namespace {

// A connection answered with "close" is read and discarded for this long after its answer, so
// that unread request bytes do not turn the close into a reset that destroys the answer.
constexpr auto kLinger = std::chrono::seconds(2);

}  // namespace

std::chrono::steady_clock::duration wait_limit(const Connection& c, const HttpLimits& limits) {
  switch (c.phase) {
    case Phase::kReading:
      switch (c.parser.state()) {
        case RequestParser::State::kHead:
          return limits.head_timeout;
        case RequestParser::State::kBody:
          return limits.body_timeout;
        default:
          return limits.idle_timeout;
      }
    case Phase::kWriting:
      return limits.write_timeout;
    case Phase::kLingering:
      return kLinger;
    default:
      return std::chrono::steady_clock::duration::max();
  }
}

}  // namespace waverley::server::http
