#include "waverley/agent/agent_runner.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace waverley::agent {

bool RunOptions::IsValid(std::string* error) const {
  if (!std::isfinite(speedup)) {
    if (error) *error = "speedup must be finite";
    return false;
  }
  if (!(std::isfinite(max_duration_s) && max_duration_s > 0.0)) {
    if (error) *error = "max_duration_s must be > 0";
    return false;
  }
  return true;
}

double run_agent(Agent& agent, const RunOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("run options: " + error);
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const double dt = 1.0 / agent.rate_hz();
  double t = 0.0;
  // Tick k at k dt exactly (no accumulated rounding over an hour of ticks).
  for (long k = 0; agent.running(); ++k) {
    t = static_cast<double>(k) * dt;
    if (t > options.max_duration_s) {
      agent.stop(t, "time limit");
      break;
    }
    if (options.stop_requested && options.stop_requested->load()) {
      agent.stop(t, "stop requested");
      break;
    }
    if (options.speedup > 0.0) {
      std::this_thread::sleep_until(start +
                                    std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(t / options.speedup)));
    }
    agent.tick(t);
    if (options.after_tick) options.after_tick(agent, t);
  }
  return t;
}

}  // namespace waverley::agent
