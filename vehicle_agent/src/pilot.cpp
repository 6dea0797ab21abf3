#include "waverley/agent/pilot.hpp"

namespace waverley::agent {
namespace {

LosOptions los_options(const protocol::Vessel& vessel, LosLaw law) {
  LosOptions o = LosOptions::FromVessel(vessel);
  o.law = law;
  return o;
}

}  // namespace

Pilot::Pilot(const protocol::Vessel& vessel, LosLaw law)
    : los_(los_options(vessel, law)),
      autopilot_(AutopilotOptions::FromVessel(vessel)),
      dp_(DpOptions::FromVessel(vessel)),
      allocator_(vessel) {}

void Pilot::transit(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  los_.set_target(from, to);
  autopilot_.reset();
  dp_.reset();
  manoeuvre_ = Manoeuvre::kTransit;
}

void Pilot::hold(const Eigen::Vector3d& pose) {
  hold_pose_ = pose;
  autopilot_.reset();
  dp_.reset();
  manoeuvre_ = Manoeuvre::kHold;
}

void Pilot::stop() { manoeuvre_ = Manoeuvre::kStopped; }

ThrustCommand Pilot::idle() const {
  return allocator_.allocate(AllocationMode::kAutopilot, Eigen::Vector3d::Zero());
}

PilotStep Pilot::step(const Eigen::Vector3d& eta, const Eigen::Vector3d& nu, double dt) {
  PilotStep out;
  switch (manoeuvre_) {
    case Manoeuvre::kTransit: {
      const LosOutput g = los_.update(eta.head<2>(), eta.z(), nu.x());
      if (g.reached || g.finished) {
        out.arrived = true;
        out.command = idle();
        break;
      }
      out.command =
          allocator_.allocate(AllocationMode::kAutopilot,
                              autopilot_.update(g.u_d, nu.x(), g.psi_d, eta.z(), nu.z(), dt));
      break;
    }
    case Manoeuvre::kHold:
      out.command = allocator_.allocate(AllocationMode::kDynamicPositioning,
                                        dp_.update(hold_pose_, eta, nu, dt));
      break;
    case Manoeuvre::kStopped:
      out.command = idle();
      break;
  }
  return out;
}

}  // namespace waverley::agent
