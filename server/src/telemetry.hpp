// Vehicle telemetry and events in the server: the document, its validation and its limits live
// in protocol/telemetry.hpp (the vehicles share them). Private to server/src.
#pragma once

#include "waverley/protocol/telemetry.hpp"

namespace waverley::server {

class ServerContext;

using protocol::kDefaultTelemetryPage;
using protocol::kMaxTelemetryPage;
using protocol::TelemetryRecord;

// GET /v1/missions/{id}/events (server-sent events); routes_events.cpp.
void add_event_routes(ServerContext& ctx);

}  // namespace waverley::server
