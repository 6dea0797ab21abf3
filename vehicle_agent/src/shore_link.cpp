#include "waverley/agent/shore_link.hpp"

#include "waverley/core/enum_names.hpp"

namespace waverley::agent {
namespace {

constexpr core::EnumName<LinkStatus> kLinkStatusNames[] = {
    {LinkStatus::kOk, "ok"},
    {LinkStatus::kUnreachable, "unreachable"},
    {LinkStatus::kRejected, "rejected"},
    {LinkStatus::kServerError, "server_error"},
};

}  // namespace

constexpr const auto& enum_names(LinkStatus) { return kLinkStatusNames; }
const char* to_string(LinkStatus status) { return core::name_of(status).data(); }

}  // namespace waverley::agent
