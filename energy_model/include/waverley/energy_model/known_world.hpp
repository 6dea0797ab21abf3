// A world with no uncertainty left: the vessel as one Monte Carlo draw (or the identified model)
// made it, and the weather as it turned out. What a planner that knew the truth would plan with:
// the campaigns' hindsight policy (the true draw) and today's fixed-margin practice (the nominal
// vessel in calm water), both through the ordinary planner.
#pragma once

#include "waverley/energy_model/scenario.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"

namespace waverley::energy {

// `vessel` with the hull derivatives, thruster power curves (scaled by the draw's power scale)
// and hotel load of `truth`, and every spread zero (coefficient sigmas, the identified
// covariance, the hotel's std and the battery capacity's std), so that any draw of it is `truth`.
// The environment of `truth` is not used (see known_environment).
protocol::Vessel known_vessel(const protocol::Vessel& vessel, const SampleModel& truth);

// `environment` with no forecast error: its means are the weather (the gust level stays, gusts
// are weather, not a forecast error).
protocol::Environment known_environment(protocol::Environment environment);

}  // namespace waverley::energy
