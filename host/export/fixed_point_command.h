// The fixed-point controller (shared/fixed/fixed_controller.h) as the command source of a
// simulated episode, with the conversions the firmware makes at its edges: observation [rad,
// rad/s] -> int16 at the input scale; int16 torque -> N m. Lets the plant judge the exact
// integer controller the robot will run.
#pragma once

#include <array>

#include "host/sim/command_source.h"
#include "shared/fixed/controller_weights.h"
#include "shared/fixed/fixed_controller.h"

namespace ep {

class FixedPointCommand final : public CommandSource {
 public:
  // `weights` must outlive this.
  explicit FixedPointCommand(const fixed::ControllerWeights& weights) : weights_(weights) {}

  void command(std::span<const double> observation, JointArray& commanded_torque_nm,
               body::RobotMuscleVector<double>& active_force_n) override;

  const fixed::ControllerStep& last_step() const { return step_; }

 private:
  const fixed::ControllerWeights& weights_;
  std::array<std::int16_t, fixed::kMaxInputs> input_{};
  fixed::ControllerStep step_{};
};

}  // namespace ep
