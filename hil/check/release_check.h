// Whether a recording ends with every motor released: the firmware's stop (docs/design.md
// 8.4, SAFE) is one tick of zero torque, then "exit motor mode". Read from the whole bus recording,
// the frames after the last lockstep tick included, since the firmware sends its stop sequence
// when the harness stops it, after the plant's last SYNC.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "host/common/candump_file.h"
#include "hil/plant/emulated_motor.h"
#include "shared/robot/robot_layout.h"

namespace ep::hil {

struct ReleaseCheck {
  // Per motor: its last motion command was zero torque (true when it never got one: a motor
  // that was never commanded holds nothing).
  std::array<bool, robot::kActuatedJointCount> zero_torque_last{};
  // Per motor: its last frame was "exit motor mode".
  std::array<bool, robot::kActuatedJointCount> exited{};
  std::string problem;  // empty when every motor was released
  bool passed() const { return problem.empty(); }
};

ReleaseCheck check_release(const std::vector<LoggedFrame>& frames,
                           const std::array<MotorSetup, robot::kActuatedJointCount>& motors);

}  // namespace ep::hil
