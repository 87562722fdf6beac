#include "host/identify/plan_command_source.h"


namespace ep::identify {

PlanCommandSource::PlanCommandSource(const calibration::CalibrationPlan& plan,
                                     const ActuatorConfig& actuator)
    : plan_(plan), actuator_(actuator) {}

void PlanCommandSource::command(std::span<const double> observation,
                                JointArray& commanded_torque_nm,
                                body::RobotMuscleVector<double>& active_force_n) {
  constexpr int joints = robot::kActuatedJointCount;
  std::array<float, joints> angle_rad{}, velocity_rad_s{}, torque_nm{};
  std::array<motor::TorqueSpeedLimits<float>, joints> limits{};
  for (int joint = 0; joint < joints; ++joint) {
    const std::size_t j = std::size_t(joint);
    angle_rad[j] = float(observation[j]);
    velocity_rad_s[j] = float(observation[std::size_t(joints) + j]);
    limits[j] = {float(actuator_.peak_torque_nm[j]), float(actuator_.no_load_speed_rad_s[j])};
  }
  calibration::plan_command(plan_, tick_, limits, angle_rad, velocity_rad_s, torque_nm);
  for (std::size_t joint = 0; joint < std::size_t(joints); ++joint) {
    commanded_torque_nm[joint] = double(torque_nm[joint]);
  }
  active_force_n = {};
  ++tick_;
}

}  // namespace ep::identify
