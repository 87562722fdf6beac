// EpisodeResult <-> JSON, the one spelling of an episode's figures in eval output, training
// logs and checkpoints. Doubles round-trip exactly (nlohmann writes the shortest exact form).
#pragma once

#include <nlohmann/json.hpp>

#include "host/sim/episode_runner.h"

namespace ep {

// {"distance_m", "lateral_drift_m", "reward", "energy_penalty", "negative_penalty",
//  "l1_penalty", "torque_penalty", "pulley_ratio_penalty", "steps", "fell", "diverged",
//  "success", "mean_joint_power_w", "mean_motor_power_w", "peak_motor_power_w",
//  "rms_motor_torque_nm": {"hip_l": ..., ...}, "simulation_warnings"}
nlohmann::json episode_result_json(const EpisodeResult& result);

// A per-joint array as {"hip_l": ..., "knee_l": ..., ..., "ankle_r": ...}.
nlohmann::json joint_values_json(const JointArray& values);

// The inverse; throws InputError naming `where` for a missing or mistyped field.
EpisodeResult episode_result_from_json(const nlohmann::json& json, const std::string& where);

}  // namespace ep
