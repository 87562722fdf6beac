// How the motors are fitted to one robot: which bus each joint's driver is on, how it is
// mounted, the MIT ranges and reply format of the drivers actually fitted, and the bus timing
// the firmware checks them with. What an actuators file holds (shared/motor/actuators_file.h);
// the firmware runs with it and the HIL plant emulates the same drivers from it. The motor's
// limits (peak torque, no-load speed) are not here: they travel in the weights file, as the host
// trained with them. Defaults: shared/motor/actuator_description.h.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "shared/motor/actuator_description.h"
#include "shared/robot/robot_layout.h"

namespace ep::motor {

struct ActuatorsConfig {
  ActuatorRanges ranges{};
  std::size_t reply_bytes = std::size_t(kReplyBytes.default_value);  // 6, or 8 with status
  std::uint32_t reply_can_id = std::uint32_t(kReplyCanId.default_value);
  double bitrate_bps = kBitrate.default_value;
  // Which bus (index into the firmware's --can list) each joint's motor is on, actuated order.
  std::array<int, robot::kActuatedJointCount> bus_of_joint{};
  // Motor position [rad] at the joint's zero posture: joint angle = direction * (p - offset).
  std::array<float, robot::kActuatedJointCount> zero_offset_rad{};
  double max_bus_load = kMaxBusLoad.default_value;
  std::uint32_t arming_timeout_ticks = std::uint32_t(kArmingTimeout.default_value);
  std::uint32_t feedback_timeout_ticks = std::uint32_t(kFeedbackTimeout.default_value);
  float joint_range_margin_rad = float(kJointRangeMargin.default_value);
  std::uint32_t encoder_stuck_replies = std::uint32_t(kEncoderStuckReplies.default_value);
  float encoder_stuck_velocity_rad_s = float(kEncoderStuckVelocity.default_value);
  std::uint32_t rejected_feedback_ticks = std::uint32_t(kRejectedFeedbackTicks.default_value);
  std::uint32_t bad_sync_frames = std::uint32_t(kBadSyncFrames.default_value);
  double early_sync_fraction = kEarlySyncFraction.default_value;
};

}  // namespace ep::motor
