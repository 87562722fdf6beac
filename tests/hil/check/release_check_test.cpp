// The release check (hil/check/release_check.h): a recording that ends with zero torque then
// exit motor mode for every motor passes; a motor left in motor mode, or released while still
// commanded torque, is named.
#include "hil/check/release_check.h"

#include <gtest/gtest.h>

#include <string>

#include "shared/motor/mit_protocol.h"

namespace ep::hil {
namespace {

class ReleaseCheckTest : public ::testing::Test {
 protected:
  ReleaseCheckTest() {
    for (std::size_t joint = 0; joint < motors_.size(); ++joint) {
      motors_[joint].can_id = std::uint8_t(joint + 1);
    }
  }

  void send(std::size_t joint, const motor::CommandFrame& data) {
    LoggedFrame logged;
    logged.time_s = double(frames_.size()) * 1e-4;
    logged.frame.id = motors_[joint].can_id;
    logged.frame.size = std::uint8_t(data.size());
    std::copy(data.begin(), data.end(), logged.frame.data.begin());
    frames_.push_back(logged);
  }
  void torque_all(float torque_nm) {
    motor::MotorCommand command;
    command.torque_nm = torque_nm;
    for (std::size_t joint = 0; joint < motors_.size(); ++joint) {
      send(joint, motor::encode_command(command, motors_[joint].ranges));
    }
  }
  void exit_all() {
    for (std::size_t joint = 0; joint < motors_.size(); ++joint) send(joint, motor::kExitMotorMode);
  }

  std::array<MotorSetup, robot::kActuatedJointCount> motors_{};
  std::vector<LoggedFrame> frames_;
};

TEST_F(ReleaseCheckTest, ZeroTorqueThenExitForEveryMotorPasses) {
  for (int tick = 0; tick < 10; ++tick) torque_all(2.5f);
  torque_all(0.0f);
  for (int tick = 0; tick < 3; ++tick) exit_all();
  const ReleaseCheck check = check_release(frames_, motors_);
  EXPECT_TRUE(check.passed()) << check.problem;
}

TEST_F(ReleaseCheckTest, AMotorLeftInMotorModeIsNamed) {
  for (int tick = 0; tick < 10; ++tick) torque_all(2.5f);
  torque_all(0.0f);
  frames_.pop_back();  // ankle_r never gets its zero torque ...
  for (std::size_t joint = 0; joint + 1 < motors_.size(); ++joint) {
    send(joint, motor::kExitMotorMode);  // ... nor its exit frame
  }
  const ReleaseCheck check = check_release(frames_, motors_);
  EXPECT_FALSE(check.passed());
  EXPECT_FALSE(check.exited[5]);
  EXPECT_TRUE(check.exited[4]);
  EXPECT_NE(check.problem.find("ankle_r"), std::string::npos) << check.problem;
  EXPECT_EQ(check.problem.find("knee_r"), std::string::npos) << check.problem;
}

TEST_F(ReleaseCheckTest, ReleasedWithoutZeroTorqueFirstIsNamed) {
  for (int tick = 0; tick < 10; ++tick) torque_all(2.5f);
  exit_all();
  const ReleaseCheck check = check_release(frames_, motors_);
  EXPECT_FALSE(check.passed());
  EXPECT_FALSE(check.zero_torque_last[0]);
  EXPECT_NE(check.problem.find("zero torque"), std::string::npos) << check.problem;
}

TEST_F(ReleaseCheckTest, AMotorNeverCommandedOnlyNeedsItsExit) {
  exit_all();  // the firmware refused to arm: no motion, straight to exit
  EXPECT_TRUE(check_release(frames_, motors_).passed());
}

}  // namespace
}  // namespace ep::hil
