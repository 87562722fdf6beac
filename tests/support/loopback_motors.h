// Six pretend MIT motors behind a FrameBus, in process, allocation-free: they enter and exit
// motor mode when told, answer every command with a reply, and turn commanded torque into a
// little motion. Lets the firmware's control loop run in tests and benchmarks without CAN.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "firmware/linux/control_loop.h"
#include "shared/motor/mit_protocol.h"

namespace ep::test {

class LoopbackMotors final : public firmware::FrameBus {
 public:
  explicit LoopbackMotors(const motor::ActuatorRanges& ranges) : ranges_(ranges) {}

  bool send(int /*bus*/, const can::Frame& frame) override {
    if (fail_sends.load()) return false;
    ++frames_sent;
    const int motor = int(frame.id) - 1;  // ids 1..6
    if (motor < 0 || motor >= 6) return true;
    switch (motor::classify_command(frame.bytes())) {
      case motor::CommandKind::enter_motor_mode: armed[std::size_t(motor)] = true; break;
      case motor::CommandKind::exit_motor_mode:
        armed[std::size_t(motor)] = false;
        ++exit_frames;
        return true;
      case motor::CommandKind::motion: {
        motor::MotorCommand command;
        motor::decode_command(frame.bytes(), ranges_, command);
        last_torque_nm[std::size_t(motor)] = command.torque_nm;
        velocity_[std::size_t(motor)] = 0.5f * command.torque_nm;
        position_[std::size_t(motor)] += 0.0005f * command.torque_nm;
        ++motion_frames;
        // Scripted events, counted in motion frames so tests need no timing or threads.
        if (motion_frames == stop_after_motion_frames && stop_request) stop_request->store(true);
        if (motion_frames == silence_after_motion_frames) silent_motor.store(motor_to_silence);
        break;
      }
      default: break;
    }
    if (silent_motor.load() == motor) return true;
    motor::MotorReply reply;
    reply.motor_id = std::uint8_t(motor + 1);
    reply.position_rad = position_[std::size_t(motor)];
    reply.velocity_rad_s = velocity_[std::size_t(motor)];
    reply.torque_nm = last_torque_nm[std::size_t(motor)];
    std::array<std::uint8_t, motor::kReplyWithStatusSize> bytes{};
    const std::size_t size = motor::encode_reply(reply, ranges_, bytes);
    push(can::make_frame(0, std::span(bytes).first(size)));
    return true;
  }

  bool receive(can::Frame& frame) override {
    if (read_ == written_) return false;
    frame = queue_[read_ % queue_.size()];
    ++read_;
    return true;
  }

  void wait_readable(std::int64_t /*timeout_ns*/) override {
    if (sync_every_wait && (sync_frame_limit == 0 || sync_frames_sent < sync_frame_limit)) {
      send_sync();
    }
  }

  // A SYNC onto the bus now (also before the loop runs: a producer already ticking).
  void send_sync() {
    ++sync_frames_sent;
    can::Frame sync;
    sync.id = motor::kSyncCanId;
    sync.size = sync_size;
    push(sync);
  }

  std::array<bool, 6> armed{};
  std::array<float, 6> last_torque_nm{};
  std::uint64_t frames_sent = 0;
  std::uint64_t motion_frames = 0;
  std::uint64_t exit_frames = 0;
  std::atomic<bool> fail_sends{false};
  std::atomic<int> silent_motor{-1};
  bool sync_every_wait = false;  // sync mode: a SYNC frame whenever the loop waits
  std::uint64_t sync_frame_limit = 0;  // > 0: the SYNC frames stop after this many
  std::uint64_t sync_frames_sent = 0;
  std::uint8_t sync_size = 0;  // > 0: the "SYNC" frames carry bytes (then they are no SYNC)
  // After this many motion frames: set *stop_request, or make motor_to_silence stop replying.
  std::uint64_t stop_after_motion_frames = 0;
  std::atomic<bool>* stop_request = nullptr;
  std::uint64_t silence_after_motion_frames = 0;
  int motor_to_silence = -1;

 private:
  void push(const can::Frame& frame) {
    if (written_ - read_ < queue_.size()) queue_[written_++ % queue_.size()] = frame;
  }
  motor::ActuatorRanges ranges_;
  std::array<float, 6> position_{};
  std::array<float, 6> velocity_{};
  std::array<can::Frame, 64> queue_{};
  std::size_t read_ = 0;
  std::size_t written_ = 0;
};

}  // namespace ep::test
