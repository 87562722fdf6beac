#include "hil/check/release_check.h"

#include <algorithm>
#include <optional>

#include "shared/motor/mit_protocol.h"

namespace ep::hil {

ReleaseCheck check_release(const std::vector<LoggedFrame>& frames,
                           const std::array<MotorSetup, robot::kActuatedJointCount>& motors) {
  ReleaseCheck result;
  for (std::size_t joint = 0; joint < motors.size(); ++joint) {
    const MotorSetup& setup = motors[joint];
    std::optional<motor::CommandFrame> last_motion;
    std::optional<motor::CommandKind> last_kind;
    for (const LoggedFrame& logged : frames) {
      const can::Frame& frame = logged.frame;
      if (frame.id != setup.can_id || frame.size != motor::kCommandSize) continue;
      last_kind = motor::classify_command(frame.bytes());
      if (*last_kind == motor::CommandKind::motion) {
        motor::CommandFrame bytes{};
        std::copy_n(frame.data.begin(), bytes.size(), bytes.begin());
        last_motion = bytes;
      }
    }
    result.zero_torque_last[joint] =
        !last_motion || *last_motion == motor::encode_command(motor::MotorCommand{}, setup.ranges);
    result.exited[joint] = last_kind == motor::CommandKind::exit_motor_mode;
    const std::string name(robot::kActuatedJointNames[joint]);
    if (!result.exited[joint]) {
      result.problem += (result.problem.empty() ? "" : "; ") + name +
                        "'s motor was left in motor mode (its last frame is not exit motor mode)";
    } else if (!result.zero_torque_last[joint]) {
      result.problem += (result.problem.empty() ? "" : "; ") + name +
                        "'s motor was not sent zero torque before it was released";
    }
  }
  return result;
}

}  // namespace ep::hil
