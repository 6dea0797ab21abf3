// Operations endpoints: health check, metrics, the API description.
#include "context.hpp"

namespace waverley::server {

void add_ops_routes(ServerContext& ctx) {
  // Cheap on purpose (no store access, no solve): load balancers poll it.
  ctx.route("/healthz", "GET", [&ctx](const httplib::Request&, httplib::Response& res) {
    if (ctx.draining) {
      send_error(res, ErrorCode::kDraining, "the server is shutting down");
      return;
    }
    send_json(res, 200, {{"status", "ok"}});
  });
}

}  // namespace waverley::server
