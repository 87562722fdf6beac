// The float controller (host/control/mlp_controller.h): arithmetic and shape checks.
#include "host/control/mlp_controller.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "host/common/input_error.h"

namespace ep {
namespace {

TEST(MlpController, ComputesTanhHiddenLayerThenLinearOutput) {
  // 2 inputs -> 2 tanh -> 3 identity.
  const MlpController controller({
      DenseLayer{2, 2, Activation::tanh, {0.5, -1.0, 2.0, 0.25}, {0.1, -0.2}},
      DenseLayer{2, 3, Activation::identity, {1.0, 2.0, -1.0, 0.5, 0.0, 3.0}, {0.0, 1.0, -1.0}},
  });
  const std::vector<double> input = {0.3, -0.7};
  std::vector<double> output(3);
  std::vector<double> scratch(std::size_t(controller.scratch_size()));
  controller.evaluate(input, output, scratch);
  const double h0 = std::tanh(0.5 * 0.3 - 1.0 * -0.7 + 0.1);
  const double h1 = std::tanh(2.0 * 0.3 + 0.25 * -0.7 - 0.2);
  EXPECT_DOUBLE_EQ(output[0], h0 + 2.0 * h1);
  EXPECT_DOUBLE_EQ(output[1], -h0 + 0.5 * h1 + 1.0);
  EXPECT_DOUBLE_EQ(output[2], 3.0 * h1 - 1.0);
  EXPECT_EQ(controller.hidden_sizes(), std::vector<int>{2});
}

TEST(MlpController, DeepNetworkReusesScratchCorrectly) {
  // 1 -> 3 -> 3 -> 3 -> 1 with identity layers: the output is the product of the weights.
  std::vector<DenseLayer> layers;
  layers.push_back({1, 3, Activation::identity, {1, 2, 3}, {0, 0, 0}});
  for (int index = 0; index < 2; ++index) {
    layers.push_back({3, 3, Activation::identity, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}});
  }
  layers.push_back({3, 1, Activation::identity, {1, 1, 1}, {0.5}});
  const MlpController controller(std::move(layers));
  std::vector<double> output(1);
  std::vector<double> scratch(std::size_t(controller.scratch_size()));
  const std::vector<double> input = {2.0};
  controller.evaluate(input, output, scratch);
  EXPECT_DOUBLE_EQ(output[0], 2.0 * (1 + 2 + 3) + 0.5);
}

TEST(MlpController, RejectsLayersThatDoNotChain) {
  EXPECT_THROW(MlpController({DenseLayer{2, 3, Activation::tanh, std::vector<double>(6), {0, 0, 0}},
                              DenseLayer{2, 1, Activation::identity, {1, 1}, {0}}}),
               InputError);
}

TEST(MlpController, RejectsWeightAndBiasSizesThatDisagreeWithTheShape) {
  EXPECT_THROW(MlpController({DenseLayer{2, 2, Activation::tanh, {1, 2, 3}, {0, 0}}}), InputError);
  EXPECT_THROW(MlpController({DenseLayer{2, 2, Activation::tanh, {1, 2, 3, 4}, {0}}}), InputError);
  EXPECT_THROW(MlpController(std::vector<DenseLayer>{}), InputError);
}

}  // namespace
}  // namespace ep
