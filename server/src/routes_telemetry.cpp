#include "context.hpp"

namespace waverley::server {

// Not served yet.
void add_telemetry_routes(ServerContext&) {}

}  // namespace waverley::server
