// The body penalties of the reward (host/sim/reward.h): the paper's Eq. (13)-(14), and the
// pulleys too small to build beside the largest.
#include "host/sim/reward.h"

#include <gtest/gtest.h>

namespace ep {
namespace {

// The body terms' weights these tests use (the paper's beta1 and beta2, the export's ratio);
// the episode terms, which body_penalties does not read, are off.
RewardConfig body_weights(double gamma, double pulley_ratio_weight) {
  return {.alpha = 0.0,
          .beta1 = 10.0,
          .beta2 = 0.001,
          .gamma = gamma,
          .torque_weight = 0.0,
          .pulley_ratio_weight = pulley_ratio_weight,
          .max_pulley_ratio = 30.0,
          .success_distance_m = 15.0};
}

TEST(BodyPenalties, PenalizeNegativeMagnitudesAndStiffnessesAndTheL1OfPositiveOnes) {
  body::BodyDesign<double> design{};
  design.moment_arm_m.fill(0.01);
  design.moment_arm_m[3] = -0.02;
  design.moment_arm_m[9] = -0.03;
  design.stiffness.fill(100.0);
  design.stiffness[4] = -50.0;
  const BodyPenalties penalties = body_penalties(design, body_weights(0.1, 0.0));
  EXPECT_DOUBLE_EQ(penalties.negative_penalty, 10.0 * 0.05 + 0.001 * 50.0);
  EXPECT_DOUBLE_EQ(penalties.l1_penalty, 0.1 * 12 * 0.01);
}

TEST(BodyPenalties, AreZeroForAnAllPositiveDesignWithoutL1) {
  body::BodyDesign<double> design{};
  design.moment_arm_m.fill(0.05);
  design.stiffness.fill(300.0);
  const BodyPenalties penalties = body_penalties(design, body_weights(0.0, 1000.0));
  EXPECT_EQ(penalties.negative_penalty, 0.0);
  EXPECT_EQ(penalties.l1_penalty, 0.0);
  EXPECT_EQ(penalties.pulley_ratio_penalty, 0.0);
}

TEST(BodyPenalties, PulleyRatioChargesEveryPulleyBelowTheLargestOverTheRatio) {
  body::BodyDesign<double> design{};
  design.moment_arm_m.fill(0.01);
  design.moment_arm_m[0] = 0.12;    // the largest: the smallest buildable is 0.12 / 30 = 4 mm
  design.moment_arm_m[5] = 0.003;   // 1 mm short
  design.moment_arm_m[7] = 0.0035;  // 0.5 mm short
  design.moment_arm_m[9] = -0.001;  // negative: P_neg's, not P_R's
  design.stiffness.fill(300.0);
  const RewardConfig reward = body_weights(0.0, 1000.0);
  const BodyPenalties penalties = body_penalties(design, reward);
  EXPECT_NEAR(penalties.pulley_ratio_penalty, 1000.0 * (0.001 + 0.0005), 1e-12);
  EXPECT_DOUBLE_EQ(penalties.negative_penalty, 10.0 * 0.001);
  // Within the ratio: nothing; and the term is off at weight 0.
  design.moment_arm_m[5] = design.moment_arm_m[7] = 0.004;
  design.moment_arm_m[9] = 0.01;
  EXPECT_EQ(body_penalties(design, reward).pulley_ratio_penalty, 0.0);
  design.moment_arm_m[5] = 0.0001;
  RewardConfig off = reward;
  off.pulley_ratio_weight = 0.0;
  EXPECT_EQ(body_penalties(design, off).pulley_ratio_penalty, 0.0);
  EXPECT_GT(body_penalties(design, reward).pulley_ratio_penalty, 3.8);
}

}  // namespace
}  // namespace ep
