// What the firmware needs beyond the weights file: the motors' protocol ranges and mounting,
// the buses, and the safety thresholds. Loaded from the actuators file on the target
// (firmware/linux); defaults match the training actuator model (DESIGN.md section 3a).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "shared/motor/mit_protocol.h"
#include "shared/robot/robot_layout.h"

namespace ep::firmware {

struct FirmwareConfig {
  motor::ActuatorRanges ranges{};
  // Motor position [rad] at the joint's zero posture: joint angle = direction * (p - offset).
  std::array<float, robot::kActuatedJointCount> zero_offset_rad{};
  // The torque-speed envelope's no-load speed [rad/s]; the peak torque is the weights file's.
  std::array<float, robot::kActuatedJointCount> no_load_speed_rad_s{38.0f, 38.0f, 38.0f,
                                                                    38.0f, 38.0f, 38.0f};
  std::size_t reply_bytes = motor::kReplySize;  // 6, or 8 for replies with status
  std::uint32_t reply_can_id = 0;  // the id the drivers answer on (their host id; bgkatz: 0)
  double bitrate_bps = 1e6;
  // Which bus (index into the program's --can list) each joint's motor is on, actuated order.
  std::array<int, robot::kActuatedJointCount> bus_of_joint{};
  double max_bus_load = 0.8;           // refuse configurations above this share of a bus
  std::uint32_t arming_timeout_ticks = 200;   // 1 s at 200 Hz
  std::uint32_t feedback_timeout_ticks = 5;   // 25 ms at 200 Hz
  float joint_range_margin_rad = 0.1f;        // beyond the weights' joint range
  std::uint32_t exit_frames_ticks = 3;        // ticks of "exit motor mode" sent in SAFE
  // A stuck encoder: this many replies in a row with the same position while the motor reports
  // at least this speed. At 0.5 rad/s and 200 Hz a joint moves 2.5 mrad a tick, about 6.5
  // steps of the 16-bit position over +-12.5 rad, so an unchanged position cannot be motion.
  std::uint32_t encoder_stuck_replies = 3;
  float encoder_stuck_velocity_rad_s = 0.5f;
};

}  // namespace ep::firmware
