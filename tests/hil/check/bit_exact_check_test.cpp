// The bit-exact check (hil/check/bit_exact_check.h) on recordings made here: commands computed
// by the reference from the replies pass, one changed bit is found at its tick, and SAFE's
// zero-torque tick is not taken for a controller step.
#include "hil/check/bit_exact_check.h"

#include <gtest/gtest.h>

#include <random>

#include "hil/plant/bus_plant.h"
#include "host/common/candump_log.h"
#include "tests/support/random_weights.h"
#include "tests/support/temporary_directory.h"

namespace ep::hil {
namespace {

class BitExactCheckTest : public ::testing::Test {
 protected:
  BitExactCheckTest() {
    weights_ = test::random_weights(random_, test::kPhysical, {1});
    weights_.input_scale = {1 << 14, -24};   // 1/1024 rad per step
    weights_.torque_scale = {1 << 14, -24};  // 1/1024 N m per step
    for (int joint = 0; joint < kMotorCount; ++joint) {
      motors_[std::size_t(joint)].can_id = weights_.actuators[std::size_t(joint)].can_id;
      motors_[std::size_t(joint)].direction = weights_.actuators[std::size_t(joint)].direction;
      motors_[std::size_t(joint)].zero_offset_rad = 0.1f * float(joint);
    }
  }

  // Ticks of replies then SYNC then the reference's commands; `safe_at`: from that tick the
  // SAFE sequence (zero torque once, then exit frames).
  std::vector<LoggedFrame> record(int ticks, int safe_at = -1) {
    const auto path = directory_.path() / "bus.log";
    {
      CandumpLog log(path, "vcan0");
      std::uniform_real_distribution<float> angle(-1.0f, 1.0f), speed(-10.0f, 10.0f);
      const fixed::RobotScales scales = fixed::robot_scales(weights_);
      for (int tick = 1; tick <= ticks; ++tick) {
        fixed::JointFloats joint_angle{}, joint_velocity{}, torque{};
        for (int joint = 0; joint < kMotorCount; ++joint) {
          const MotorSetup& setup = motors_[std::size_t(joint)];
          motor::MotorReply reply;
          reply.motor_id = setup.can_id;
          reply.position_rad = angle(random_);
          reply.velocity_rad_s = speed(random_);
          std::array<std::uint8_t, 8> data{};
          const std::size_t size = motor::encode_reply(reply, setup.ranges, data);
          log.frame(tick, 0x000, std::span(data).first(size));
          motor::MotorReply decoded;
          motor::decode_reply(std::span(data).first(size), setup.ranges, decoded);
          joint_angle[std::size_t(joint)] =
              fixed::joint_angle_from_motor(setup.direction, setup.zero_offset_rad, decoded.position_rad);
          joint_velocity[std::size_t(joint)] = float(setup.direction) * decoded.velocity_rad_s;
        }
        log.frame(tick, motor::kSyncCanId, std::span<const std::uint8_t>());
        std::array<std::int16_t, fixed::kMaxInputs> observation{};
        fixed::ControllerStep step{};
        fixed::robot_controller_step(weights_, scales, joint_angle, joint_velocity, observation,
                                     step, torque);
        for (int joint = 0; joint < kMotorCount; ++joint) {
          const MotorSetup& setup = motors_[std::size_t(joint)];
          motor::MotorCommand command;
          command.torque_nm = float(setup.direction) * torque[std::size_t(joint)];
          motor::CommandFrame frame = motor::encode_command(command, setup.ranges);
          if (safe_at > 0 && tick == safe_at) frame = motor::encode_command({}, setup.ranges);
          if (safe_at > 0 && tick > safe_at) frame = motor::kExitMotorMode;
          log.frame(tick, setup.can_id, frame);
        }
      }
      log.finish();
    }
    return read_candump_file(path);
  }

  std::mt19937_64 random_{20261213};
  test::TemporaryDirectory directory_;
  fixed::ControllerWeights weights_;
  std::array<MotorSetup, kMotorCount> motors_{};
};

TEST_F(BitExactCheckTest, CommandsFromTheReferencePass) {
  const BitExactResult result = check_bit_exact(record(200), weights_, motors_);
  EXPECT_EQ(result.ticks_checked, 200u);
  EXPECT_TRUE(result.passed());
  EXPECT_EQ(result.max_torque_difference_nm, 0.0);
}

TEST_F(BitExactCheckTest, OneChangedBitIsFoundAtItsTick) {
  std::vector<LoggedFrame> frames = record(50);
  // The 4th motor's command of tick 17: 13 frames per tick (6 replies, SYNC, 6 commands).
  std::size_t index = 16 * 13 + 7 + 3;
  ASSERT_EQ(frames[index].frame.id, motors_[3].can_id);
  frames[index].frame.data[7] ^= 0x01;
  const BitExactResult result = check_bit_exact(frames, weights_, motors_);
  EXPECT_FALSE(result.passed());
  EXPECT_EQ(result.ticks_checked, 50u);
  EXPECT_EQ(result.ticks_matching, 49u);
  EXPECT_EQ(result.first_mismatch_tick, 17u);
  EXPECT_GT(result.max_torque_difference_nm, 0.0);
}

TEST_F(BitExactCheckTest, TheStopSequenceAfterTheLastSyncDoesNotReplaceThatTicksCommands) {
  std::vector<LoggedFrame> frames = record(40);
  // The harness stops the firmware after the last SYNC: zero torque, then exit motor mode,
  // with no SYNC between them.
  for (const motor::CommandFrame& data :
       {motor::encode_command({}, motors_[0].ranges), motor::kExitMotorMode}) {
    for (const MotorSetup& setup : motors_) {
      LoggedFrame logged = frames.back();
      logged.frame.id = setup.can_id;
      std::copy(data.begin(), data.end(), logged.frame.data.begin());
      frames.push_back(logged);
    }
  }
  const BitExactResult result = check_bit_exact(frames, weights_, motors_);
  EXPECT_EQ(result.ticks_checked, 40u);
  EXPECT_TRUE(result.passed());
}

TEST_F(BitExactCheckTest, SafeZeroTorqueTickIsNotAControllerStep) {
  const BitExactResult result = check_bit_exact(record(30, 21), weights_, motors_);
  EXPECT_EQ(result.ticks_checked, 20u);
  EXPECT_TRUE(result.passed());
}

}  // namespace
}  // namespace ep::hil
