// One motor driver as the MIT Mini Cheetah protocol says it behaves (docs/design.md 9.1), for
// the HIL plant: motor mode entered and left by the special frames, a reply to every frame it
// receives, the MIT law tau = kp (p_des - p) + kd (v_des - v) + t_ff clamped to the torque
// range in motor mode, zero torque outside it or when commands stop for longer than the driver
// timeout. Faults a scenario injects change what it does. Pure logic: the plant does the I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "shared/motor/mit_protocol.h"

namespace ep::hil {

// How the motor is mounted and configured: the firmware's view of the same motor must agree.
struct MotorSetup {
  std::uint8_t can_id = 0;
  int direction = 1;              // joint angle = direction * (motor position - zero_offset)
  float zero_offset_rad = 0.0f;
  motor::ActuatorRanges ranges{};
  std::size_t reply_bytes = motor::kReplySize;
  std::uint32_t timeout_ticks = 20;  // no command for this long: torque to zero
};

struct MotorFaults {
  bool silent = false;             // no replies at all
  std::uint8_t error_code = 0;     // reported in 8-byte replies (the firmware needs 8 to see it)
  bool encoder_stuck = false;      // the reported position freezes; velocity and torque go on
};

// What a received frame did.
enum class FrameEffect { motion, entered_motor_mode, exited_motor_mode, zeroed, ignored };

class EmulatedMotor {
 public:
  explicit EmulatedMotor(const MotorSetup& setup) : setup_(setup) {}

  // A frame addressed to this motor, received at `tick`. Every frame of the right size is
  // answered (reply_due() then holds); a frame of another size is ignored, as a driver does.
  FrameEffect on_frame(std::span<const std::uint8_t> data, std::uint64_t tick);

  // The torque the motor produces at this joint state [N m, joint frame] at `tick`.
  float joint_torque_nm(float joint_angle_rad, float joint_velocity_rad_s, std::uint64_t tick);

  // The reply to the last frame, for the joint state now; clears reply_due(). Returns its size.
  std::size_t take_reply(float joint_angle_rad, float joint_velocity_rad_s,
                         std::array<std::uint8_t, motor::kReplyWithStatusSize>& data);

  bool reply_due() const { return reply_due_ && !faults_.silent; }
  bool in_motor_mode() const { return motor_mode_; }
  MotorFaults& faults() { return faults_; }
  const MotorSetup& setup() const { return setup_; }

 private:
  MotorSetup setup_;
  MotorFaults faults_{};
  bool motor_mode_ = false;
  bool reply_due_ = false;
  bool have_command_ = false;
  std::uint64_t command_tick_ = 0;
  motor::MotorCommand command_{};
  float last_torque_nm_ = 0.0f;      // motor frame, for the reply
  std::optional<float> stuck_position_rad_;
};

}  // namespace ep::hil
