#include "host/sim/episode_result_json.h"

#include "host/common/input_error.h"

namespace ep {

nlohmann::json joint_values_json(const JointArray& values) {
  nlohmann::json object = nlohmann::json::object();
  for (std::size_t joint = 0; joint < values.size(); ++joint) {
    object[std::string(robot::kActuatedJointNames[joint])] = values[joint];
  }
  return object;
}

nlohmann::json episode_result_json(const EpisodeResult& result) {
  return {{"distance_m", result.distance_m},
          {"lateral_drift_m", result.lateral_drift_m},
          {"reward", result.reward},
          {"energy_penalty", result.energy_penalty},
          {"negative_penalty", result.negative_penalty},
          {"l1_penalty", result.l1_penalty},
          {"torque_penalty", result.torque_penalty},
          {"pulley_ratio_penalty", result.pulley_ratio_penalty},
          {"steps", result.steps},
          {"fell", result.fell},
          {"diverged", result.diverged},
          {"success", result.success},
          {"mean_joint_power_w", result.mean_joint_power_w},
          {"mean_motor_power_w", result.mean_motor_power_w},
          {"peak_motor_power_w", result.peak_motor_power_w},
          {"rms_motor_torque_nm", joint_values_json(result.rms_motor_torque_nm)},
          {"simulation_warnings", result.simulation_warnings}};
}

EpisodeResult episode_result_from_json(const nlohmann::json& json, const std::string& where) {
  try {
    EpisodeResult result;
    result.distance_m = json.at("distance_m").get<double>();
    result.lateral_drift_m = json.at("lateral_drift_m").get<double>();
    result.reward = json.at("reward").get<double>();
    result.energy_penalty = json.at("energy_penalty").get<double>();
    result.negative_penalty = json.at("negative_penalty").get<double>();
    result.l1_penalty = json.at("l1_penalty").get<double>();
    result.torque_penalty = json.at("torque_penalty").get<double>();
    // Absent from results written before the term existed, which had none.
    result.pulley_ratio_penalty = json.value("pulley_ratio_penalty", 0.0);
    result.steps = json.at("steps").get<int>();
    result.fell = json.at("fell").get<bool>();
    result.diverged = json.at("diverged").get<bool>();
    result.success = json.at("success").get<bool>();
    result.mean_joint_power_w = json.at("mean_joint_power_w").get<double>();
    result.mean_motor_power_w = json.at("mean_motor_power_w").get<double>();
    result.peak_motor_power_w = json.at("peak_motor_power_w").get<double>();
    for (std::size_t joint = 0; joint < result.rms_motor_torque_nm.size(); ++joint) {
      result.rms_motor_torque_nm[joint] = json.at("rms_motor_torque_nm")
                                              .at(std::string(robot::kActuatedJointNames[joint]))
                                              .get<double>();
    }
    result.simulation_warnings = json.at("simulation_warnings").get<int>();
    return result;
  } catch (const nlohmann::json::exception& error) {
    throw InputError(where + ": not an episode result (" + error.what() + ")");
  }
}

}  // namespace ep
