#include "waverley/agent/shore_link.hpp"

namespace waverley::agent {

const char* to_string(LinkStatus status) {
  switch (status) {
    case LinkStatus::kOk:
      return "ok";
    case LinkStatus::kUnreachable:
      return "unreachable";
    case LinkStatus::kRejected:
      return "rejected";
    case LinkStatus::kServerError:
      return "server_error";
  }
  return "unknown";
}

}  // namespace waverley::agent
