// OpenAPI component schemas of vessel documents (as examples/vessels/ and
// protocol/include/waverley/protocol/vessel.hpp) and the stored vessel profiles.
#include "openapi_builders.hpp"

namespace waverley::server::openapi {
namespace {

J numbers(const std::string& description) { return map_of(number(), description); }

J thruster() {
  return object({{"name", string()},
                 {"x_m", number()},
                 {"y_m", number()},
                 {"f_min_n", number()},
                 {"f_max_n", number()},
                 {"time_constant_s", number()},
                 {"azimuth_rad", number()},
                 {"power", numbers("Power curve: k_forward, k_reverse, exponent, dead_band_n.")},
                 {"command", with_description(map_of({{"type", {"string", "number"}}}, ""),
                                              "Command map: law (linear|square_root), k1, k0, "
                                              "k1_reverse, dead_band, full_scale.")}},
                {"name"});
}

J control() {
  J c = map_of({{"type", {"number", "object"}}, {"additionalProperties", number()}},
               "Speeds, rates, radii (numbers) and the PID gains surge, yaw, dp_surge, dp_sway, "
               "dp_yaw ({kp, ki, kd, output_limit}).");
  return c;
}

J uncertainty() {
  return object({{"added_mass_sigma", number()},
                 {"damping_sigma", number()},
                 {"power_curve_sigma", number()},
                 {"hotel_sigma", number()},
                 {"identified",
                  object({{"parameters", array_of(string())}, {"covariance", matrix_of(number())}},
                         {"parameters", "covariance"})}});
}

}  // namespace

void add_vessel_schemas(J& s) {
  s["Vessel"] = with_description(
      object({{"version", integer("Vessel format version (1).")},
              {"name", string()},
              {"description", string()},
              {"hull", numbers("3-DOF rigid body, added-mass and damping derivatives, areas.")},
              {"thrusters", array_of(thruster())},
              {"allocation",
               map_of(map_of(array_of(number()), "azimuth_rad, thrust_weight, slack_weight."),
                      "Allocation configurations by name (autopilot, dynamic_positioning).")},
              {"hotel", numbers("Hotel load mean_w, std_w.")},
              {"battery", numbers("capacity_j, capacity_std_j and voltages.")},
              {"control", control()},
              {"uncertainty", uncertainty()},
              {"provenance",
               map_of({{"type", {"string", "array"}}, {"items", string()}},
                      "source, and lists of what was measured, identified, derived, assumed.")}},
             {"name", "hull", "thrusters", "allocation", "hotel", "battery", "control"}),
      "A vessel file: hull, thrusters with power curves and command maps, allocation "
      "configurations, hotel load, battery, control, uncertainty (group sigmas and an optional "
      "identified block: parameters and their log-space covariance) and provenance.");
  s["VesselStored"] = object({{"name", string()},
                              {"status", {{"enum", {"stored", "unchanged"}}}},
                              {"created", integer("Unix seconds the profile was first stored.")}},
                             {"name", "status", "created"}, true);
  s["VesselList"] =
      object({{"vessels", array_of(object({{"name", string()},
                                           {"source", {{"enum", {"preset", "stored"}}}},
                                           {"description", string()},
                                           {"created", nullable(integer("Unix seconds; null for "
                                                                        "presets."))}},
                                          {"name", "source"}, true))}},
             {"vessels"}, true);
}

}  // namespace waverley::server::openapi
