#include "host/identify/plan_command_source.h"

#include "shared/motor/torque_speed_envelope.h"

namespace ep::identify {

PlanCommandSource::PlanCommandSource(const calibration::CalibrationPlan& plan,
                                     const ActuatorConfig& actuator)
    : plan_(plan), actuator_(actuator) {}

void PlanCommandSource::command(std::span<const double> observation,
                                JointArray& commanded_torque_nm,
                                body::RobotMuscleVector<double>& active_force_n) {
  constexpr int joints = robot::kActuatedJointCount;
  std::array<float, joints> angle_rad{}, velocity_rad_s{}, torque_nm{};
  for (int joint = 0; joint < joints; ++joint) {
    angle_rad[std::size_t(joint)] = float(observation[std::size_t(joint)]);
    velocity_rad_s[std::size_t(joint)] = float(observation[std::size_t(joints + joint)]);
  }
  calibration::plan_torque(plan_, tick_, angle_rad, velocity_rad_s, torque_nm);
  for (std::size_t joint = 0; joint < std::size_t(joints); ++joint) {
    const motor::TorqueSpeedLimits<float> limits{float(actuator_.peak_torque_nm[joint]),
                                                 float(actuator_.no_load_speed_rad_s[joint])};
    commanded_torque_nm[joint] =
        double(motor::deliverable_torque_nm(limits, torque_nm[joint], velocity_rad_s[joint]));
  }
  active_force_n = {};
  ++tick_;
}

}  // namespace ep::identify
