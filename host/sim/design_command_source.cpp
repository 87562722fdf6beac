#include "host/sim/design_command_source.h"

#include <algorithm>

#include "host/common/input_error.h"

namespace ep {

DesignCommandSource::DesignCommandSource(const Design& design, MuscleRealization muscles)
    : design_(design),
      physical_muscles_(muscles == MuscleRealization::physical),
      output_(std::size_t(design.controller.output_size())),
      scratch_(std::size_t(design.controller.scratch_size())) {
  if (design.kind == ControllerKind::embodied) {
    if (!design.body) throw InputError("an embodied design needs a body");
    leg_body_ = body::make_leg_body(*design.body);
  }
}

void DesignCommandSource::command(std::span<const double> observation, JointArray& commanded_torque_nm,
                            body::RobotMuscleVector<double>& active_force_n) {
  design_.controller.evaluate(observation, output_, scratch_);
  if (design_.kind != ControllerKind::embodied) {
    std::copy_n(output_.begin(), commanded_torque_nm.size(), commanded_torque_nm.begin());
    return;
  }
  std::copy_n(output_.begin(), active_force_n.size(), active_force_n.begin());
  JointArray angle_rad{};  // observation[0..5]: the joint angles (host/control/observation.h)
  std::copy_n(observation.begin(), angle_rad.size(), angle_rad.begin());
  for (int leg = 0; leg < robot::kLegCount; ++leg) {
    const body::MuscleVector<double> active = body::leg_muscles(active_force_n, leg);
    body::set_leg_joints(
        commanded_torque_nm, leg,
        physical_muscles_
            ? body::joint_torque_from_muscle_force_nm(leg_body_, active)
            : body::joint_torque_nm(leg_body_, body::leg_joints(angle_rad, leg), active));
  }
}

}  // namespace ep
