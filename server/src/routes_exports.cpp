#include "context.hpp"

namespace waverley::server {

// Not served yet.
void add_export_routes(ServerContext&) {}

}  // namespace waverley::server
