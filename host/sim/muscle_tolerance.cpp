#include "host/sim/muscle_tolerance.h"

#include <string>

namespace ep {
namespace {

nlohmann::json tolerances_json(const LegTolerances& tolerances) {
  nlohmann::json rows = nlohmann::json::array();
  for (int row = 0; row < body::kMusclesPerLeg; ++row) {
    const MuscleTolerance& muscle = tolerances[std::size_t(row)];
    rows.push_back({{"name", std::string(body::kMuscleNames[std::size_t(row)])},
                    {"spring_rate_percent", muscle.spring_rate_percent},
                    {"natural_length_mm", muscle.natural_length_mm},
                    {"pulley_radius_mm", muscle.pulley_radius_mm}});
  }
  return rows;
}

}  // namespace

nlohmann::json tolerance_result_json(const ToleranceResult& result) {
  const auto check_json = [](const ToleranceCheck& check) {
    return nlohmann::json{{"factor", check.factor},
                          {"success_rate", check.success_rate},
                          {"mean_distance_m", check.mean_distance_m},
                          {"min_distance_m", check.min_distance_m}};
  };
  nlohmann::json checks = nlohmann::json::array();
  for (const ToleranceCheck& check : result.checks) checks.push_back(check_json(check));
  return {{"swept", tolerances_json(result.swept)},
          {"stated", tolerances_json(result.stated)},
          {"checks", checks},
          {"on_drawn_robots",
           {{"exact_muscles", check_json(result.drawn_exact_muscles)},
            {"stated_tolerances", check_json(result.drawn_stated_tolerances)}}},
          {"postures", result.postures},
          {"robots", result.robots},
          {"first_robot_seed", result.first_robot_seed},
          {"required_success_rate", result.required_success_rate},
          {"met", result.met},
          {"episode_count", result.episodes}};
}

}  // namespace ep
