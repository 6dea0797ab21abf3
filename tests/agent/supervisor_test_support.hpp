// The supervisor tests' plan, options and a healthy tick (supervisor_test.cpp and
// supervisor_operator_hold_test.cpp work on the same numbers).
#pragma once

#include "waverley/agent/supervisor.hpp"

namespace waverley::agent::test {

// Trial battery H_b = N(302,400, 275^2); legs start -> T1 -> T2 -> T3 -> home with means
// 1000, 2000, 1500, 1200 J and sigmas 100, 150, 120, 100 J, so H_p = N(5700, 56,900) (sigma
// 238.5 J). Rewards 1, 2, 3.
inline SupervisorPlan plan() {
  SupervisorPlan p;
  p.tasks = {{"T1", 1.0, {1000.0, 100.0, {}}},
             {"T2", 2.0, {2000.0, 150.0, {}}},
             {"T3", 3.0, {1500.0, 120.0, {}}}};
  p.home_leg = {1200.0, 100.0, {}};
  p.battery = {302400.0, 275.0};
  return p;
}

// The paper's checks (the belief's are supervisor_belief_test.cpp's).
inline SupervisorOptions options() {
  SupervisorOptions o;
  o.checks = protocol::SupervisorChecks::kPaper;
  o.limit_voltage_v = 10.2;
  o.delta_b = 0.6;
  o.delta_p = 0.85;
  o.delta_t = 0.5;
  return o;
}

inline SupervisorInput healthy() {
  SupervisorInput in;
  in.voltage_v = 12.0;
  in.battery_energy_j = 1000.0;
  in.plan_energy_j = 1000.0;
  in.task_energy_j = 500.0;
  in.distance_remaining_m = 30.0;
  in.trajectory_length_m = 60.0;
  return in;
}

}  // namespace waverley::agent::test
