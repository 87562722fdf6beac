// The firmware's state machine and per-tick logic (firmware/core/firmware_core.h): the way to
// RUN, every cause of SAFE and what is sent then, the joint mapping, the torque limits, and
// weights reloads. Weights are built here from shared/ alone, so these tests also run on the
// cross-built target under qemu.
#include "firmware/core/firmware_core.h"
#include "firmware/core/telemetry_sample.h"

#include <gtest/gtest.h>

#include <cmath>

#include "shared/fixed/scale_conversion.h"
#include "tests/support/constant_torque_weights.h"

namespace ep::firmware {
namespace {

using test::constant_torque_weights;

class FirmwareCoreTest : public ::testing::Test {
 protected:
  // A reply of `joint`'s motor at `position_rad`, `velocity_rad_s` (motor frame).
  void reply(int joint, float position_rad = 0.0f, float velocity_rad_s = 0.0f,
             std::uint8_t error = 0) {
    motor::MotorReply message;
    message.motor_id = weights_.actuators[std::size_t(joint)].can_id;
    message.position_rad = position_rad;
    message.velocity_rad_s = velocity_rad_s;
    message.has_status = config_.reply_bytes == motor::kReplyWithStatusSize;
    message.error_code = error;
    std::array<std::uint8_t, motor::kReplyWithStatusSize> bytes{};
    const std::size_t size = motor::encode_reply(message, config_.ranges, bytes);
    ASSERT_TRUE(core_.on_frame(std::span(bytes).first(size)));
  }
  void reply_all(float position_rad = 0.0f) {
    for (int joint = 0; joint < kJointCount; ++joint) reply(joint, position_rad);
  }
  // Start and bring the core to RUN.
  void run() {
    ASSERT_EQ(core_.start(&weights_, config_), State::arming);
    core_.tick();
    reply_all();
    core_.tick();
    ASSERT_EQ(core_.state(), State::run);
  }
  static motor::MotorCommand decoded(const OutgoingFrame& frame, const motor::ActuatorRanges& ranges) {
    motor::MotorCommand command;
    EXPECT_TRUE(motor::decode_command(frame.data, ranges, command));
    return command;
  }
  // The frames of the SAFE sequence: zero torque once (if the motors were armed), exit frames for
  // exit_frames_ticks more ticks, then silence.
  void expect_safe_sequence(const TickFrames& first, SafeCause cause) {
    EXPECT_EQ(core_.state(), State::safe);
    EXPECT_EQ(core_.cause(), cause) << safe_cause_name(core_.cause());
    ASSERT_EQ(first.count, std::size_t(kJointCount));
    for (std::size_t index = 0; index < first.count; ++index) {
      EXPECT_EQ(motor::classify_command(first.frames[index].data), motor::CommandKind::motion);
      EXPECT_NEAR(decoded(first.frames[index], config_.ranges).torque_nm, 0.0f,
                  motor::value_step(config_.ranges.torque_nm, 12));
    }
    for (std::uint32_t tick = 0; tick < kExitMotorModeTicks; ++tick) {
      const TickFrames& frames = core_.tick();
      ASSERT_EQ(frames.count, std::size_t(kJointCount));
      for (std::size_t index = 0; index < frames.count; ++index) {
        EXPECT_EQ(frames.frames[index].data, motor::kExitMotorMode);
      }
    }
    EXPECT_EQ(core_.tick().count, 0u);
    EXPECT_EQ(core_.state(), State::safe);  // latched
    EXPECT_EQ(core_.cause(), cause);
  }

  fixed::ControllerWeights weights_ = constant_torque_weights(3.0f);
  motor::ActuatorsConfig config_{};
  FirmwareCore core_{};
};

TEST_F(FirmwareCoreTest, ArmsEveryMotorThenRunsAndCommandsTheControllerTorque) {
  ASSERT_EQ(core_.start(&weights_, config_), State::arming);
  const TickFrames& arming = core_.tick();
  ASSERT_EQ(arming.count, std::size_t(kJointCount));
  for (std::size_t index = 0; index < arming.count; ++index) {
    EXPECT_EQ(arming.frames[index].can_id, index + 1);
    EXPECT_EQ(arming.frames[index].data, motor::kEnterMotorMode);
  }
  for (int joint = 0; joint < 5; ++joint) reply(joint);
  const TickFrames& waiting = core_.tick();  // the sixth motor is asked again
  EXPECT_EQ(core_.state(), State::arming);
  ASSERT_EQ(waiting.count, 1u);
  EXPECT_EQ(waiting.frames[0].can_id, 6);
  reply_all();
  const TickFrames& running = core_.tick();
  EXPECT_EQ(core_.state(), State::run);
  ASSERT_EQ(running.count, std::size_t(kJointCount));
  for (std::size_t index = 0; index < running.count; ++index) {
    const motor::MotorCommand command = decoded(running.frames[index], config_.ranges);
    EXPECT_EQ(command.kp, 0.0f);
    EXPECT_EQ(command.kd, 0.0f);
    EXPECT_NEAR(command.torque_nm, 3.0f, motor::value_step(config_.ranges.torque_nm, 12));
  }
}

TEST_F(FirmwareCoreTest, RefusesMissingOrUnrunnableWeights) {
  EXPECT_EQ(core_.start(nullptr, config_), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::weights_rejected);
  EXPECT_EQ(core_.tick().count, 0u);  // no weights: no actuator map to address
  fixed::ControllerWeights clocked = weights_;
  clocked.input_count = 14;
  EXPECT_EQ(core_.start(&clocked, config_), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::weights_rejected);
  // Not armed: straight to exit-motor-mode frames, no zero-torque tick.
  const TickFrames& frames = core_.tick();
  ASSERT_EQ(frames.count, std::size_t(kJointCount));
  EXPECT_EQ(frames.frames[0].data, motor::kExitMotorMode);
}

TEST_F(FirmwareCoreTest, RefusesDriversThatCannotCarryTheWeightsLimits) {
  config_.ranges.torque_nm = {-6.0f, 6.0f};  // the weights' peak torque is 12 N m
  EXPECT_EQ(core_.start(&weights_, config_), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::config_rejected);
}

TEST_F(FirmwareCoreTest, TelemetryMarksOnlyJointsWithFreshRepliesAsMeasured) {
  ASSERT_EQ(core_.start(&weights_, config_), State::arming);
  EXPECT_EQ(telemetry_sample(core_).measured_joints, 0);  // nobody has replied
  core_.tick();
  reply(0);
  reply(3);
  EXPECT_EQ(telemetry_sample(core_).measured_joints, 0b001001);
  // Joint 3 goes silent: once its reply is older than the watchdog allows, it is not measured.
  for (std::uint32_t tick = 0; tick <= config_.feedback_timeout_ticks; ++tick) {
    core_.tick();
    reply(0);
  }
  EXPECT_EQ(telemetry_sample(core_).measured_joints, 0b000001);
}

TEST_F(FirmwareCoreTest, RefusesABusLoadTheBusesCannotCarry) {
  weights_.control_period_us = 1000;  // 1 kHz, 8-byte replies: 162% of one 1 Mbit/s bus
  config_.reply_bytes = motor::kReplyWithStatusSize;
  EXPECT_EQ(core_.start(&weights_, config_), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::config_rejected);
  EXPECT_NEAR(core_.bus_load(), 6 * 1000.0 * (135 + 135) / 1e6, 1e-9);
  config_.bus_of_joint = {0, 0, 0, 1, 1, 1};  // 3 motors a bus: 81%, over the 80% margin
  EXPECT_EQ(core_.start(&weights_, config_), State::safe);
  config_.max_bus_load = 0.9;
  EXPECT_EQ(core_.start(&weights_, config_), State::arming);
}

TEST_F(FirmwareCoreTest, ArmingTimesOutWhenAMotorNeverAnswers) {
  ASSERT_EQ(core_.start(&weights_, config_), State::arming);
  std::uint32_t ticks = 0;
  const TickFrames* frames = nullptr;
  while (core_.state() == State::arming && ticks < 1000) {
    for (int joint = 0; joint < 5; ++joint) reply(joint);
    frames = &core_.tick();
    ++ticks;
  }
  EXPECT_EQ(ticks, config_.arming_timeout_ticks + 1);
  expect_safe_sequence(*frames, SafeCause::arming_timeout);
}

TEST_F(FirmwareCoreTest, WatchdogGoesSafeWhenAMotorFallsSilent) {
  run();  // the tick that entered RUN used joint 5's last reply: one tick of its age
  for (std::uint32_t tick = 1; tick < config_.feedback_timeout_ticks; ++tick) {
    for (int joint = 0; joint < 5; ++joint) reply(joint);  // joint 5 is silent
    core_.tick();
    ASSERT_EQ(core_.state(), State::run) << "tick " << tick;
  }
  for (int joint = 0; joint < 5; ++joint) reply(joint);
  expect_safe_sequence(core_.tick(), SafeCause::feedback_timeout);
}

TEST_F(FirmwareCoreTest, GoesSafeOnAMotorError) {
  config_.reply_bytes = motor::kReplyWithStatusSize;
  run();
  reply_all();
  reply(2, 0.0f, 0.0f, 5);
  expect_safe_sequence(core_.tick(), SafeCause::motor_error);
}

TEST_F(FirmwareCoreTest, GoesSafeWhenAJointLeavesItsRange) {
  run();
  reply_all(1.0f + 0.5f * config_.joint_range_margin_rad);  // within range + margin
  core_.tick();
  ASSERT_EQ(core_.state(), State::run);
  reply_all();
  reply(4, -1.0f - 2.0f * config_.joint_range_margin_rad);
  expect_safe_sequence(core_.tick(), SafeCause::joint_out_of_range);
}

TEST_F(FirmwareCoreTest, StopRequestAndBusErrorGoSafe) {
  run();
  reply_all();
  core_.request_stop();
  expect_safe_sequence(core_.tick(), SafeCause::stop_requested);
  FirmwareCore other;
  ASSERT_EQ(other.start(&weights_, config_), State::arming);
  other.report_bus_error();
  other.tick();
  EXPECT_EQ(other.cause(), SafeCause::bus_error);
}

TEST_F(FirmwareCoreTest, GoesSafeWhenAnEncoderStandsStillWhileTheMotorReportsMotion) {
  run();
  const float moving = 2.0f * config_.encoder_stuck_velocity_rad_s;
  // Slow enough to stand still is fine: the same position at a speed below the threshold.
  for (int tick = 0; tick < 10; ++tick) {
    for (int joint = 0; joint < kJointCount; ++joint) {
      reply(joint, 0.1f, 0.5f * config_.encoder_stuck_velocity_rad_s);
    }
    core_.tick();
    ASSERT_EQ(core_.state(), State::run);
  }
  // Moving with a changing position is fine too.
  for (int tick = 0; tick < 10; ++tick) {
    for (int joint = 0; joint < kJointCount; ++joint) reply(joint, 0.1f + 0.01f * float(tick), moving);
    core_.tick();
    ASSERT_EQ(core_.state(), State::run);
  }
  // Joint 3's position freezes while it reports motion: SAFE on the Nth such reply.
  const float frozen = 0.1f + 0.01f * 9.0f;  // its last moving position
  for (std::uint32_t stuck = 1; stuck < config_.encoder_stuck_replies; ++stuck) {
    for (int joint = 0; joint < kJointCount; ++joint) {
      reply(joint, joint == 3 ? frozen : 0.2f + 0.01f * float(stuck), moving);
    }
    core_.tick();
    ASSERT_EQ(core_.state(), State::run) << "stuck reply " << stuck;
  }
  for (int joint = 0; joint < kJointCount; ++joint) reply(joint, joint == 3 ? frozen : 0.3f, moving);
  expect_safe_sequence(core_.tick(), SafeCause::encoder_stuck);
}

TEST_F(FirmwareCoreTest, SyncLossGoesSafe) {
  run();
  reply_all();
  core_.report_sync_lost();
  expect_safe_sequence(core_.tick(), SafeCause::sync_lost);
}

TEST_F(FirmwareCoreTest, FirstCauseIsTheOneReported) {
  run();
  core_.report_bus_error();
  core_.tick();
  ASSERT_EQ(core_.cause(), SafeCause::bus_error);
  core_.request_stop();  // once SAFE, later causes never replace the first
  reply(2, 5.0f);
  core_.tick();
  EXPECT_EQ(core_.cause(), SafeCause::bus_error);
}

TEST_F(FirmwareCoreTest, AppliesMountingDirectionAndZeroOffset) {
  weights_ = constant_torque_weights(0.0f);
  // Joint 1 mirrored, offset 0.25 rad; the controller commands 100 x knee_l's angle.
  weights_.actuators[1].direction = -1;
  config_.zero_offset_rad[1] = 0.25f;
  weights_.layers[0].weights[1 * 12 + 1] = 100;  // knee_l torque = 100 x angle (both at 1/1024)
  run();
  reply_all();
  reply(1, 0.25f - 0.05f);  // motor at offset - 0.05: joint angle +0.05 rad
  const TickFrames& frames = core_.tick();
  EXPECT_NEAR(core_.feedback()[1].angle_rad, 0.05f, 1e-3f);
  // 100 N m/rad x one 16-bit position step (0.38 mrad) bounds the error, plus a torque step.
  EXPECT_NEAR(core_.commanded_torque_nm()[1], 5.0f, 0.05f);
  // The motor turns the other way: its command is the negated joint torque.
  EXPECT_NEAR(decoded(frames.frames[1], config_.ranges).torque_nm, -5.0f, 0.05f);
}

TEST_F(FirmwareCoreTest, LimitsTorqueToTheTorqueSpeedEnvelope) {
  weights_ = constant_torque_weights(11.0f);
  run();
  for (int joint = 0; joint < kJointCount; ++joint) reply(joint, 0.0f, 19.0f);  // half no-load
  core_.tick();
  // Motoring at half the no-load speed: half the 12 N m peak.
  EXPECT_NEAR(core_.commanded_torque_nm()[0], 6.0f, 0.05f);
  for (int joint = 0; joint < kJointCount; ++joint) reply(joint, 0.0f, -19.0f);
  core_.tick();
  EXPECT_NEAR(core_.commanded_torque_nm()[0], 11.0f, 0.01f);  // braking: the full command
}

TEST_F(FirmwareCoreTest, IgnoresFramesThatAreNotOurMotorsReplies) {
  run();
  const std::array<std::uint8_t, 8> eight{};
  EXPECT_FALSE(core_.on_frame(eight));  // 8 bytes while 6-byte replies are configured
  std::array<std::uint8_t, 6> unknown{};
  unknown[0] = 99;
  EXPECT_FALSE(core_.on_frame(unknown));
  EXPECT_FALSE(core_.on_frame(std::span<const std::uint8_t>()));
  EXPECT_EQ(core_.ignored_frames(), 3u);
}

TEST_F(FirmwareCoreTest, ReloadsOnlyCompatibleWeightsBetweenTicks) {
  fixed::ControllerWeights next = constant_torque_weights(-2.0f);
  EXPECT_EQ(core_.replace_weights(&next), WeightsReload::not_running);
  run();
  EXPECT_EQ(core_.replace_weights(&next), WeightsReload::accepted);
  reply_all();
  core_.tick();
  EXPECT_NEAR(core_.commanded_torque_nm()[3], -2.0f, 0.01f);
  fixed::ControllerWeights other_mode = next;
  other_mode.output = fixed::ControllerOutput::muscle_forces;
  EXPECT_EQ(core_.replace_weights(&other_mode), WeightsReload::different_mode);
  fixed::ControllerWeights other_period = next;
  other_period.control_period_us = 2500;
  EXPECT_EQ(core_.replace_weights(&other_period), WeightsReload::different_period);
  fixed::ControllerWeights other_ids = next;
  other_ids.actuators[0].can_id = 42;
  EXPECT_EQ(core_.replace_weights(&other_ids), WeightsReload::different_actuators);
  fixed::ControllerWeights clocked = next;
  clocked.input_count = 14;
  EXPECT_EQ(core_.replace_weights(&clocked), WeightsReload::unusable);
  EXPECT_EQ(core_.weights(), &next);  // the refused ones never replaced the running ones
}

}  // namespace
}  // namespace ep::firmware
