// The vehicle's pilot: guidance and control for one manoeuvre at a time, from the navigation
// estimate to thruster commands. A transit is LOS guidance with the autopilot PIDs on the
// autopilot azimuths; a hold is dynamic positioning at a pose on the DP azimuths; stopped is zero
// thrust. Each new manoeuvre restarts the controllers. The pilot decides nothing about the plan:
// it reports arriving, and its owner (the onboard agent, or the planner's flight model, which flies
// the same pilot over the model vessel) chooses what comes next.
#pragma once

#include "waverley/agent/allocation.hpp"
#include "waverley/agent/autopilot.hpp"
#include "waverley/agent/dp_controller.hpp"
#include "waverley/agent/los_guidance.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

namespace waverley::agent {

enum class Manoeuvre { kStopped, kTransit, kHold };

struct PilotStep {
  ThrustCommand command;
  // A transit entered its waypoint's radius of acceptance on this step. The command is then zero
  // thrust (autopilot azimuths): the owner picks the next manoeuvre and may step again.
  bool arrived = false;
};

class Pilot {
 public:
  // Throws waverley::Error for a vessel whose allocation configurations are invalid.
  explicit Pilot(const protocol::Vessel& vessel, LosLaw law = LosLaw::kPurePursuit);

  // LOS from `from` to `to` with the autopilot.
  void transit(const Eigen::Vector2d& from, const Eigen::Vector2d& to);
  // Station keeping at pose [x, y, psi] with DP.
  void hold(const Eigen::Vector3d& pose);
  void stop();

  // One control step of length dt from the estimate eta = [x, y, psi], nu = [u, v, r].
  PilotStep step(const Eigen::Vector3d& eta, const Eigen::Vector3d& nu, double dt);
  // Whether step() at this estimate would report arriving (changes nothing): the owner can pick
  // the next manoeuvre before the step that flies it.
  bool arriving(const Eigen::Vector3d& eta) const {
    return manoeuvre_ == Manoeuvre::kTransit && los_.reaches_at(eta.head<2>());
  }
  // Zero thrust on the autopilot azimuths.
  ThrustCommand idle() const;

  Manoeuvre manoeuvre() const { return manoeuvre_; }
  const Eigen::Vector3d& hold_pose() const { return hold_pose_; }
  const LosGuidance& guidance() const { return los_; }
  int thrusters() const { return allocator_.thrusters(); }

 private:
  LosGuidance los_;
  Autopilot autopilot_;
  DpController dp_;
  ModeAllocator allocator_;
  Manoeuvre manoeuvre_ = Manoeuvre::kStopped;
  Eigen::Vector3d hold_pose_ = Eigen::Vector3d::Zero();
};

}  // namespace waverley::agent
