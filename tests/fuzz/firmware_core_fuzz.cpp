// libFuzzer target for the firmware core's CAN path (firmware/core/firmware_core.h), built with
// clang's -fsanitize=fuzzer,address,undefined by tests/fuzz/run_fuzz.sh.
//
// An input is a setup byte and then a stream of events, each led by a byte whose low two bits
// say what it is:
//   0  a tick (a SYNC or the timer)
//   1  a frame: 11-bit id (2 bytes), length 0..8 (1 byte), payload, marked as this node's own
//      echo when bit 2 of the lead byte is set, with a timestamp from 2 more bytes when bit 3 is.
//      It is handed to the core whatever the kernel filter would pass; a SYNC (as the core
//      judges it) then ticks, as the lockstep loop does
//   2  a well-formed reply of one motor (motor from the lead byte), raw p/v/t bits from 5 bytes
//   3  well-formed replies of all six motors near the zero posture (1 byte each), so that the
//      fuzzer reaches RUN and the controller early
// The core is checked after every tick:
//   - no motion command asks for more than the weights' torque limit (one encoding step of
//     slack), and none has kp or kd: the firmware commands torque only
//   - no torque command to a motor before "enter motor mode" was sent to it
//   - RUN only with fresh feedback from every motor (within the watchdog)
//   - SAFE is latched: once SAFE, the state and the cause never change
//   - at most one frame per motor per tick, each to a motor of the weights
// and after every frame:
//   - a believed reply is plausible: its velocity within the motor's no-load speed (a step of
//     slack), neither position nor velocity at an end of the encoding
//   - a motor's believed replies never outnumber the commands sent to it
//   - a command from another node (not an echo) on a motor's id, or the bad_sync_frames-th
//     frame on the SYNC id that is not empty, leaves the core SAFE at the next tick
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <span>

#include "firmware/core/firmware_core.h"
#include "shared/motor/mit_protocol.h"
#include "tests/support/random_weights.h"

namespace {

namespace firmware = ep::firmware;
namespace fixed = ep::fixed;
namespace motor = ep::motor;

constexpr int kJoints = firmware::kJointCount;

// A controller of each mode with random contents, scaled to the default actuator: a 12 N m
// limit at 1/1024 N m per step, joints within +-1 rad at 1/1024 rad per step.
fixed::ControllerWeights make_weights(ep::test::WeightsKind kind, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  fixed::ControllerWeights weights = ep::test::random_weights(random, kind, {4});
  weights.input_scale = {1 << 14, -24};
  weights.torque_scale = {1 << 14, -24};
  if (!weights.has_body()) {
    weights.layers[std::size_t(weights.layer_count - 1)].output_scale = weights.torque_scale;
  }
  for (fixed::JointActuator& actuator : weights.actuators) {
    actuator.torque_limit = 12 * 1024;
    actuator.position_min = -1024;
    actuator.position_max = 1024;
    actuator.no_load_speed_rad_s = 38.0f;
  }
  return weights;
}

const fixed::ControllerWeights g_weights[3] = {make_weights(ep::test::kPhysical, 1),
                                               make_weights(ep::test::kEmulated, 2),
                                               make_weights(ep::test::kDirect, 3)};
firmware::FirmwareCore g_core;

// Reads the input front to back; past its end every read gives 0 and `done()` holds.
class Input {
 public:
  explicit Input(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  bool done() const { return position_ >= bytes_.size(); }
  std::uint8_t next() { return done() ? 0 : bytes_[position_++]; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t position_ = 0;
};

struct Invariants {
  const fixed::ControllerWeights* weights;
  motor::ActuatorsConfig config;
  std::array<bool, kJoints> armed{};
  bool safe = false;
  firmware::SafeCause safe_cause = firmware::SafeCause::none;
  std::array<std::uint64_t, kJoints> commands_sent{};
  std::array<std::uint64_t, kJoints> replies_believed{};
  bool must_be_safe = false;  // at the next tick: a fault the core must not run through

  // What the core made of `frame`, checked against what a healthy bus can say.
  firmware::FrameVerdict check_frame(const ep::can::Frame& frame) {
    const firmware::FrameVerdict verdict = g_core.on_frame(frame);
    if (verdict == firmware::FrameVerdict::reply) {
      const int joint = joint_of_reply(frame);
      if (joint < 0) std::abort();  // believed a reply naming no motor
      if (++replies_believed[std::size_t(joint)] > commands_sent[std::size_t(joint)]) {
        std::abort();  // more replies than commands
      }
      motor::MotorReply decoded;
      motor::decode_reply(frame.bytes(), config.ranges, decoded);
      const float limit = weights->actuators[std::size_t(joint)].no_load_speed_rad_s +
                          motor::value_step(config.ranges.velocity_rad_s, 12);
      if (decoded.at_encoding_end || !(std::abs(decoded.velocity_rad_s) <= limit)) std::abort();
    }
    if (verdict == firmware::FrameVerdict::foreign_command) {
      if (frame.echo || !is_command_id(frame.id)) std::abort();
      must_be_safe = true;
    }
    if (verdict == firmware::FrameVerdict::own_command && !frame.echo) std::abort();
    if (frame.id == motor::kSyncCanId && frame.size != 0) {
      if (verdict != firmware::FrameVerdict::bad_sync) std::abort();
      must_be_safe |= g_core.bus_counters().bad_sync_frames >= config.bad_sync_frames;
    }
    return verdict;
  }

  int joint_of_reply(const ep::can::Frame& frame) const {
    for (int joint = 0; joint < kJoints; ++joint) {
      if (frame.size > 0 && frame.data[0] == weights->actuators[std::size_t(joint)].can_id) {
        return joint;
      }
    }
    return -1;
  }

  bool is_command_id(std::uint32_t id) const {
    for (const fixed::JointActuator& actuator : weights->actuators) {
      if (actuator.can_id == id) return true;
    }
    return false;
  }

  void check_tick(const firmware::TickFrames& frames) {
    const bool was_safe_required = must_be_safe;
    must_be_safe = false;
    if (was_safe_required && g_core.state() != firmware::State::safe) std::abort();
    if (frames.count > std::size_t(kJoints)) std::abort();
    const float torque_step = motor::value_step(config.ranges.torque_nm, 12);
    const float limit_nm = float(weights->actuators[0].torque_limit) / 1024.0f + torque_step;
    std::array<bool, kJoints> sent{};
    for (std::size_t index = 0; index < frames.count; ++index) {
      const firmware::OutgoingFrame& frame = frames.frames[index];
      if (frame.joint >= kJoints || sent[frame.joint]) std::abort();
      sent[frame.joint] = true;
      if (frame.can_id != weights->actuators[frame.joint].can_id) std::abort();
      ++commands_sent[frame.joint];
      const motor::CommandKind kind = motor::classify_command(frame.data);
      if (kind == motor::CommandKind::enter_motor_mode) armed[frame.joint] = true;
      if (kind != motor::CommandKind::motion) continue;
      motor::MotorCommand command;
      if (!motor::decode_command(frame.data, config.ranges, command)) std::abort();
      // Torque before motor mode. (SAFE's zero-torque frame may reach a motor that was never
      // armed, when another motor's error ended ARMING half way: it asks for nothing.)
      const bool zero_torque = frame.data == motor::encode_command({}, config.ranges);
      if (!armed[frame.joint] && !zero_torque) std::abort();
      if (command.kp > motor::value_step(config.ranges.kp, 12) ||
          command.kd > motor::value_step(config.ranges.kd, 12)) {
        std::abort();
      }
      if (command.torque_nm > limit_nm || command.torque_nm < -limit_nm) std::abort();
    }
    if (g_core.state() == firmware::State::run) {
      for (const firmware::JointFeedback& feedback : g_core.feedback()) {
        if (!feedback.received || g_core.ticks() - feedback.tick > config.feedback_timeout_ticks) {
          std::abort();  // running on stale or missing feedback
        }
      }
    }
    if (safe && (g_core.state() != firmware::State::safe || g_core.cause() != safe_cause)) {
      std::abort();  // SAFE was left, or its cause rewritten
    }
    if (g_core.state() == firmware::State::safe && !safe) {
      safe = true;
      safe_cause = g_core.cause();
    }
  }
};

void reply(motor::MotorReply message, Invariants& invariants) {
  const motor::ActuatorsConfig& config = invariants.config;
  std::array<std::uint8_t, motor::kReplyWithStatusSize> bytes{};
  message.has_status = config.reply_bytes == motor::kReplyWithStatusSize;
  const std::size_t size = motor::encode_reply(message, config.ranges, bytes);
  invariants.check_frame(ep::can::make_frame(config.reply_can_id, std::span(bytes).first(size)));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input input(std::span(data, size));
  const std::uint8_t setup = input.next();
  Invariants invariants{&g_weights[setup % 3], {}, {}, false, firmware::SafeCause::none, {}, {},
                        false};
  invariants.config.reply_bytes = (setup & 0x10) ? motor::kReplyWithStatusSize : motor::kReplySize;
  g_core.start(invariants.weights, invariants.config);
  const motor::ActuatorsConfig& config = invariants.config;
  std::int64_t timestamp_ns = 1'000'000'000;
  while (!input.done()) {
    const std::uint8_t lead = input.next();
    switch (lead & 3) {
      case 0: invariants.check_tick(g_core.tick()); break;
      case 1: {
        const std::uint32_t id = ((std::uint32_t(input.next()) << 8) | input.next()) & 0x7FF;
        std::array<std::uint8_t, 8> payload{};
        const std::size_t length = input.next() % 9;
        for (std::size_t byte = 0; byte < length; ++byte) payload[byte] = input.next();
        ep::can::Frame frame = ep::can::make_frame(id, std::span(payload).first(length));
        frame.echo = (lead & 0x04) != 0;
        if (lead & 0x08) {
          // Microseconds since the last timestamped frame: SYNC rates from far too fast up.
          timestamp_ns += 1000 * ((std::int64_t(input.next()) << 8) | input.next());
          frame.timestamp_ns = timestamp_ns;
        }
        if (invariants.check_frame(frame) == firmware::FrameVerdict::sync) {
          invariants.check_tick(g_core.tick());
        }
        break;
      }
      case 2: {
        // Raw bits through the codec: any position, velocity and torque code.
        std::array<std::uint8_t, motor::kReplyWithStatusSize> bytes{};
        const int joint = (lead >> 2) % kJoints;
        bytes[0] = invariants.weights->actuators[std::size_t(joint)].can_id;
        for (std::size_t byte = 1; byte < 6; ++byte) bytes[byte] = input.next();
        bytes[6] = std::uint8_t(40 + (lead >> 5));  // temperature
        bytes[7] = (lead & 0x80) ? input.next() : 0;  // error code
        invariants.check_frame(
            ep::can::make_frame(config.reply_can_id, std::span(bytes).first(config.reply_bytes)));
        break;
      }
      case 3:
        for (int joint = 0; joint < kJoints; ++joint) {
          motor::MotorReply message;
          message.motor_id = invariants.weights->actuators[std::size_t(joint)].can_id;
          message.position_rad = float(std::int8_t(input.next())) / 256.0f;
          message.velocity_rad_s = float(std::int8_t(lead)) / 16.0f;
          reply(message, invariants);
        }
        break;
    }
  }
  return 0;
}
