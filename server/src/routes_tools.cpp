#include "context.hpp"

namespace waverley::server {

// Not served yet.
void add_tool_routes(ServerContext&) {}

}  // namespace waverley::server
