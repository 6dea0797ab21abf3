// Operator commands in the server: the document and its validation live in protocol/command.hpp.
// Private to server/src.
#pragma once

#include "waverley/protocol/command.hpp"

#include <cstddef>

namespace waverley::server {

using protocol::parse_command;

// Commands per GET page (the vehicle pages on with ?after= the last seq).
inline constexpr std::size_t kCommandPage = 100;

}  // namespace waverley::server
