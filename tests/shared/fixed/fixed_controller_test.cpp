// The fixed-point controller step (shared/fixed/fixed_controller.h) on hand-made weights whose
// results can be worked out exactly, and on random weights: no input leaves the int16 ranges.
#include "shared/fixed/fixed_controller.h"

#include <gtest/gtest.h>

#include <random>

#include "shared/body/body_network.h"
#include "tests/support/random_weights.h"

namespace ep::fixed {
namespace {

constexpr Requantizer kIdentity{1 << 14, 14};  // multiplies by exactly 1

ControllerWeights one_layer(test::WeightsKind kind) {
  ControllerWeights weights;
  weights.output = kind.output;
  weights.muscles = kind.muscles;
  weights.layer_count = 1;
  weights.input_count = 12;
  weights.control_period_us = 5000;
  QuantizedLayer& layer = weights.layers[0];
  layer.inputs = 12;
  layer.outputs = std::uint16_t(weights.output_count());
  layer.requantizer = kIdentity;
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    weights.actuators[std::size_t(joint)] = {std::uint8_t(joint + 1), 1, 1000, -100, 100};
  }
  weights.body.torque = kIdentity;
  weights.body.extension = kIdentity;
  weights.body.stretch = kIdentity;
  weights.body.tension = kIdentity;
  return weights;
}

TEST(FixedController, DirectModePassesTheNetworkOutputThroughTheTorqueLimit) {
  ControllerWeights weights = one_layer(test::kDirect);
  for (int joint = 0; joint < 6; ++joint) weights.layers[0].weights[std::size_t(joint * 12 + joint)] = 3;
  weights.layers[0].bias[5] = 7;
  const std::int16_t observation[12] = {10, -20, 300, -400, 0, 1, 0, 0, 0, 0, 0, 0};
  ControllerStep step;
  run_controller(weights, observation, step);
  EXPECT_EQ(step.torque[0], 30);
  EXPECT_EQ(step.torque[1], -60);
  EXPECT_EQ(step.torque[2], 900);
  EXPECT_EQ(step.torque[3], -1000);  // -1200 clamped to the limit
  EXPECT_EQ(step.torque[5], 10);
  EXPECT_EQ(step.saturated_joints, 1u << 3);
}

TEST(FixedController, TanhLayerFeedsTheTableQ15Output) {
  ControllerWeights weights = one_layer(test::kDirect);
  weights.layer_count = 2;
  QuantizedLayer& hidden = weights.layers[0];
  hidden.outputs = 1;
  hidden.activation = LayerActivation::tanh;
  hidden.weights[0] = 1;  // pre-activation = angle 0 in Q3.12
  QuantizedLayer& output = weights.layers[1];
  output.inputs = 1;
  output.outputs = 6;
  output.requantizer = {1 << 14, 29};  // 2^-15: from Q0.15 to units
  output.weights[0] = 1000;
  for (int joint = 0; joint < 6; ++joint) weights.actuators[std::size_t(joint)].torque_limit = 32767;
  const std::int16_t observation[12] = {4096};  // x = 1.0
  ControllerStep step;
  run_controller(weights, observation, step);
  EXPECT_EQ(step.activations[0][0], tanh_q15(4096));
  EXPECT_NEAR(step.torque[0], 1000.0 * std::tanh(1.0), 1.5);
}

TEST(FixedController, PhysicalModeGivesRTransposeTimesTheActiveForce) {
  ControllerWeights weights = one_layer(test::kPhysical);
  for (int magnitude = 0; magnitude < body::kMomentArmCount; ++magnitude) {
    weights.body.moment_arm[std::size_t(magnitude)] = std::int16_t(magnitude + 1);
  }
  std::array<int, 20> force{};
  for (int muscle = 0; muscle < 20; ++muscle) {
    force[std::size_t(muscle)] = 3 * muscle - 25;
    weights.layers[0].bias[std::size_t(muscle)] = force[std::size_t(muscle)];
  }
  const std::int16_t observation[12] = {};
  ControllerStep step;
  run_controller(weights, observation, step);
  body::BodyDesign<double> design{};
  for (int magnitude = 0; magnitude < body::kMomentArmCount; ++magnitude) {
    design.moment_arm_m[std::size_t(magnitude)] = magnitude + 1;
  }
  const auto leg_body = body::make_leg_body(design);
  for (int leg = 0; leg < 2; ++leg) {
    body::MuscleVector<double> leg_force{};
    for (int muscle = 0; muscle < 10; ++muscle) leg_force[std::size_t(muscle)] = force[std::size_t(leg * 10 + muscle)];
    const auto torque = body::joint_torque_from_muscle_force_nm(leg_body, leg_force);
    for (int joint = 0; joint < 3; ++joint) {
      EXPECT_EQ(step.torque[std::size_t(leg * 3 + joint)], std::int16_t(torque[std::size_t(joint)]));
    }
  }
}

TEST(FixedController, EmulatedModeAddsOnlyStretchedSprings) {
  ControllerWeights weights = one_layer(test::kEmulated);
  weights.body.moment_arm[0] = 2;  // muscle 0: +r0 at the hip
  weights.body.moment_arm[11] = 2;  // muscle 7: -r11 at the hip
  weights.body.stiffness[0] = 3;
  weights.body.stiffness[7] = 3;
  std::int16_t observation[12] = {5};  // hip_l angle
  ControllerStep step;
  run_controller(weights, observation, step);
  // Muscle 0 is stretched by 2 * 5 = 10: tension (3 * 10)^2 = 900; muscle 7 is slack.
  EXPECT_EQ(step.muscle_tension[0], 900);
  EXPECT_EQ(step.muscle_tension[7], 0);
  EXPECT_EQ(step.torque[0], -1000);  // -2 * 900 = -1800, clamped
  EXPECT_EQ(step.saturated_joints & 1u, 1u);
  observation[0] = -5;
  run_controller(weights, observation, step);
  EXPECT_EQ(step.muscle_tension[0], 0);
  EXPECT_EQ(step.muscle_tension[7], 900);
  EXPECT_EQ(step.torque[0], 1000);  // +2 * 900 through the negative arm, clamped
}

TEST(FixedController, RandomWeightsAndExtremeInputsStayWithinLimits) {
  std::mt19937_64 random(11);
  std::uniform_int_distribution<int> int16_value(-32768, 32767);
  for (int trial = 0; trial < 300; ++trial) {
    const test::WeightsKind kind = test::kWeightsKinds[trial % 3];
    const ControllerWeights weights =
        test::random_weights(random, kind, trial % 2 ? std::initializer_list<int>{1}
                                                     : std::initializer_list<int>{32, 32});
    std::int16_t observation[12];
    for (std::int16_t& value : observation) {
      value = trial % 5 == 0 ? std::int16_t(trial % 10 ? 32767 : -32768)
                             : std::int16_t(int16_value(random));
    }
    ControllerStep step;
    run_controller(weights, observation, step);
    for (int joint = 0; joint < 6; ++joint) {
      ASSERT_LE(std::abs(step.torque[std::size_t(joint)]),
                weights.actuators[std::size_t(joint)].torque_limit);
    }
  }
}

}  // namespace
}  // namespace ep::fixed
