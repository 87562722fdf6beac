// A design's figures over several episodes (docs/design.md 7.3: judge a design by the mean and the
// minimum over at least 10 unseen initial-angle seeds, with its power and thermal load).
#pragma once

#include <span>

#include <nlohmann/json.hpp>

#include "host/config/run_config.h"
#include "host/sim/episode_runner.h"

namespace ep {

struct EpisodeSummary {
  int episodes = 0;
  double mean_distance_m = 0;
  double min_distance_m = 0;
  double mean_reward = 0;
  double mean_energy_penalty = 0;
  double mean_torque_penalty = 0;
  double mean_steps = 0;
  bool any_fell = false;
  bool all_succeeded = true;
  double success_rate = 0;
  double fall_rate = 0;
  double mean_lateral_drift_m = 0;  // mean of |lateral drift|
  double max_lateral_drift_m = 0;   // largest |lateral drift|
  double mean_power_w = 0;          // motors' mean absolute mechanical power, averaged
  double peak_power_w = 0;          // largest instantaneous motor power of any episode
  JointArray rms_torque_nm{};       // per joint, over all episodes' time (weighted by steps)
  bool within_rated_torque = true;  // every joint's RMS torque <= its rated torque
};

EpisodeSummary summarize_episodes(std::span<const EpisodeResult> results,
                                  const ActuatorConfig& actuator);

// {"mean_distance_m", "min_distance_m", "mean_reward", "success_rate", "fall_rate",
//  "lateral_drift_m", "max_lateral_drift_m", "mean_power_w", "peak_power_w",
//  "rms_torque_nm": {joint: value}, "within_rated_torque"}
nlohmann::json episode_summary_json(const EpisodeSummary& summary);

}  // namespace ep
