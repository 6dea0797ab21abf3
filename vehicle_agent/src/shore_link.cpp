#include "waverley/agent/shore_link.hpp"

#include "enum_table.hpp"

namespace waverley::agent {
namespace {

constexpr std::array<EnumName<LinkStatus>, 4> kLinkStatusNames{{
    {LinkStatus::kOk, "ok"},
    {LinkStatus::kUnreachable, "unreachable"},
    {LinkStatus::kRejected, "rejected"},
    {LinkStatus::kServerError, "server_error"},
}};

}  // namespace

const char* to_string(LinkStatus status) { return enum_name(kLinkStatusNames, status); }

}  // namespace waverley::agent
