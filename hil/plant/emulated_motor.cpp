#include "hil/plant/emulated_motor.h"

#include <algorithm>

namespace ep::hil {

FrameEffect EmulatedMotor::on_frame(std::span<const std::uint8_t> data, std::uint64_t tick) {
  if (data.size() != motor::kCommandSize) return FrameEffect::ignored;
  reply_due_ = true;
  switch (motor::classify_command(data)) {
    case motor::CommandKind::enter_motor_mode:
      motor_mode_ = true;
      have_command_ = false;
      return FrameEffect::entered_motor_mode;
    case motor::CommandKind::exit_motor_mode:
      motor_mode_ = false;
      have_command_ = false;
      return FrameEffect::exited_motor_mode;
    case motor::CommandKind::set_zero:
      // The driver takes its present position as zero; the plant keeps the joint where it is.
      return FrameEffect::zeroed;
    case motor::CommandKind::motion:
    case motor::CommandKind::invalid:
      break;
  }
  motor::decode_command(data, setup_.ranges, command_);
  have_command_ = true;
  command_tick_ = tick;
  return FrameEffect::motion;
}

float EmulatedMotor::joint_torque_nm(float joint_angle_rad, float joint_velocity_rad_s,
                                     std::uint64_t tick) {
  float torque_nm = 0.0f;
  if (motor_mode_ && have_command_ && tick - command_tick_ <= setup_.timeout_ticks) {
    const float direction = float(setup_.direction);
    const float position_rad = setup_.zero_offset_rad + direction * joint_angle_rad;
    const float velocity_rad_s = direction * joint_velocity_rad_s;
    torque_nm = command_.kp * (command_.position_rad - position_rad) +
                command_.kd * (command_.velocity_rad_s - velocity_rad_s) + command_.torque_nm;
    torque_nm = std::clamp(torque_nm, setup_.ranges.torque_nm.min, setup_.ranges.torque_nm.max);
  }
  last_torque_nm_ = torque_nm;
  return float(setup_.direction) * torque_nm;
}

std::size_t EmulatedMotor::take_reply(float joint_angle_rad, float joint_velocity_rad_s,
                                      std::array<std::uint8_t, motor::kReplyWithStatusSize>& data) {
  reply_due_ = false;
  const float direction = float(setup_.direction);
  float position_rad = setup_.zero_offset_rad + direction * joint_angle_rad;
  if (faults_.encoder_stuck) {
    if (!stuck_position_rad_) stuck_position_rad_ = position_rad;
    position_rad = *stuck_position_rad_;
  } else {
    stuck_position_rad_.reset();
  }
  motor::MotorReply reply;
  reply.motor_id = setup_.can_id;
  reply.position_rad = position_rad;
  reply.velocity_rad_s = direction * joint_velocity_rad_s;
  reply.torque_nm = last_torque_nm_;
  reply.has_status = setup_.reply_bytes == motor::kReplyWithStatusSize;
  reply.temperature_c = 30;
  reply.error_code = faults_.error_code;
  return motor::encode_reply(reply, setup_.ranges, data);
}

}  // namespace ep::hil
