#include "waverley/agent/allocation.hpp"

namespace waverley::agent {

bool AllocatorOptions::IsValid(std::string* /*error*/) const { return true; }

ModeAllocator::ModeAllocator(const protocol::Vessel& vessel, AllocatorOptions options)
    : options_(options),
      autopilot_(vessel, AllocationMode::kAutopilot),
      dp_(vessel, AllocationMode::kDynamicPositioning) {}

const energy::ThrusterSet& ModeAllocator::set(AllocationMode mode) const {
  return mode == AllocationMode::kAutopilot ? autopilot_ : dp_;
}

ThrustCommand ModeAllocator::allocate(AllocationMode mode, const Eigen::Vector3d& tau) const {
  const energy::ThrusterSet& s = set(mode);
  ThrustCommand out;
  out.mode = mode;
  out.tau_demand = tau;
  out.thrust_n = options_.exact_tracking ? s.allocate_thrust(tau) : s.qp_thrust(tau);
  out.tau_achieved = s.configuration() * out.thrust_n;
  const int n = s.size();
  out.duty.resize(n);
  for (int i = 0; i < n; ++i) {
    const double f = out.thrust_n(i);
    out.duty(i) = s.duty_cycle(i, f);
    const protocol::Thruster& t = s.thrusters()[i];
    if (f <= t.f_min_n || f >= t.f_max_n) out.saturated = true;
  }
  out.power_w = s.electrical_power_w(out.thrust_n);
  return out;
}

}  // namespace waverley::agent
