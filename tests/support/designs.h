// Designs for tests: the shipped hand-made one, and small constructed ones.
#pragma once

#include <random>
#include <vector>

#include "host/design/design.h"
#include "host/design/design_file.h"
#include "tests/support/paths.h"

namespace ep::test {

inline Design hand_made_design() { return load_design_file(hand_made_design_path()).design; }

// A layer with every weight and bias drawn uniformly from [-scale, scale].
inline DenseLayer random_layer(std::mt19937_64& generator, int inputs, int outputs,
                               Activation activation, double scale) {
  std::uniform_real_distribution<double> value(-scale, scale);
  DenseLayer layer{inputs, outputs, activation, {}, {}};
  for (int index = 0; index < inputs * outputs; ++index) layer.weights.push_back(value(generator));
  for (int index = 0; index < outputs; ++index) layer.bias.push_back(value(generator));
  return layer;
}

// obs (12) -> hidden tanh -> 6 torques, random weights; output scale in N m.
inline Design random_conventional_design(std::uint64_t seed, int hidden, double torque_scale_nm) {
  std::mt19937_64 generator(seed);
  std::vector<DenseLayer> layers;
  layers.push_back(random_layer(generator, 12, hidden, Activation::tanh, 1.0));
  layers.push_back(random_layer(generator, hidden, 6, Activation::identity, torque_scale_nm));
  return Design{ControllerKind::conventional, MlpController(std::move(layers)), std::nullopt};
}

// An embodied design whose controller outputs the constant forces `active_force_n` (20).
inline Design constant_force_design(const body::BodyDesign<double>& body,
                                    const std::vector<double>& active_force_n) {
  std::vector<DenseLayer> layers;
  layers.push_back(DenseLayer{12, 1, Activation::tanh, std::vector<double>(12, 0.0), {0.0}});
  layers.push_back(
      DenseLayer{1, 20, Activation::identity, std::vector<double>(20, 0.0), active_force_n});
  return Design{ControllerKind::embodied, MlpController(std::move(layers)), body};
}

// A body whose muscles are all slack in every reachable posture: no passive force at all.
inline body::BodyDesign<double> slack_body() {
  body::BodyDesign<double> body{};
  body.moment_arm_m.fill(0.03);
  body.stiffness.fill(500.0);
  body.bias_m.fill(-1.0);
  return body;
}

}  // namespace ep::test
