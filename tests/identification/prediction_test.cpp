// A plan from the identified vessel predicts held-out flights (other missions, other seeds)
// better than the prior vessel does: identified from two flights of the medium mission, then
// compared on two survey lines flown by the same true vessel, per task (each task's measured
// energy from its task_done event against the matrix mean of the leg flown) and in total.
#include "identification_support.hpp"
#include "waverley/energy_model/mission_matrix.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace waverley::identification_test {
namespace {

struct TaskEnergy {
  std::string from, to;
  double measured_j = 0.0;
};

// The tasks of one held-out flight, in the order flown, with what each cost the battery.
std::vector<TaskEnergy> fly_held_out(const protocol::Mission& mission, std::uint64_t seed) {
  mission_sim::MissionSimOptions o;
  o.agent.delta_b = o.agent.delta_p = o.agent.delta_t = o.agent.delta_r = -1.0;
  o.agent.shore_range_m = 0.0;
  o.plant.seed = seed;
  o.plant.draw_true_model = false;
  std::vector<TaskEnergy> tasks;
  std::string previous = "home";
  mission_sim::simulate_mission(mission, o, [&](const nlohmann::json& e) {
    if (e.value("kind", "") != "task_done") return;
    tasks.push_back({previous, e["task"], e["energy_j"]});
    previous = e["task"];
  });
  return tasks;
}

// Each flown leg's expected energy from `vessel`'s scenario matrix of the same mission.
std::vector<double> predicted(protocol::Mission mission, const protocol::Vessel& vessel,
                              const std::vector<TaskEnergy>& flown) {
  const double cruise = mission.vehicles[0].vessel.control.cruise_speed_mps;
  mission.vehicles[0].vessel = vessel;
  mission.vehicles[0].vessel.control.cruise_speed_mps = cruise;
  const energy::ScenarioMatrix matrix = energy::build_mission_matrix(mission, 0);
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < matrix.nodes().size(); ++i) {
    index[matrix.nodes()[i].id] = static_cast<int>(i);
  }
  std::vector<double> out;
  for (const TaskEnergy& t : flown) out.push_back(matrix.mean(index.at(t.from), index.at(t.to)));
  return out;
}

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return x.empty() ? 0.0 : x[x.size() / 2];
}

TEST(IdentifiedVessel, PredictsHeldOutFlightsBetterThanThePrior) {
  const protocol::Vessel prior = preset("waverley-asv");
  const protocol::Vessel truth = true_asv();
  testing::TempDir dir;
  std::vector<energy::VehicleLog> logs;
  const double speeds[] = {0.5, 0.7};
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const std::string d = dir.string() + "/train" + std::to_string(seed);
    fly(calm_mission("waverley-medium", truth, speeds[seed - 1]), seed, d);
    logs.push_back(energy::read_vehicle_log(d, prior.thrusters.size()));
  }
  const energy::IdentificationResult identified = energy::identify_vessel(logs, prior);

  std::vector<double> prior_error, identified_error;
  double measured_total = 0.0, prior_total = 0.0, identified_total = 0.0;
  for (const auto& [name, seed] : {std::pair{"east", 11}, std::pair{"north-west", 12}}) {
    const protocol::Mission mission = std::string(name) == "east"
                                          ? survey_line(truth, 8, 40.0, 0.0)
                                          : survey_line(truth, 6, 60.0, 135.0);
    const std::vector<TaskEnergy> flown = fly_held_out(mission, static_cast<std::uint64_t>(seed));
    ASSERT_GE(flown.size(), 4u) << name;
    const std::vector<double> from_prior = predicted(mission, prior, flown);
    const std::vector<double> from_identified = predicted(mission, identified.vessel, flown);
    for (std::size_t i = 0; i < flown.size(); ++i) {
      prior_error.push_back(std::abs(flown[i].measured_j - from_prior[i]));
      identified_error.push_back(std::abs(flown[i].measured_j - from_identified[i]));
      measured_total += flown[i].measured_j;
      prior_total += from_prior[i];
      identified_total += from_identified[i];
    }
  }
  ::testing::Test::RecordProperty("median_error_prior_j", std::to_string(median(prior_error)));
  ::testing::Test::RecordProperty("median_error_identified_j",
                                  std::to_string(median(identified_error)));
  ::testing::Test::RecordProperty("total_relative_error_prior",
                                  std::to_string(prior_total / measured_total - 1.0));
  ::testing::Test::RecordProperty("total_relative_error_identified",
                                  std::to_string(identified_total / measured_total - 1.0));
  // The prior misses the hull's drag and the thrusters' draw by a third of every task; the
  // identified vessel must get each task, and the two flights together, within a few percent.
  EXPECT_LT(median(identified_error), 0.25 * median(prior_error));
  EXPECT_LT(std::abs(identified_total - measured_total),
            0.25 * std::abs(prior_total - measured_total));
  EXPECT_LT(std::abs(identified_total / measured_total - 1.0), 0.03);
}

}  // namespace
}  // namespace waverley::identification_test
