// The body penalties of the reward (host/sim/reward.h), paper Eq. (13)-(14).
#include "host/sim/reward.h"

#include <gtest/gtest.h>

namespace ep {
namespace {

TEST(BodyPenalties, PenalizeNegativeMagnitudesAndStiffnessesAndTheL1OfPositiveOnes) {
  body::BodyDesign<double> design{};
  design.moment_arm_m.fill(0.01);
  design.moment_arm_m[3] = -0.02;
  design.moment_arm_m[9] = -0.03;
  design.stiffness.fill(100.0);
  design.stiffness[4] = -50.0;
  const RewardConfig reward{
      .alpha = 0.0, .beta1 = 10.0, .beta2 = 0.001, .gamma = 0.1, .torque_weight = 0.0,
      .success_distance_m = 15.0};
  const BodyPenalties penalties = body_penalties(design, reward);
  EXPECT_DOUBLE_EQ(penalties.negative_penalty, 10.0 * 0.05 + 0.001 * 50.0);
  EXPECT_DOUBLE_EQ(penalties.l1_penalty, 0.1 * 12 * 0.01);
}

TEST(BodyPenalties, AreZeroForAnAllPositiveDesignWithoutL1) {
  body::BodyDesign<double> design{};
  design.moment_arm_m.fill(0.05);
  design.stiffness.fill(300.0);
  const BodyPenalties penalties =
      body_penalties(design, RewardConfig{.alpha = 0.01, .beta1 = 10.0, .beta2 = 0.001,
                                          .gamma = 0.0, .torque_weight = 0.0,
                                          .success_distance_m = 15.0});
  EXPECT_EQ(penalties.negative_penalty, 0.0);
  EXPECT_EQ(penalties.l1_penalty, 0.0);
}

}  // namespace
}  // namespace ep
