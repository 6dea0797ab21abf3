// The first plan: asked for until the server has one (it may still be planning), or a timeout.
#pragma once

#include "waverley/agent/shore_link.hpp"

#include <functional>
#include <string>

namespace waverley::agent {

// Polls `link` for this vehicle's plan, retrying every `retry_s` (wall) on no answer, a server
// error or 404 (not planned yet), until `timeout_s`. Throws waverley::Error when refused
// (401/403/...) or out of time. `note` hears about each retry.
nlohmann::json fetch_first_plan(ShoreLink& link, double timeout_s, double retry_s,
                                const std::function<void(const std::string&)>& note);

}  // namespace waverley::agent
