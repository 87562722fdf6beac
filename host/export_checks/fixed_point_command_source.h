// The fixed-point controller as the command source of a simulated episode, computed exactly as
// the robot computes it: shared/fixed/robot_controller_step.h, the firmware's own arithmetic
// from joint states to motor torques (observation quantized in single precision, the integer
// controller, the weights' torque-speed envelope at the observed velocity). Lets the plant
// judge the exact controller the robot will run, and the exporter's parity figures be the
// firmware's.
#pragma once

#include <array>

#include "host/sim/command_source.h"
#include "shared/fixed/controller_weights.h"
#include "shared/fixed/fixed_controller.h"
#include "shared/fixed/robot_controller_step.h"

namespace ep {

class FixedPointCommandSource final : public CommandSource {
 public:
  // `weights` must outlive this. Throws InputError unless they take the robot's 12 inputs
  // (joint angles and velocities), as the firmware requires.
  explicit FixedPointCommandSource(const fixed::ControllerWeights& weights);

  void command(std::span<const double> observation, JointArray& commanded_torque_nm,
               body::RobotMuscleVector<double>& active_force_n) override;

  const fixed::ControllerStep& last_step() const { return step_; }

 private:
  const fixed::ControllerWeights& weights_;
  fixed::RobotScales scales_{};
  std::array<std::int16_t, fixed::kMaxInputs> input_{};
  fixed::ControllerStep step_{};
};

}  // namespace ep
