// The server's JSON text: numbers in shortest round-trip form (protocol/json_text.hpp).
#pragma once

#include "waverley/protocol/json_text.hpp"

namespace waverley::server {

using protocol::json_text;

}  // namespace waverley::server
