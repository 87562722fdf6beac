// Properties of the body network forward pass (shared/body/body_network.h), checked over many
// random designs and postures drawn from a fixed seed.
#include "shared/body/body_network.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/shared/body/random_body.h"

namespace ep::body {
namespace {

TEST(MomentArmMatrix, PlacesTheFourteenMagnitudesWithThePapersSignPattern) {
  std::array<double, kMomentArmCount> magnitudes{};
  for (int index = 0; index < kMomentArmCount; ++index) magnitudes[index] = index + 1.0;
  const MomentArmMatrix<double> matrix = moment_arm_matrix(magnitudes);
  // Paper Eq. (16) with r_k = k + 1.
  const MomentArmMatrix<double> expected = {{{1, 0, 0},
                                             {0, 2, 0},
                                             {0, 0, 3},
                                             {4, 5, 0},
                                             {-6, -7, 0},
                                             {0, 8, 9},
                                             {0, -10, -11},
                                             {-12, 0, 0},
                                             {0, -13, 0},
                                             {0, 0, -14}}};
  EXPECT_EQ(matrix, expected);
}

TEST(LegTopology, HasSixMonoAndFourBiArticularMuscles) {
  int mono = 0;
  int bi = 0;
  for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
    (spanned_joint_count(muscle) == 1 ? mono : bi) += 1;
  }
  EXPECT_EQ(mono, 6);
  EXPECT_EQ(bi, 4);
}

TEST(Relu2, IsZeroWhenSlackAndSquareWhenStretched) {
  EXPECT_EQ(relu2(-0.5), 0.0);
  EXPECT_EQ(relu2(0.0), 0.0);
  EXPECT_EQ(relu2(3.0), 9.0);
  EXPECT_EQ(relu2(-2.0f), 0.0f);
}

TEST(BodyNetwork, SlackMusclesProduceNoPassiveForce) {
  std::mt19937_64 generator(20260101);
  for (int trial = 0; trial < 2000; ++trial) {
    const LegBody<double> body = make_leg_body(test::random_body_design(generator));
    const JointVector<double> angle = test::random_joint_angles(generator);
    const MuscleVector<double> extension = muscle_extension_m(body, angle);
    const MuscleVector<double> tension = passive_tension_n(body, extension);
    for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
      if (extension[muscle] <= 0.0) {
        EXPECT_EQ(tension[muscle], 0.0) << "slack muscle " << muscle << " pulls";
      } else {
        EXPECT_GT(tension[muscle], 0.0) << "stretched muscle " << muscle << " is slack";
      }
    }
  }
}

TEST(BodyNetwork, AllSlackBodyPassesTheActiveForcesStraightThrough) {
  std::mt19937_64 generator(20260102);
  for (int trial = 0; trial < 2000; ++trial) {
    BodyDesign<double> design = test::random_body_design(generator);
    // Bias every muscle far enough below its natural length that no posture in the sampled
    // range stretches it: |R theta| <= sum of |r| * max angle.
    for (double& bias : design.bias_m) bias = -1.0;
    const LegBody<double> body = make_leg_body(design);
    const JointVector<double> angle = test::random_joint_angles(generator);
    const MuscleVector<double> active = test::random_active_force(generator);
    EXPECT_EQ(joint_torque_nm(body, angle, active),
              joint_torque_from_muscle_force_nm(body, active));
    EXPECT_EQ(passive_joint_torque_nm(body, angle), (JointVector<double>{}));
  }
}

TEST(BodyNetwork, TorqueIsPassivePlusActive) {
  std::mt19937_64 generator(20260103);
  for (int trial = 0; trial < 2000; ++trial) {
    const LegBody<double> body = make_leg_body(test::random_body_design(generator));
    const JointVector<double> angle = test::random_joint_angles(generator);
    const MuscleVector<double> active = test::random_active_force(generator);
    const JointVector<double> total = joint_torque_nm(body, angle, active);
    const JointVector<double> passive = passive_joint_torque_nm(body, angle);
    const JointVector<double> driven = joint_torque_from_muscle_force_nm(body, active);
    for (int joint = 0; joint < kJointsPerLeg; ++joint) {
      const double scale = 1.0 + std::abs(passive[joint]) + std::abs(driven[joint]);
      EXPECT_NEAR(total[joint], passive[joint] + driven[joint], 1e-12 * scale);
    }
  }
}

// Central differences of tau(theta) against the analytic Jacobian. ReLU2 is continuously
// differentiable, so the check holds at the slack boundary as well.
TEST(BodyNetwork, AnalyticJacobianMatchesFiniteDifferences) {
  std::mt19937_64 generator(20260104);
  constexpr double kStep = 1e-6;
  for (int trial = 0; trial < 2000; ++trial) {
    const LegBody<double> body = make_leg_body(test::random_body_design(generator));
    const JointVector<double> angle = test::random_joint_angles(generator);
    const MuscleVector<double> active = test::random_active_force(generator);
    const JointMatrix<double> jacobian = joint_torque_jacobian(body, angle);
    double largest = 1.0;
    for (const auto& row : jacobian) {
      for (double value : row) largest = std::max(largest, std::abs(value));
    }
    for (int column = 0; column < kJointsPerLeg; ++column) {
      JointVector<double> plus = angle;
      JointVector<double> minus = angle;
      plus[column] += kStep;
      minus[column] -= kStep;
      const JointVector<double> torque_plus = joint_torque_nm(body, plus, active);
      const JointVector<double> torque_minus = joint_torque_nm(body, minus, active);
      for (int row = 0; row < kJointsPerLeg; ++row) {
        const double numeric = (torque_plus[row] - torque_minus[row]) / (2.0 * kStep);
        EXPECT_NEAR(jacobian[row][column], numeric, 1e-5 * largest)
            << "trial " << trial << " d tau_" << row << " / d theta_" << column;
      }
    }
  }
}

// A first statement of the Jacobian wrote it as -R^T diag(2 K ReLU(K z1)) K R, with K twice.
// That form is off by a factor k_i per muscle; this test keeps the discrepancy visible.
TEST(BodyNetwork, JacobianWithStiffnessAppliedTwiceDisagreesWithFiniteDifferences) {
  std::mt19937_64 generator(20260105);
  int disagreements = 0;
  int stretched_cases = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const LegBody<double> body = make_leg_body(test::random_body_design(generator));
    const JointVector<double> angle = test::random_joint_angles(generator);
    const MuscleVector<double> extension = muscle_extension_m(body, angle);
    JointMatrix<double> doubled{};
    bool any_stretched = false;
    for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
      const double stretch = body.stiffness[muscle] * extension[muscle];
      if (stretch <= 0.0) continue;
      any_stretched = true;
      const double k = body.stiffness[muscle];
      for (int row = 0; row < kJointsPerLeg; ++row) {
        for (int column = 0; column < kJointsPerLeg; ++column) {
          doubled[row][column] -= body.moment_arm_m[muscle][row] * 2.0 * k * stretch * k *
                                  body.moment_arm_m[muscle][column];
        }
      }
    }
    if (!any_stretched) continue;
    ++stretched_cases;
    const JointMatrix<double> correct = joint_torque_jacobian(body, angle);
    double difference = 0.0;
    double size = 0.0;
    for (int row = 0; row < kJointsPerLeg; ++row) {
      for (int column = 0; column < kJointsPerLeg; ++column) {
        difference = std::max(difference, std::abs(doubled[row][column] - correct[row][column]));
        size = std::max(size, std::abs(correct[row][column]));
      }
    }
    disagreements += difference > 1e-3 * size;
  }
  ASSERT_GT(stretched_cases, 100);
  EXPECT_EQ(disagreements, stretched_cases);
}

TEST(BodyNetwork, FloatInstantiationAgreesWithDouble) {
  std::mt19937_64 generator(20260106);
  for (int trial = 0; trial < 500; ++trial) {
    const BodyDesign<double> design = test::random_body_design(generator);
    const JointVector<double> angle = test::random_joint_angles(generator);
    const MuscleVector<double> active = test::random_active_force(generator);
    BodyDesign<float> design_float{};
    std::transform(design.moment_arm_m.begin(), design.moment_arm_m.end(),
                   design_float.moment_arm_m.begin(), [](double v) { return float(v); });
    std::transform(design.stiffness.begin(), design.stiffness.end(), design_float.stiffness.begin(),
                   [](double v) { return float(v); });
    std::transform(design.bias_m.begin(), design.bias_m.end(), design_float.bias_m.begin(),
                   [](double v) { return float(v); });
    JointVector<float> angle_float{};
    std::transform(angle.begin(), angle.end(), angle_float.begin(),
                   [](double v) { return float(v); });
    MuscleVector<float> active_float{};
    std::transform(active.begin(), active.end(), active_float.begin(),
                   [](double v) { return float(v); });
    const JointVector<double> torque = joint_torque_nm(make_leg_body(design), angle, active);
    const JointVector<float> torque_float =
        joint_torque_nm(make_leg_body(design_float), angle_float, active_float);
    // Passive tension can reach 1e6 N; compare relative to the largest term involved.
    const MuscleVector<double> tension =
        passive_tension_n(make_leg_body(design), muscle_extension_m(make_leg_body(design), angle));
    const double scale = 1.0 + *std::max_element(tension.begin(), tension.end()) +
                         *std::max_element(active.begin(), active.end());
    for (int joint = 0; joint < kJointsPerLeg; ++joint) {
      EXPECT_NEAR(double(torque_float[joint]), torque[joint], 1e-5 * scale);
    }
  }
}

}  // namespace
}  // namespace ep::body
