// What decides the motor commands of an episode in place of the design's own (double) controller:
// the fixed-point controller the robot will run (host/export_checks/fixed_point_command_source.h), so that
// the same plant can judge it. The design still supplies the body the plant's springs follow.
#pragma once

#include <span>

#include "host/config/run_config.h"
#include "shared/body/two_legs.h"

namespace ep {

class CommandSource {
 public:
  virtual ~CommandSource() = default;
  // Once per control period. `observation`: as host/control/observation.h builds it.
  // Writes the commanded joint torques (6) [N m] and, for embodied controllers, the active
  // muscle forces f_a (20) [N] it used, for recordings.
  virtual void command(std::span<const double> observation, JointArray& commanded_torque_nm,
                       body::RobotMuscleVector<double>& active_force_n) = 0;

  // True when the episode should end before its configured length (checked before each
  // control step; e.g. the HIL plant once the firmware has been SAFE long enough).
  virtual bool finished() const { return false; }
};

}  // namespace ep
