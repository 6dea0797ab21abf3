#include "context.hpp"

namespace waverley::server {

// Not served yet.
void add_replan_routes(ServerContext&) {}

}  // namespace waverley::server
