// Whether the fitted drivers can carry the weights' limits (shared/fixed/actuators_fit.h): the
// defaults carry the default actuator, and each range that falls short is named with its joint.
#include "shared/fixed/actuators_fit.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/support/constant_torque_weights.h"

namespace ep::fixed {
namespace {

std::string described(const ActuatorsFit& fit) {
  std::array<char, 200> text{};
  describe_actuators_fit(fit, text);
  return text.data();
}

TEST(ActuatorsFit, TheDefaultDriversCarryTheDefaultActuator) {
  const ControllerWeights weights = test::constant_torque_weights(1.0f);  // 12 N m, 38 rad/s
  const ActuatorsFit fit = check_actuators_fit(weights, motor::ActuatorsConfig{});
  EXPECT_TRUE(fit.fits()) << described(fit);
}

TEST(ActuatorsFit, NamesTheRangeThatCannotCarryTheWeights) {
  const ControllerWeights weights = test::constant_torque_weights(1.0f);
  motor::ActuatorsConfig narrow_torque;
  narrow_torque.ranges.torque_nm = {-8.0f, 8.0f};
  ActuatorsFit fit = check_actuators_fit(weights, narrow_torque);
  ASSERT_FALSE(fit.fits());
  EXPECT_EQ(fit.joint, 0);
  EXPECT_NE(described(fit).find("ranges.torque_nm"), std::string::npos) << described(fit);
  EXPECT_NE(described(fit).find("hip_l"), std::string::npos) << described(fit);

  motor::ActuatorsConfig slow;
  slow.ranges.velocity_rad_s = {-30.0f, 30.0f};
  EXPECT_STREQ(check_actuators_fit(weights, slow).field, "ranges.velocity_rad_s");

  // The knee's zero sits 12 rad into a +-12.5 rad encoder: its +1 rad range does not fit.
  motor::ActuatorsConfig offset;
  offset.zero_offset_rad[1] = 12.0f;
  fit = check_actuators_fit(weights, offset);
  EXPECT_EQ(fit.joint, 1);
  EXPECT_STREQ(fit.field, "ranges.position_rad");
}

TEST(ActuatorsFit, AMirroredMountTurnsTheRangeAround) {
  ControllerWeights weights = test::constant_torque_weights(1.0f);  // joint range -1 .. 1 rad
  weights.actuators[2].position_min = -2 * 1024;                    // -2 .. 1 rad
  weights.actuators[2].direction = -1;
  motor::ActuatorsConfig actuators;
  actuators.joint_range_margin_rad = 0.0f;
  actuators.ranges.position_rad = {-1.5f, 2.5f};  // motor -1 .. 2 rad fits, mirrored
  EXPECT_TRUE(check_actuators_fit(weights, actuators).fits());
  weights.actuators[2].direction = 1;  // motor -2 .. 1 rad does not
  EXPECT_EQ(check_actuators_fit(weights, actuators).joint, 2);
}

}  // namespace
}  // namespace ep::fixed
