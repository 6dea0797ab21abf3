// Ids of missions and campaigns: 128 random bits as 32 hex digits, so that an id cannot be
// guessed and knowing one says nothing about others.
#pragma once

#include <string>

namespace waverley::server {

std::string random_id();

}  // namespace waverley::server
