// Names of the mission enums as they appear on the wire.
#include "waverley/protocol/mission.hpp"

namespace waverley::protocol {

std::string_view to_string(TaskKind k) {
  switch (k) {
    case TaskKind::kWaypoint:
      return "waypoint";
    case TaskKind::kHold:
      return "hold";
  }
  return "waypoint";
}

std::string_view to_string(TrajectoryMode m) {
  switch (m) {
    case TrajectoryMode::kPaper:
      return "paper";
    case TrajectoryMode::kRealistic:
      return "realistic";
    case TrajectoryMode::kFlight:
      return "flight";
  }
  return "paper";
}

std::optional<TrajectoryMode> trajectory_mode(std::string_view name) {
  for (TrajectoryMode m :
       {TrajectoryMode::kPaper, TrajectoryMode::kRealistic, TrajectoryMode::kFlight}) {
    if (to_string(m) == name) return m;
  }
  return std::nullopt;
}

std::string_view to_string(RiskMode m) {
  switch (m) {
    case RiskMode::kExpected:
      return "expected";
    case RiskMode::kGaussian:
      return "gaussian";
    case RiskMode::kScenarios:
      return "scenarios";
  }
  return "expected";
}

}  // namespace waverley::protocol
