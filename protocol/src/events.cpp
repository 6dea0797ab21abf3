#include "waverley/protocol/events.hpp"

namespace waverley::protocol {

nlohmann::json event_json(EventKind kind, nlohmann::json fields) {
  nlohmann::json event = fields.is_object() ? std::move(fields) : nlohmann::json::object();
  event["kind"] = std::string(event_name(kind));
  return event;
}

}  // namespace waverley::protocol
