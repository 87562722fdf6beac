#include "host/export_checks/fixed_point_command_source.h"

#include <string>

#include "host/common/input_error.h"
#include "shared/fixed/scale_conversion.h"

namespace ep {

FixedPointCommandSource::FixedPointCommandSource(const fixed::ControllerWeights& weights)
    : weights_(weights), scales_(fixed::robot_scales(weights)) {
  if (weights.input_count != 2 * robot::kActuatedJointCount) {
    throw InputError("the robot's controller takes 12 inputs (joint angles and velocities); "
                     "these weights take " + std::to_string(weights.input_count));
  }
}

void FixedPointCommandSource::command(std::span<const double> observation,
                                JointArray& commanded_torque_nm,
                                body::RobotMuscleVector<double>& active_force_n) {
  // The observation is angles then velocities (host/control/observation.h), joint frame: the
  // firmware's values after mounting, in its single precision.
  fixed::JointFloats angle_rad{}, velocity_rad_s{}, torque_nm{};
  for (std::size_t joint = 0; joint < angle_rad.size(); ++joint) {
    angle_rad[joint] = float(observation[joint]);
    velocity_rad_s[joint] = float(observation[angle_rad.size() + joint]);
  }
  fixed::robot_controller_step(weights_, scales_, angle_rad, velocity_rad_s, input_, step_,
                               torque_nm);
  for (std::size_t joint = 0; joint < commanded_torque_nm.size(); ++joint) {
    commanded_torque_nm[joint] = double(torque_nm[joint]);
  }
  active_force_n = {};
  if (weights_.has_body()) {
    for (std::size_t muscle = 0; muscle < active_force_n.size(); ++muscle) {
      active_force_n[muscle] =
          fixed::dequantize(step_.active_force[muscle], weights_.body.force_scale);
    }
  }
}

}  // namespace ep
