#include "host/sim/episode_summary.h"

#include <algorithm>
#include <cmath>

#include "host/sim/episode_result_json.h"

namespace ep {

EpisodeSummary summarize_episodes(std::span<const EpisodeResult> results,
                                  const ActuatorConfig& actuator) {
  EpisodeSummary summary;
  summary.episodes = int(results.size());
  if (results.empty()) return summary;
  const double count = double(results.size());
  summary.min_distance_m = results.front().distance_m;
  JointArray squared_sum{};
  double step_sum = 0;
  int successes = 0;
  int falls = 0;
  for (const EpisodeResult& result : results) {
    summary.mean_distance_m += result.distance_m / count;
    summary.min_distance_m = std::min(summary.min_distance_m, result.distance_m);
    summary.mean_reward += result.reward / count;
    summary.mean_energy_penalty += result.energy_penalty / count;
    summary.mean_torque_penalty += result.torque_penalty / count;
    summary.mean_steps += double(result.steps) / count;
    summary.any_fell = summary.any_fell || result.fell;
    summary.all_succeeded = summary.all_succeeded && result.success;
    successes += result.success;
    falls += result.fell;
    summary.mean_lateral_drift_m += std::abs(result.lateral_drift_m) / count;
    summary.max_lateral_drift_m =
        std::max(summary.max_lateral_drift_m, std::abs(result.lateral_drift_m));
    summary.mean_power_w += result.mean_motor_power_w / count;
    summary.peak_power_w = std::max(summary.peak_power_w, result.peak_motor_power_w);
    for (std::size_t joint = 0; joint < squared_sum.size(); ++joint) {
      squared_sum[joint] +=
          result.rms_motor_torque_nm[joint] * result.rms_motor_torque_nm[joint] * result.steps;
    }
    step_sum += result.steps;
  }
  // Rates from counts, so that "all ten succeeded" is exactly 1.
  summary.success_rate = double(successes) / count;
  summary.fall_rate = double(falls) / count;
  for (std::size_t joint = 0; joint < squared_sum.size(); ++joint) {
    summary.rms_torque_nm[joint] = step_sum > 0 ? std::sqrt(squared_sum[joint] / step_sum) : 0.0;
    summary.within_rated_torque = summary.within_rated_torque &&
                                  summary.rms_torque_nm[joint] <= actuator.rated_torque_nm[joint];
  }
  return summary;
}

nlohmann::json episode_summary_json(const EpisodeSummary& summary) {
  return {{"mean_distance_m", summary.mean_distance_m},
          {"min_distance_m", summary.min_distance_m},
          {"mean_reward", summary.mean_reward},
          {"success_rate", summary.success_rate},
          {"fall_rate", summary.fall_rate},
          // The names of an episode's figures (episode_result_json) where they are the same
          // quantity; the drift is a signed displacement per episode, its size over several.
          {"mean_abs_lateral_drift_m", summary.mean_lateral_drift_m},
          {"max_abs_lateral_drift_m", summary.max_lateral_drift_m},
          {"mean_motor_power_w", summary.mean_power_w},
          {"peak_motor_power_w", summary.peak_power_w},
          {"rms_motor_torque_nm", joint_values_json(summary.rms_torque_nm)},
          {"within_rated_torque", summary.within_rated_torque}};
}

}  // namespace ep
