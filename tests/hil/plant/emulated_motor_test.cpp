// The emulated MIT motor driver of the HIL plant (hil/plant/emulated_motor.h): a reply to every
// frame, motor mode, the MIT law and its torque clamp, the driver timeout, and the faults.
#include "hil/plant/emulated_motor.h"

#include <gtest/gtest.h>

namespace ep::hil {
namespace {

MotorSetup setup_for_tests() {
  MotorSetup setup;
  setup.can_id = 3;
  setup.direction = -1;
  setup.zero_offset_rad = 0.5f;
  setup.timeout_ticks = 4;
  return setup;
}

motor::CommandFrame torque_frame(const MotorSetup& setup, float torque_nm, float kp = 0,
                                 float position_rad = 0) {
  motor::MotorCommand command;
  command.torque_nm = torque_nm;
  command.kp = kp;
  command.position_rad = position_rad;
  return motor::encode_command(command, setup.ranges);
}

motor::MotorReply reply_of(EmulatedMotor& motor, float angle_rad, float velocity_rad_s) {
  std::array<std::uint8_t, motor::kReplyWithStatusSize> data{};
  const std::size_t size = motor.take_reply(angle_rad, velocity_rad_s, data);
  motor::MotorReply reply;
  EXPECT_TRUE(motor::decode_reply(std::span(data).first(size), motor.setup().ranges, reply));
  EXPECT_EQ(size, motor.setup().reply_bytes);
  return reply;
}

TEST(EmulatedMotor, AnswersEveryFrameAndProducesTorqueOnlyInMotorMode) {
  const MotorSetup setup = setup_for_tests();
  EmulatedMotor motor(setup);
  EXPECT_FALSE(motor.reply_due());
  EXPECT_EQ(motor.on_frame(torque_frame(setup, 2.0f), 1), FrameEffect::motion);
  EXPECT_TRUE(motor.reply_due());
  EXPECT_EQ(motor.joint_torque_nm(0, 0, 1), 0.0f) << "not in motor mode yet";
  reply_of(motor, 0, 0);
  EXPECT_FALSE(motor.reply_due());

  EXPECT_EQ(motor.on_frame(motor::kEnterMotorMode, 2), FrameEffect::entered_motor_mode);
  EXPECT_TRUE(motor.in_motor_mode());
  EXPECT_EQ(motor.on_frame(torque_frame(setup, 2.0f), 3), FrameEffect::motion);
  // Motor frame +2 N m on a mirrored joint: -2 N m at the joint, within one protocol step.
  EXPECT_NEAR(motor.joint_torque_nm(0, 0, 3), -2.0f, motor::value_step(setup.ranges.torque_nm, 12));
  EXPECT_EQ(motor.on_frame(motor::kExitMotorMode, 4), FrameEffect::exited_motor_mode);
  EXPECT_EQ(motor.joint_torque_nm(0, 0, 4), 0.0f);
}

TEST(EmulatedMotor, IgnoresFramesOfTheWrongSize) {
  EmulatedMotor motor(setup_for_tests());
  const std::array<std::uint8_t, 6> short_frame{};
  EXPECT_EQ(motor.on_frame(short_frame, 1), FrameEffect::ignored);
  EXPECT_FALSE(motor.reply_due());
}

TEST(EmulatedMotor, AppliesTheMitLawClampedToTheTorqueRange) {
  const MotorSetup setup = setup_for_tests();
  EmulatedMotor motor(setup);
  motor.on_frame(motor::kEnterMotorMode, 1);
  // kp 10 N m/rad toward motor position 1.0 from joint angle 0 (motor position 0.5): 5 N m.
  motor.on_frame(torque_frame(setup, 0.0f, 10.0f, 1.0f), 2);
  EXPECT_NEAR(motor.joint_torque_nm(0.0f, 0.0f, 2), -5.0f, 0.01f);
  // Far away: clamped to the range's 12 N m.
  motor.on_frame(torque_frame(setup, 0.0f, 400.0f, 12.0f), 3);
  EXPECT_NEAR(motor.joint_torque_nm(0.0f, 0.0f, 3), -12.0f, 1e-4f);
}

TEST(EmulatedMotor, ZeroesTheTorqueWhenCommandsStopForLongerThanTheTimeout) {
  const MotorSetup setup = setup_for_tests();
  EmulatedMotor motor(setup);
  motor.on_frame(motor::kEnterMotorMode, 1);
  motor.on_frame(torque_frame(setup, 3.0f), 10);
  EXPECT_NE(motor.joint_torque_nm(0, 0, 10 + setup.timeout_ticks), 0.0f);
  EXPECT_EQ(motor.joint_torque_nm(0, 0, 11 + setup.timeout_ticks), 0.0f);
}

TEST(EmulatedMotor, RepliesInTheMotorFrameWithTheMounting) {
  const MotorSetup setup = setup_for_tests();
  EmulatedMotor motor(setup);
  motor.on_frame(motor::kEnterMotorMode, 1);
  const motor::MotorReply reply = reply_of(motor, 0.25f, 2.0f);
  EXPECT_EQ(reply.motor_id, 3);
  // motor = offset + direction * joint = 0.5 - 0.25
  EXPECT_NEAR(reply.position_rad, 0.25f, motor::value_step(setup.ranges.position_rad, 16));
  EXPECT_NEAR(reply.velocity_rad_s, -2.0f, motor::value_step(setup.ranges.velocity_rad_s, 12));
}

TEST(EmulatedMotor, FaultsSilenceItFreezeItsEncoderAndReportAnError) {
  MotorSetup setup = setup_for_tests();
  setup.reply_bytes = motor::kReplyWithStatusSize;
  EmulatedMotor motor(setup);
  motor.on_frame(motor::kEnterMotorMode, 1);
  motor.faults().silent = true;
  EXPECT_FALSE(motor.reply_due());
  motor.faults().silent = false;
  EXPECT_TRUE(motor.reply_due());

  motor.faults().encoder_stuck = true;
  const motor::MotorReply first = reply_of(motor, 0.1f, 1.0f);
  motor.on_frame(torque_frame(setup, 0.0f), 2);
  const motor::MotorReply second = reply_of(motor, 0.3f, 1.5f);
  EXPECT_EQ(first.position_rad, second.position_rad) << "a stuck encoder reports one position";
  EXPECT_NE(first.velocity_rad_s, second.velocity_rad_s) << "while the velocity goes on";
  motor.faults().encoder_stuck = false;
  EXPECT_NE(reply_of(motor, 0.3f, 1.5f).position_rad, first.position_rad);

  motor.faults().error_code = 7;
  EXPECT_EQ(reply_of(motor, 0, 0).error_code, 7);
}

}  // namespace
}  // namespace ep::hil
