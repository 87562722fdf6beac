#include "hil/check/bit_exact_check.h"

#include <algorithm>
#include <cmath>

#include "hil/plant/bus_plant.h"

namespace ep::hil {
namespace {

struct TickFrames {
  std::uint64_t tick = 0;
  std::array<std::optional<motor::MotorReply>, kMotorCount> newest_reply{};
  std::array<std::optional<FrameBytes>, kMotorCount> command{};
  bool exit_frames = false;
};

}  // namespace

BitExactResult check_bit_exact(const std::vector<LoggedFrame>& frames,
                               const fixed::ControllerWeights& weights,
                               const std::array<MotorSetup, 6>& motors,
                               const fixed::JointFloats& no_load_speed_rad_s) {
  // Split the recording into ticks: replies before a SYNC are what the firmware had at it;
  // frames to the motors after it are that tick's commands.
  std::vector<TickFrames> ticks;
  std::array<std::optional<motor::MotorReply>, kMotorCount> newest{};
  for (const LoggedFrame& logged : frames) {
    const can::Frame& frame = logged.frame;
    if (frame.id == kSyncId) {
      TickFrames tick;
      tick.tick = ticks.size() + 1;
      tick.newest_reply = newest;
      ticks.push_back(tick);
      continue;
    }
    int motor_index = -1;
    for (int index = 0; index < kMotorCount; ++index) {
      if (motors[std::size_t(index)].can_id == frame.id) motor_index = index;
    }
    if (motor_index >= 0) {
      if (ticks.empty()) continue;
      FrameBytes bytes{};
      std::copy(frame.data.begin(), frame.data.begin() + frame.size, bytes.begin());
      if (frame.size != motor::kCommandSize) continue;
      ticks.back().command[std::size_t(motor_index)] = bytes;
      if (motor::classify_command(frame.bytes()) == motor::CommandKind::exit_motor_mode) {
        ticks.back().exit_frames = true;
      }
      continue;
    }
    // A reply: the motor id is its first byte.
    motor::MotorReply reply;
    for (int index = 0; index < kMotorCount; ++index) {
      const MotorSetup& setup = motors[std::size_t(index)];
      if (frame.size == setup.reply_bytes && frame.size > 0 && frame.data[0] == setup.can_id &&
          motor::decode_reply(frame.bytes(), setup.ranges, reply)) {
        newest[std::size_t(index)] = reply;
      }
    }
  }

  BitExactResult result;
  const fixed::RobotScales scales = fixed::robot_scales(weights);
  std::array<std::int16_t, fixed::kMaxInputs> observation{};
  fixed::ControllerStep step{};
  for (std::size_t index = 0; index < ticks.size(); ++index) {
    const TickFrames& tick = ticks[index];
    bool full = true;
    for (int joint = 0; joint < kMotorCount; ++joint) {
      const auto& command = tick.command[std::size_t(joint)];
      full &= command && tick.newest_reply[std::size_t(joint)] &&
              motor::classify_command(*command) == motor::CommandKind::motion;
    }
    // The tick before exit frames is SAFE's zero-torque tick, not a controller step.
    const bool safe_next = index + 1 < ticks.size() && ticks[index + 1].exit_frames;
    if (!full || safe_next) continue;
    fixed::JointFloats angle{}, velocity{}, torque{};
    for (int joint = 0; joint < kMotorCount; ++joint) {
      const MotorSetup& setup = motors[std::size_t(joint)];
      const motor::MotorReply& reply = *tick.newest_reply[std::size_t(joint)];
      angle[std::size_t(joint)] =
          fixed::joint_angle_from_motor(setup.direction, setup.zero_offset_rad, reply.position_rad);
      velocity[std::size_t(joint)] = float(setup.direction) * reply.velocity_rad_s;
    }
    fixed::robot_controller_step(weights, scales, angle, velocity, no_load_speed_rad_s,
                                 observation, step, torque);
    bool matching = true;
    for (int joint = 0; joint < kMotorCount; ++joint) {
      const MotorSetup& setup = motors[std::size_t(joint)];
      motor::MotorCommand expected;
      expected.torque_nm = float(setup.direction) * torque[std::size_t(joint)];
      const motor::CommandFrame expected_bytes = motor::encode_command(expected, setup.ranges);
      const FrameBytes& sent = *tick.command[std::size_t(joint)];
      matching &= std::equal(expected_bytes.begin(), expected_bytes.end(), sent.begin());
      motor::MotorCommand decoded_sent, decoded_expected;
      motor::decode_command(sent, setup.ranges, decoded_sent);
      motor::decode_command(expected_bytes, setup.ranges, decoded_expected);
      result.max_torque_difference_nm =
          std::max(result.max_torque_difference_nm,
                   double(std::abs(decoded_sent.torque_nm - decoded_expected.torque_nm)));
    }
    ++result.ticks_checked;
    if (matching) {
      ++result.ticks_matching;
    } else if (!result.first_mismatch_tick) {
      result.first_mismatch_tick = tick.tick;
    }
  }
  return result;
}

}  // namespace ep::hil
