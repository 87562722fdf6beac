#include "hil/check/bit_exact_check.h"

#include <algorithm>
#include <cmath>

#include "hil/plant/bus_plant.h"

namespace ep::hil {
namespace {

using Motors = std::array<MotorSetup, kMotorCount>;

struct TickFrames {
  std::uint64_t tick = 0;
  std::array<std::optional<motor::MotorReply>, kMotorCount> newest_reply{};
  std::array<std::optional<FrameBytes>, kMotorCount> command{};
  bool exit_frames = false;  // the tick's commands are "exit motor mode"
};

int motor_with_command_id(const Motors& motors, std::uint32_t id) {
  for (int index = 0; index < kMotorCount; ++index) {
    if (motors[std::size_t(index)].can_id == id) return index;
  }
  return -1;
}

// The recording as ticks: the replies before a SYNC are what the firmware had at it; the first
// frame to each motor after it is that tick's command. (The firmware sends one per motor per
// tick; more come only after the last SYNC, when the harness stops it: its stop sequence.)
std::vector<TickFrames> split_into_ticks(const std::vector<LoggedFrame>& frames,
                                         const Motors& motors) {
  std::vector<TickFrames> ticks;
  std::array<std::optional<motor::MotorReply>, kMotorCount> newest{};
  for (const LoggedFrame& logged : frames) {
    const can::Frame& frame = logged.frame;
    if (frame.id == motor::kSyncCanId) {
      ticks.push_back({ticks.size() + 1, newest, {}, false});
      continue;
    }
    if (const int motor_index = motor_with_command_id(motors, frame.id); motor_index >= 0) {
      if (ticks.empty() || frame.size != motor::kCommandSize) continue;
      FrameBytes bytes{};
      std::copy(frame.data.begin(), frame.data.begin() + frame.size, bytes.begin());
      std::optional<FrameBytes>& command = ticks.back().command[std::size_t(motor_index)];
      if (command) continue;
      command = bytes;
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
  return ticks;
}

// A tick in which the controller ran: every motor got a motion command and had replied, and
// the next tick is not SAFE's exit (then this one was its zero-torque tick).
bool is_controller_tick(const std::vector<TickFrames>& ticks, std::size_t index) {
  const TickFrames& tick = ticks[index];
  for (int joint = 0; joint < kMotorCount; ++joint) {
    const auto& command = tick.command[std::size_t(joint)];
    if (!command || !tick.newest_reply[std::size_t(joint)] ||
        motor::classify_command(*command) != motor::CommandKind::motion) {
      return false;
    }
  }
  return !(index + 1 < ticks.size() && ticks[index + 1].exit_frames);
}

// The reference's command frames for one tick: robot_controller_step on the replies the
// firmware had, mounted and encoded as the firmware does.
std::array<motor::CommandFrame, kMotorCount> reference_commands(
    const TickFrames& tick, const fixed::ControllerWeights& weights,
    const fixed::RobotScales& scales, const Motors& motors) {
  fixed::JointFloats angle{}, velocity{}, torque{};
  for (int joint = 0; joint < kMotorCount; ++joint) {
    const MotorSetup& setup = motors[std::size_t(joint)];
    const motor::MotorReply& reply = *tick.newest_reply[std::size_t(joint)];
    angle[std::size_t(joint)] =
        fixed::joint_angle_from_motor(setup.direction, setup.zero_offset_rad, reply.position_rad);
    velocity[std::size_t(joint)] = float(setup.direction) * reply.velocity_rad_s;
  }
  std::array<std::int16_t, fixed::kMaxInputs> observation{};
  fixed::ControllerStep step{};
  fixed::robot_controller_step(weights, scales, angle, velocity, observation, step, torque);
  std::array<motor::CommandFrame, kMotorCount> commands{};
  for (int joint = 0; joint < kMotorCount; ++joint) {
    const MotorSetup& setup = motors[std::size_t(joint)];
    motor::MotorCommand expected;
    expected.torque_nm = float(setup.direction) * torque[std::size_t(joint)];
    commands[std::size_t(joint)] = motor::encode_command(expected, setup.ranges);
  }
  return commands;
}

}  // namespace

BitExactResult check_bit_exact(const std::vector<LoggedFrame>& frames,
                               const fixed::ControllerWeights& weights, const Motors& motors) {
  const std::vector<TickFrames> ticks = split_into_ticks(frames, motors);
  const fixed::RobotScales scales = fixed::robot_scales(weights);
  BitExactResult result;
  for (std::size_t index = 0; index < ticks.size(); ++index) {
    if (!is_controller_tick(ticks, index)) continue;
    const TickFrames& tick = ticks[index];
    const auto expected = reference_commands(tick, weights, scales, motors);
    bool matching = true;
    for (int joint = 0; joint < kMotorCount; ++joint) {
      const MotorSetup& setup = motors[std::size_t(joint)];
      const motor::CommandFrame& expected_bytes = expected[std::size_t(joint)];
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
