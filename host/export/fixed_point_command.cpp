#include "host/export/fixed_point_command.h"

#include "shared/fixed/scale_conversion.h"

namespace ep {

void FixedPointCommand::command(std::span<const double> observation,
                                JointArray& commanded_torque_nm,
                                body::RobotMuscleVector<double>& active_force_n) {
  for (std::size_t index = 0; index < std::size_t(weights_.input_count); ++index) {
    input_[index] = fixed::quantize_int16(observation[index], weights_.input_scale);
  }
  fixed::run_controller(weights_, input_.data(), step_);
  for (std::size_t joint = 0; joint < commanded_torque_nm.size(); ++joint) {
    commanded_torque_nm[joint] = fixed::dequantize(step_.torque[joint], weights_.torque_scale);
  }
  active_force_n = {};
  if (weights_.mode != fixed::ControllerMode::direct) {
    for (std::size_t muscle = 0; muscle < active_force_n.size(); ++muscle) {
      active_force_n[muscle] =
          fixed::dequantize(step_.active_force[muscle], weights_.body.force_scale);
    }
  }
}

}  // namespace ep
