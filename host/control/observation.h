// What the controller sees: what the motor drivers report, plus an optional phase clock.
//
// Layout (observation_size() values):
//   [0..5]   joint angles [rad], actuated order (hip_l knee_l ankle_l hip_r knee_r ankle_r)
//   [6..11]  joint velocities [rad/s], same order
//   [12..13] sin(2 pi f t), cos(2 pi f t), only when observation.phase_clock_hz > 0
#pragma once

#include <cmath>
#include <numbers>
#include <span>

#include "host/config/run_config.h"

namespace ep {

inline int observation_size(const ObservationConfig& config) {
  return 2 * robot::kActuatedJointCount + (config.phase_clock_hz > 0.0 ? 2 : 0);
}

inline void build_observation(const ObservationConfig& config, const JointArray& angle_rad,
                              const JointArray& velocity_rad_s, double time_s,
                              std::span<double> observation) {
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    observation[std::size_t(joint)] = angle_rad[std::size_t(joint)];
    observation[std::size_t(robot::kActuatedJointCount + joint)] =
        velocity_rad_s[std::size_t(joint)];
  }
  if (config.phase_clock_hz > 0.0) {
    const double phase = 2.0 * std::numbers::pi * config.phase_clock_hz * time_s;
    observation[12] = std::sin(phase);
    observation[13] = std::cos(phase);
  }
}

}  // namespace ep
