// From a (scaled) float design and its calibrated tensor ranges to the fixed-point controller
// the robot runs (shared/fixed/controller_weights.h).
//
// Scales, all symmetric int16: every calibrated tensor gets full scale = kCalibrationHeadroom x
// the largest magnitude seen, so values up to twice those of the calibration walks are
// represented and larger ones saturate. Weights use their own largest magnitude. The observation
// scale also covers the joint ranges (the firmware checks them in those units), the torque scale
// kTorqueFullScaleOfPeak x the largest peak torque (commands beyond are clamped anyway).
#pragma once

#include <array>
#include <cstdint>

#include "host/config/run_config.h"
#include "host/design/design.h"
#include "host/export/calibration.h"
#include "host/sim/robot_model.h"
#include "shared/fixed/controller_weights.h"

namespace ep {

inline constexpr double kCalibrationHeadroom = 2.0;
inline constexpr double kTorqueFullScaleOfPeak = 1.25;

// Where each joint's motor is on the CAN bus (docs/design.md 8.6), actuated order.
struct ActuatorMap {
  std::array<int, robot::kActuatedJointCount> can_id{1, 2, 3, 4, 5, 6};
  std::array<int, robot::kActuatedJointCount> direction{1, 1, 1, 1, 1, 1};
};

struct QuantizationRequest {
  const Design* design;  // what the robot runs: for embodied designs, after the transform
  const TensorRanges* ranges;  // of `design` on calibration walks
  // Control period, actuator envelope, and episode.muscles: the mode the weights are for.
  const RunConfig* config;
  const RobotModel* robot;     // joint ranges
  ActuatorMap actuators;
  std::array<std::uint8_t, 32> model_sha256{};
  std::array<std::uint8_t, 32> config_sha256{};
};

// Throws InputError naming the tensor when a value does not fit its format (a scale or
// requantizer out of range, a bias beyond int32), or when the firmware cannot run the shape.
fixed::ControllerWeights quantize_controller(const QuantizationRequest& request);

}  // namespace ep
