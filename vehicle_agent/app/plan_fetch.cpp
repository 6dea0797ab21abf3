#include "plan_fetch.hpp"

#include "waverley/protocol/error.hpp"

#include <chrono>
#include <thread>

namespace waverley::agent {

nlohmann::json fetch_first_plan(ShoreLink& link, double timeout_s, double retry_s,
                                const std::function<void(const std::string&)>& note) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  const auto pause = std::chrono::duration<double>(retry_s);
  for (;;) {
    link.start_plan_fetch();
    std::optional<LinkReply> reply;
    while (!(reply = link.poll_plan())) {
      if (Clock::now() > deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (reply && reply->status == LinkStatus::kOk) return reply->body;
    const bool not_yet = reply && reply->http_status == 404;
    if (reply && reply->status == LinkStatus::kRejected && !not_yet) {
      throw Error(ErrorCode::kForbidden,
                  "the server refused the plan request (HTTP " +
                      std::to_string(reply->http_status) + "): " + reply->error,
                  "--token");
    }
    if (Clock::now() + pause > deadline) {
      throw Error(ErrorCode::kNotFound,
                  "no plan from the server within " + std::to_string(timeout_s) +
                      " s: " + (reply ? reply->error : std::string("no answer")),
                  "--server");
    }
    note(not_yet ? "no plan yet, asking again" : "no answer from the server, asking again");
    std::this_thread::sleep_for(pause);
  }
}

}  // namespace waverley::agent
