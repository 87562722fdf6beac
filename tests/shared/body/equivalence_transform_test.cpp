// The equivalence transform (shared/body/equivalence_transform.h): tau is invariant under
// R' = aR, K' = a^(-3/2) K, b' = ab, f_a' = f_a / a, and is NOT invariant with the paper's
// printed f_a' = a^(-3/2) f_a.
#include "shared/body/equivalence_transform.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/shared/body/random_body.h"

namespace ep::body {
namespace {

// Largest magnitude among the terms that make up tau: the scale for a relative tolerance.
double torque_term_scale(const LegBody<double>& body, const JointVector<double>& angle,
                         const MuscleVector<double>& active) {
  const MuscleVector<double> tension = passive_tension_n(body, muscle_extension_m(body, angle));
  double largest = 1.0;
  for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
    largest = std::max(largest, std::abs(tension[muscle]) + std::abs(active[muscle]));
  }
  return largest * 0.15;  // times the largest moment arm drawn
}

TEST(EquivalenceTransform, KeepsTorqueForEveryDesignPostureAndScale) {
  std::mt19937_64 generator(20261212);
  for (int trial = 0; trial < 5000; ++trial) {
    const BodyDesign<double> design = test::random_body_design(generator);
    const JointVector<double> angle = test::random_joint_angles(generator);
    const MuscleVector<double> active = test::random_active_force(generator);
    const double scale = test::random_transform_scale(generator);

    const LegBody<double> body = make_leg_body(design);
    const LegBody<double> scaled_body = make_leg_body(scale_body_design(design, scale));
    const JointVector<double> torque = joint_torque_nm(body, angle, active);
    const JointVector<double> scaled_torque =
        joint_torque_nm(scaled_body, angle, scale_active_force_n(active, scale));
    const double tolerance = 1e-12 * torque_term_scale(body, angle, active);
    for (int joint = 0; joint < kJointsPerLeg; ++joint) {
      ASSERT_NEAR(scaled_torque[joint], torque[joint], tolerance)
          << "trial " << trial << " a = " << scale << " joint " << joint;
    }
  }
}

TEST(EquivalenceTransform, PapersPrintedActiveForceScalingBreaksInvariance) {
  std::mt19937_64 generator(20261213);
  int broken = 0;
  constexpr int kTrials = 5000;
  for (int trial = 0; trial < kTrials; ++trial) {
    const BodyDesign<double> design = test::random_body_design(generator);
    const JointVector<double> angle = test::random_joint_angles(generator);
    const MuscleVector<double> active = test::random_active_force(generator);
    const double scale = test::random_transform_scale(generator);

    MuscleVector<double> paper_active = active;  // paper Eq. (20): f_a' = a^(-3/2) f_a
    for (double& value : paper_active) value *= std::pow(scale, -1.5);
    const LegBody<double> body = make_leg_body(design);
    const LegBody<double> scaled_body = make_leg_body(scale_body_design(design, scale));
    const JointVector<double> torque = joint_torque_nm(body, angle, active);
    const JointVector<double> paper_torque = joint_torque_nm(scaled_body, angle, paper_active);
    double difference = 0.0;
    for (int joint = 0; joint < kJointsPerLeg; ++joint) {
      difference = std::max(difference, std::abs(paper_torque[joint] - torque[joint]));
    }
    // The error is (a^(-1/2) - 1) R^T f_a; with |a - 1| > 5% and |f_a| ~ 100 N it is far above
    // rounding.
    broken += difference > 1e-6 * torque_term_scale(body, angle, active);
  }
  EXPECT_EQ(broken, kTrials);
}

TEST(EquivalenceTransform, ScalesEveryPartAsStated) {
  std::mt19937_64 generator(20261214);
  const BodyDesign<double> design = test::random_body_design(generator);
  const double scale = 0.25;
  const BodyDesign<double> scaled = scale_body_design(design, scale);
  for (int index = 0; index < kMomentArmCount; ++index) {
    EXPECT_DOUBLE_EQ(scaled.moment_arm_m[index], 0.25 * design.moment_arm_m[index]);
  }
  for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
    EXPECT_DOUBLE_EQ(scaled.stiffness[muscle], 8.0 * design.stiffness[muscle]);  // 0.25^-1.5
    EXPECT_DOUBLE_EQ(scaled.bias_m[muscle], 0.25 * design.bias_m[muscle]);
  }
  const MuscleVector<double> active = test::random_active_force(generator);
  const MuscleVector<double> scaled_active = scale_active_force_n(active, scale);
  for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
    EXPECT_DOUBLE_EQ(scaled_active[muscle], 4.0 * active[muscle]);
  }
}

TEST(EquivalenceTransform, ScalingByOneIsTheIdentity) {
  std::mt19937_64 generator(20261215);
  const BodyDesign<double> design = test::random_body_design(generator);
  const BodyDesign<double> same = scale_body_design(design, 1.0);
  EXPECT_EQ(same.moment_arm_m, design.moment_arm_m);
  EXPECT_EQ(same.stiffness, design.stiffness);
  EXPECT_EQ(same.bias_m, design.bias_m);
}

TEST(NaturalLength, IsRouteLengthAtZeroMinusTheScaledBias) {
  std::mt19937_64 generator(20261216);
  std::uniform_real_distribution<double> route_m(0.05, 0.4);
  for (int trial = 0; trial < 200; ++trial) {
    const BodyDesign<double> design = test::random_body_design(generator);
    const double scale = test::random_transform_scale(generator);
    MuscleVector<double> route{};
    for (double& value : route) value = route_m(generator);
    const BodyDesign<double> scaled = scale_body_design(design, scale);
    const MuscleVector<double> length = natural_length_m(route, scaled.bias_m);
    for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
      EXPECT_DOUBLE_EQ(length[muscle], route[muscle] - scale * design.bias_m[muscle]);
    }
    // At the zero posture the built muscle is stretched by exactly b' = l(0) - l_0.
    const MuscleVector<double> extension =
        muscle_extension_m(make_leg_body(scaled), JointVector<double>{});
    for (int muscle = 0; muscle < kMusclesPerLeg; ++muscle) {
      EXPECT_NEAR(extension[muscle], route[muscle] - length[muscle], 1e-15);
    }
  }
}

}  // namespace
}  // namespace ep::body
