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
  // The frame of a reply of `joint`'s motor at `position_rad`, `velocity_rad_s` (motor frame).
  can::Frame reply_frame(int joint, float position_rad = 0.0f, float velocity_rad_s = 0.0f,
                         std::uint8_t error = 0) const {
    motor::MotorReply message;
    message.motor_id = weights_.actuators[std::size_t(joint)].can_id;
    message.position_rad = position_rad;
    message.velocity_rad_s = velocity_rad_s;
    message.has_status = config_.reply_bytes == motor::kReplyWithStatusSize;
    message.error_code = error;
    std::array<std::uint8_t, motor::kReplyWithStatusSize> bytes{};
    const std::size_t size = motor::encode_reply(message, config_.ranges, bytes);
    return can::make_frame(config_.reply_can_id, std::span(bytes).first(size));
  }
  // A reply the core must take as the motor's state.
  void reply(int joint, float position_rad = 0.0f, float velocity_rad_s = 0.0f,
             std::uint8_t error = 0) {
    ASSERT_EQ(core_.on_frame(reply_frame(joint, position_rad, velocity_rad_s, error)),
              FrameVerdict::reply)
        << "joint " << joint;
  }
  void reply_all(float position_rad = 0.0f) {
    for (int joint = 0; joint < kJointCount; ++joint) reply(joint, position_rad);
  }
  void reply_all_but(int silent_joint, float position_rad = 0.0f) {
    for (int joint = 0; joint < kJointCount; ++joint) {
      if (joint != silent_joint) reply(joint, position_rad);
    }
  }
  // Every joint from `from_rad` to `to_rad` in plausible steps, one tick each.
  void move_all(float from_rad, float to_rad) {
    const int steps = int(std::ceil(std::abs(to_rad - from_rad) / 0.15f));
    for (int step = 1; step <= steps; ++step) {
      reply_all(from_rad + (to_rad - from_rad) * float(step) / float(steps));
      core_.tick();
    }
  }
  static can::Frame sync_frame(std::int64_t timestamp_ns, std::uint8_t size = 0) {
    can::Frame frame;
    frame.id = motor::kSyncCanId;
    frame.size = size;
    frame.timestamp_ns = timestamp_ns;
    return frame;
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
  reply(5);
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
  core_.tick();  // the four others are asked again, and answer
  for (const int joint : {1, 2, 4, 5}) reply(joint);
  core_.tick();
  ASSERT_EQ(core_.state(), State::run);
  // Joint 3 goes silent: once its reply is older than the watchdog allows, it is not measured.
  for (std::uint32_t tick = 0; tick < config_.feedback_timeout_ticks; ++tick) {
    reply_all_but(3);
    core_.tick();
  }
  EXPECT_EQ(telemetry_sample(core_).measured_joints, 0b110111);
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
    frames = &core_.tick();
    // Five motors answer their first "enter motor mode" (and are not asked again); one never.
    if (ticks == 0) reply_all_but(5);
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
  reply_all_but(2);
  reply(2, 0.0f, 0.0f, 5);
  expect_safe_sequence(core_.tick(), SafeCause::motor_error);
}

TEST_F(FirmwareCoreTest, GoesSafeWhenAJointLeavesItsRange) {
  run();
  const float inside_rad = -1.0f - 0.5f * config_.joint_range_margin_rad;  // range + margin
  move_all(0.0f, inside_rad);
  ASSERT_EQ(core_.state(), State::run);
  reply_all_but(4, inside_rad);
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
  const std::array<std::uint8_t, 8> command{};
  core_.on_frame(can::make_frame(weights_.actuators[2].can_id, command));  // another master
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
  reply_all_but(1);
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
  // 8 bytes while 6-byte replies are configured
  EXPECT_EQ(core_.on_frame(can::make_frame(config_.reply_can_id, eight)), FrameVerdict::ignored);
  std::array<std::uint8_t, 6> unknown{};
  unknown[0] = 99;
  EXPECT_EQ(core_.on_frame(can::make_frame(config_.reply_can_id, unknown)), FrameVerdict::ignored);
  EXPECT_EQ(core_.on_frame(can::make_frame(config_.reply_can_id, {})), FrameVerdict::ignored);
  // A well-formed reply on an id that is not the drivers' reply id.
  EXPECT_EQ(core_.on_frame(can::make_frame(0x300, reply_frame(0).bytes())), FrameVerdict::ignored);
  EXPECT_EQ(core_.bus_counters().ignored_frames, 4u);
  reply_all();
  core_.tick();
  EXPECT_EQ(core_.state(), State::run);
}

TEST_F(FirmwareCoreTest, ListensToSyncRepliesAndEveryMotorsCommandId) {
  const std::array<can::IdFilter, kListenedIdCount> ids = listened_ids(weights_, config_);
  EXPECT_EQ(ids[0].id, motor::kSyncCanId);
  EXPECT_EQ(ids[1].id, config_.reply_can_id);
  for (int joint = 0; joint < kJointCount; ++joint) {
    EXPECT_EQ(ids[std::size_t(2 + joint)].id, weights_.actuators[std::size_t(joint)].can_id);
  }
  for (const can::IdFilter& filter : ids) EXPECT_EQ(filter.mask, 0x7FFu);
}

// The replies a healthy motor cannot send: each is rejected (the state stays the last believed
// one), and a motor rejected in rejected_feedback_ticks ticks in a row goes SAFE.
TEST_F(FirmwareCoreTest, RejectsImplausibleRepliesAndGoesSafeImplausibleFeedback) {
  const float no_load = weights_.actuators[2].no_load_speed_rad_s;
  const float top_position = config_.ranges.position_rad.max;
  const struct {
    const char* what;
    float position_rad;
    float velocity_rad_s;
  } cases[] = {
      {"velocity at the end of the encoding", 0.0f, config_.ranges.velocity_rad_s.max},
      {"velocity beyond the no-load speed", 0.0f, no_load + 2.0f},
      {"negative velocity beyond it", 0.0f, -(no_load + 2.0f)},
      {"position at the end of the encoding", top_position, 0.0f},
      {"position jump faster than the no-load speed allows", 0.5f, 1.0f},
  };
  for (const auto& bad : cases) {
    SCOPED_TRACE(bad.what);  // run() restarts the core: each case from a clean start
    run();
    for (std::uint32_t tick = 0; tick < config_.rejected_feedback_ticks; ++tick) {
      reply_all_but(2);
      EXPECT_EQ(core_.on_frame(reply_frame(2, 0.0f, 0.0f)), FrameVerdict::reply);
      EXPECT_EQ(core_.on_frame(reply_frame(2, bad.position_rad, bad.velocity_rad_s)),
                FrameVerdict::rejected_reply);
      // Not believed: the state is the plausible reply's (0, to a step of the encoding).
      EXPECT_NEAR(core_.feedback()[2].velocity_rad_s, 0.0f,
                  motor::value_step(config_.ranges.velocity_rad_s, 12));
      EXPECT_NEAR(core_.feedback()[2].angle_rad, 0.0f,
                  motor::value_step(config_.ranges.position_rad, 16));
      if (tick + 1 < config_.rejected_feedback_ticks) {
        core_.tick();
        ASSERT_EQ(core_.state(), State::run);
      }
    }
    expect_safe_sequence(core_.tick(), SafeCause::implausible_feedback);
    EXPECT_EQ(core_.bus_counters().implausible_replies, config_.rejected_feedback_ticks);
  }
}

TEST_F(FirmwareCoreTest, AcceptsMotionUpToTheNoLoadSpeedAndForgivesASingleRejectedTick) {
  run();
  const float no_load = weights_.actuators[0].no_load_speed_rad_s;
  // At the no-load speed for one period, twice: moves that fast are believed.
  const float step_rad = no_load * 5e-3f;
  for (int tick = 1; tick <= 2; ++tick) {
    for (int joint = 0; joint < kJointCount; ++joint) reply(joint, step_rad * float(tick), no_load);
    core_.tick();
  }
  // One implausible reply, then clean ticks: no fault.
  reply_all(2.0f * step_rad);
  EXPECT_EQ(core_.on_frame(reply_frame(0, 0.0f, 2.0f * no_load)), FrameVerdict::rejected_reply);
  core_.tick();
  for (int tick = 0; tick < 10; ++tick) {
    reply_all(2.0f * step_rad);
    core_.tick();
  }
  EXPECT_EQ(core_.state(), State::run);
  EXPECT_EQ(core_.bus_counters().implausible_replies, 1u);
}

TEST_F(FirmwareCoreTest, ASecondReplyToOneCommandIsADuplicateAndGoesSafeDuplicateFeedback) {
  run();
  for (std::uint32_t tick = 0; tick < config_.rejected_feedback_ticks; ++tick) {
    reply_all();
    EXPECT_EQ(core_.on_frame(reply_frame(4)), FrameVerdict::rejected_reply);
    if (tick + 1 < config_.rejected_feedback_ticks) {
      core_.tick();
      ASSERT_EQ(core_.state(), State::run);
    }
  }
  expect_safe_sequence(core_.tick(), SafeCause::duplicate_feedback);
  EXPECT_EQ(core_.bus_counters().duplicate_replies, config_.rejected_feedback_ticks);
}

TEST_F(FirmwareCoreTest, ALateReplyAndACommandLostOnTheWayAreNoDuplicates) {
  run();
  // Joint 0's reply to this tick's command comes only after the next tick's commands went out:
  // two replies in one cycle, one per command.
  reply_all_but(0);
  core_.tick();
  reply_all();
  reply(0);
  core_.tick();
  // A lost reply leaves a command unanswered; it expires with the watchdog's window, so it
  // cannot hide a duplicate for long.
  for (std::uint32_t tick = 0; tick < 3 * config_.feedback_timeout_ticks; ++tick) {
    if (tick == 0) {
      reply_all_but(1);
    } else {
      reply_all();
    }
    core_.tick();
  }
  EXPECT_EQ(core_.state(), State::run);
  EXPECT_EQ(core_.bus_counters().duplicate_replies, 0u);
  reply_all();
  EXPECT_EQ(core_.on_frame(reply_frame(1)), FrameVerdict::rejected_reply);
}

TEST_F(FirmwareCoreTest, SyncIsAnEmptyFrameAndAnythingElseOnItsIdIsABadSync) {
  run();
  EXPECT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
  const std::array<std::uint8_t, 1> counter{1};  // a CANopen SYNC counter: not this bus's SYNC
  for (std::uint32_t frame = 1; frame < config_.bad_sync_frames; ++frame) {
    EXPECT_EQ(core_.on_frame(can::make_frame(motor::kSyncCanId, counter)), FrameVerdict::bad_sync);
    reply_all();
    core_.tick();
    ASSERT_EQ(core_.state(), State::run);
  }
  EXPECT_EQ(core_.on_frame(can::make_frame(motor::kSyncCanId, counter)), FrameVerdict::bad_sync);
  reply_all();
  expect_safe_sequence(core_.tick(), SafeCause::bad_sync);
  EXPECT_EQ(core_.bus_counters().bad_sync_frames, config_.bad_sync_frames);
}

TEST_F(FirmwareCoreTest, ASyncFarSoonerThanThePeriodIsASecondProducer) {
  run();
  const std::int64_t period_ns = 1000 * std::int64_t(weights_.control_period_us);
  std::int64_t now_ns = 1'000'000'000;
  for (int tick = 0; tick < 20; ++tick) {
    // A little late or early, as a producer's scheduling goes: never a fault.
    now_ns += tick % 2 ? period_ns / 2 : 3 * period_ns / 2;
    EXPECT_EQ(core_.on_frame(sync_frame(tick == 10 ? 0 : now_ns)), FrameVerdict::sync);
    reply_all();
    core_.tick();
    ASSERT_EQ(core_.state(), State::run) << "tick " << tick;
  }
  EXPECT_EQ(core_.on_frame(sync_frame(now_ns + period_ns / 10)), FrameVerdict::sync);
  reply_all();
  expect_safe_sequence(core_.tick(), SafeCause::bad_sync);
  EXPECT_EQ(core_.bus_counters().early_syncs, 1u);
}

TEST_F(FirmwareCoreTest, ASecondSyncBeforeTheTickOrItsFramesWereOnTheBusIsASecondProducer) {
  // Lockstep without time (early_sync_fraction 0): the order alone tells a second producer.
  config_.early_sync_fraction = 0.0;
  const auto echo_all = [&](const TickFrames& frames) {
    for (std::size_t index = 0; index < frames.count; ++index) {
      can::Frame echo = can::make_frame(frames.frames[index].can_id, frames.frames[index].data);
      echo.echo = true;
      ASSERT_EQ(core_.on_frame(echo), FrameVerdict::own_command);
    }
  };
  // Two SYNCs before one tick.
  run();
  EXPECT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
  EXPECT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
  reply_all();
  expect_safe_sequence(core_.tick(), SafeCause::bad_sync);
  // A SYNC after the tick but before its frames came back from the bus.
  run();
  for (int tick = 0; tick < 5; ++tick) {  // the healthy order: SYNC, tick, echoes, replies
    ASSERT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
    reply_all();
    echo_all(core_.tick());
    ASSERT_EQ(core_.state(), State::run);
  }
  ASSERT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
  reply_all();
  const TickFrames& frames = core_.tick();
  EXPECT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);  // before the echoes
  echo_all(frames);
  reply_all();
  expect_safe_sequence(core_.tick(), SafeCause::bad_sync);
  EXPECT_EQ(core_.bus_counters().early_syncs, 1u);
}

// vcan on a machine with more than one CPU: the kernel loops each frame back to every socket in
// software, and the plant, woken by a command on one CPU, can answer and SYNC on another before
// the command's echo reaches the firmware's socket. The replies show the frames were on the bus;
// a SYNC before both the echo and the reply of a frame is still a second producer's.
TEST_F(FirmwareCoreTest, AReplyShowsItsFrameWasOnTheBusWhenTheEchoComesAfterTheSync) {
  config_.early_sync_fraction = 0.0;
  const auto echo = [&](const OutgoingFrame& outgoing) {
    can::Frame frame = can::make_frame(outgoing.can_id, outgoing.data);
    frame.echo = true;
    ASSERT_EQ(core_.on_frame(frame), FrameVerdict::own_command);
  };
  run();
  for (int tick = 0; tick < 5; ++tick) {  // the healthy order: tick, echoes, replies, SYNC
    const TickFrames& frames = core_.tick();
    for (std::size_t index = 0; index < frames.count; ++index) echo(frames.frames[index]);
    reply_all();
    ASSERT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
  }
  for (int tick = 0; tick < 20; ++tick) {  // the last frame's echo after the replies and SYNC
    const TickFrames& frames = core_.tick();
    ASSERT_EQ(frames.count, std::size_t(kJointCount));
    const OutgoingFrame late = frames.frames[frames.count - 1];
    for (std::size_t index = 0; index + 1 < frames.count; ++index) echo(frames.frames[index]);
    reply_all();
    ASSERT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
    echo(late);
    ASSERT_EQ(core_.state(), State::run) << "tick " << tick;
  }
  EXPECT_EQ(core_.bus_counters().early_syncs, 0u);
  // One motor neither echoed nor answered when the SYNC comes: a second producer.
  const TickFrames& frames = core_.tick();
  const OutgoingFrame late = frames.frames[frames.count - 1];
  for (std::size_t index = 0; index + 1 < frames.count; ++index) echo(frames.frames[index]);
  reply_all_but(int(late.joint));
  EXPECT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
  echo(late);
  expect_safe_sequence(core_.tick(), SafeCause::bad_sync);
  EXPECT_EQ(core_.bus_counters().early_syncs, 1u);
}

// A producer that was ticking before the firmware's loop ran (its bus open, the loop still
// starting): the SYNCs queued meanwhile, close together in time, start one tick, and the rules
// apply from that tick on.
TEST_F(FirmwareCoreTest, SyncsQueuedBeforeTheFirstTickStartItAndAreNoSecondProducer) {
  const std::int64_t period_ns = 1000 * std::int64_t(weights_.control_period_us);
  for (const double early_sync_fraction : {0.25, 0.0}) {
    config_.early_sync_fraction = early_sync_fraction;
    ASSERT_EQ(core_.start(&weights_, config_), State::arming);
    std::int64_t now_ns = 1'000'000'000;
    for (int queued = 0; queued < 5; ++queued) {
      EXPECT_EQ(core_.on_frame(sync_frame(now_ns + queued * 1000)), FrameVerdict::sync);
    }
    now_ns += 4 * 1000;
    core_.tick();
    ASSERT_EQ(core_.state(), State::arming);
    now_ns += period_ns;
    EXPECT_EQ(core_.on_frame(sync_frame(now_ns)), FrameVerdict::sync);
    reply_all();
    core_.tick();
    ASSERT_EQ(core_.state(), State::run);
    EXPECT_EQ(core_.bus_counters().early_syncs, 0u);
    // Once ticking, two SYNCs before one tick are a second producer again.
    now_ns += period_ns;
    EXPECT_EQ(core_.on_frame(sync_frame(now_ns)), FrameVerdict::sync);
    EXPECT_EQ(core_.on_frame(sync_frame(now_ns + period_ns / 2)), FrameVerdict::sync);
    reply_all();
    expect_safe_sequence(core_.tick(), SafeCause::bad_sync);
    EXPECT_EQ(core_.bus_counters().early_syncs, 1u);
  }
}

// Lockstep's order: the replies to the last tick's commands, then SYNC, then the tick. A second
// producer's SYNCs fall between, where no motor has answered yet.
TEST_F(FirmwareCoreTest, SyncsNoMotorAnsweredBetweenAnsweredOnesAreASecondProducer) {
  config_.early_sync_fraction = 0.0;
  const auto answered_tick = [&] {
    reply_all();
    EXPECT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
    core_.tick();
  };
  const auto unanswered_tick = [&] {
    EXPECT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
    core_.tick();
  };
  // Replies that start coming a tick late: one unanswered SYNC, then the healthy order again.
  run();
  for (int tick = 0; tick < 10; ++tick) answered_tick();
  unanswered_tick();
  for (int tick = 0; tick < 20; ++tick) answered_tick();
  unanswered_tick();  // much later, once more
  for (int tick = 0; tick < 10; ++tick) answered_tick();
  EXPECT_EQ(core_.state(), State::run);
  EXPECT_EQ(core_.bus_counters().early_syncs, 0u);
  // Every motor falls silent: a run of unanswered SYNCs is the watchdog's, not a second producer.
  for (std::uint32_t tick = 0; tick <= config_.feedback_timeout_ticks + 1; ++tick) unanswered_tick();
  EXPECT_EQ(core_.cause(), SafeCause::feedback_timeout);
  // A second producer: an extra SYNC after each of the plant's.
  run();
  for (int tick = 0; tick < 10; ++tick) answered_tick();
  answered_tick();
  unanswered_tick();
  ASSERT_EQ(core_.state(), State::run);
  reply_all();
  EXPECT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
  core_.tick();
  EXPECT_EQ(core_.on_frame(sync_frame(0)), FrameVerdict::sync);
  expect_safe_sequence(core_.tick(), SafeCause::bad_sync);
}

TEST_F(FirmwareCoreTest, ACommandToOurMotorsFromAnotherNodeIsAForeignMaster) {
  run();
  reply_all();
  const TickFrames& frames = core_.tick();
  // The firmware's own frames come back as echoes: no fault.
  for (std::size_t index = 0; index < frames.count; ++index) {
    can::Frame echo = can::make_frame(frames.frames[index].can_id, frames.frames[index].data);
    echo.echo = true;
    EXPECT_EQ(core_.on_frame(echo), FrameVerdict::own_command);
  }
  reply_all();
  core_.tick();
  ASSERT_EQ(core_.state(), State::run);
  motor::MotorCommand full;
  full.torque_nm = 12.0f;
  EXPECT_EQ(core_.on_frame(can::make_frame(weights_.actuators[3].can_id,
                                           motor::encode_command(full, config_.ranges))),
            FrameVerdict::foreign_command);
  reply_all();
  expect_safe_sequence(core_.tick(), SafeCause::foreign_master);
  EXPECT_EQ(core_.bus_counters().foreign_commands, 1u);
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

// Calibrate mode: RUN plays a calibration plan (shared/calibration) instead of the controller.

// A plan of `ticks` ticks with a chirp on every joint about 0.2 rad, within the weights' +-1 rad
// and 12 N m.
calibration::CalibrationPlan chirp_plan(std::uint32_t ticks) {
  calibration::CalibrationPlan plan;
  plan.control_period_us = 5000;
  plan.ramp_s = 0.05f;
  plan.segment_count = 1;
  plan.segments[0].ticks = ticks;
  for (int joint = 0; joint < kJointCount; ++joint) {
    const std::size_t j = std::size_t(joint);
    plan.centre_rad[j] = 0.2f;
    plan.stiffness_nm_per_rad[j] = 20.0f;
    plan.damping_nm_s_per_rad[j] = 0.5f;
    plan.torque_limit_nm[j] = 6.0f;
    plan.segments[0].joints[j].kind = calibration::SignalKind::chirp;
    plan.segments[0].joints[j].amplitude_rad = 0.3f;
    plan.segments[0].joints[j].start_frequency_hz = 0.5f;
    plan.segments[0].joints[j].end_frequency_hz = 4.0f;
  }
  return plan;
}

TEST_F(FirmwareCoreTest, CalibrateModeRefusesAPlanTheWeightsDoNotAllow) {
  calibration::CalibrationPlan plan = chirp_plan(100);
  plan.torque_limit_nm[4] = 13.0f;  // above the weights' 12 N m peak
  EXPECT_EQ(core_.start(&weights_, config_, &plan), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::config_rejected);
  plan = chirp_plan(100);
  plan.segments[0].joints[2].amplitude_rad = 0.9f;  // 0.2 + 0.9 leaves the +-1 rad range
  EXPECT_EQ(core_.start(&weights_, config_, &plan), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::config_rejected);
}

TEST_F(FirmwareCoreTest, CalibrateModePlaysThePlanThenStopsTheMotors) {
  const calibration::CalibrationPlan plan = chirp_plan(40);
  ASSERT_EQ(core_.start(&weights_, config_, &plan), State::arming);
  EXPECT_EQ(core_.mode(), Mode::calibrate);
  core_.tick();
  reply_all();
  std::array<motor::TorqueSpeedLimits<float>, kJointCount> limits{};
  for (auto& limit : limits) limit = {12.0f, float(motor::kNoLoadSpeed.default_value)};
  float position = 0.0f;
  for (std::uint32_t tick = 0; tick < plan.total_ticks(); ++tick) {
    const TickFrames& frames = core_.tick();
    ASSERT_EQ(core_.state(), State::run) << "tick " << tick;
    EXPECT_EQ(core_.plan_ticks(), tick + 1);
    // What the plan asks for the state the replies said, within the envelope.
    std::array<float, kJointCount> angle{}, velocity{}, expected{};
    for (int joint = 0; joint < kJointCount; ++joint) {
      angle[std::size_t(joint)] = core_.feedback()[std::size_t(joint)].angle_rad;
      velocity[std::size_t(joint)] = core_.feedback()[std::size_t(joint)].velocity_rad_s;
    }
    calibration::plan_command(plan, tick, limits, angle, velocity, expected);
    ASSERT_EQ(frames.count, std::size_t(kJointCount));
    for (int joint = 0; joint < kJointCount; ++joint) {
      EXPECT_EQ(core_.commanded_torque_nm()[std::size_t(joint)], expected[std::size_t(joint)]);
      EXPECT_NEAR(decoded(frames.frames[std::size_t(joint)], config_.ranges).torque_nm,
                  expected[std::size_t(joint)], motor::value_step(config_.ranges.torque_nm, 12));
    }
    position += 0.01f;
    reply_all(position);
  }
  // The tick after the plan's last: zero torque, then exit motor mode, latched.
  expect_safe_sequence(core_.tick(), SafeCause::plan_complete);
  EXPECT_TRUE(is_orderly_stop(core_.cause()));
  EXPECT_EQ(telemetry_sample(core_).mode, Mode::calibrate);
}

TEST_F(FirmwareCoreTest, CalibrateModeKeepsEverySafetyCheckOfRun) {
  const calibration::CalibrationPlan plan = chirp_plan(1000);
  ASSERT_EQ(core_.start(&weights_, config_, &plan), State::arming);
  core_.tick();
  reply_all();
  core_.tick();
  ASSERT_EQ(core_.state(), State::run);
  // A motor that stops answering: the watchdog ends the plan as it ends a walk.
  for (std::uint32_t tick = 0; tick < config_.feedback_timeout_ticks + 1; ++tick) {
    reply_all_but(1);
    core_.tick();
  }
  EXPECT_EQ(core_.state(), State::safe);
  EXPECT_EQ(core_.cause(), SafeCause::feedback_timeout);
  EXPECT_FALSE(is_orderly_stop(core_.cause()));
}

TEST_F(FirmwareCoreTest, CalibrateModeRefusesAWeightsReload) {
  const calibration::CalibrationPlan plan = chirp_plan(1000);
  ASSERT_EQ(core_.start(&weights_, config_, &plan), State::arming);
  fixed::ControllerWeights next = constant_torque_weights(-2.0f);
  EXPECT_EQ(core_.replace_weights(&next), WeightsReload::calibrating);
  EXPECT_EQ(core_.weights(), &weights_);
}

}  // namespace
}  // namespace ep::firmware
