// The search-vector layout (host/train/parameter_layout.h): sizes, names, scaling, constraints.
#include "host/train/parameter_layout.h"

#include <cmath>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/common/random.h"
#include "host/config/settings.h"

namespace ep::train {
namespace {

TEST(ParameterLayout, SingleNeuronEmbodiedHasEightySevenNamedParameters) {
  const RunConfig config = default_run_config();
  const ParameterLayout layout(config);
  // 12 obs -> 1 -> 20, plus r (14), k (10), b (10).
  EXPECT_EQ(layout.size(), 12 + 1 + 20 + 20 + 14 + 10 + 10);
  std::vector<std::string> names;
  int offset = 0;
  for (const ParameterBlock& block : layout.blocks()) {
    names.push_back(block.name);
    EXPECT_EQ(block.offset, offset);
    offset += block.size;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"layer0.weights", "layer0.bias", "layer1.weights",
                                             "layer1.bias", "body.moment_arm_m", "body.stiffness",
                                             "body.bias_m"}));
}

TEST(ParameterLayout, ConventionalControllerHasNoBody) {
  RunConfig config = default_run_config();
  config.controller.kind = ControllerKind::conventional;
  config.controller.hidden_sizes = {16, 16};
  const ParameterLayout layout(config);
  EXPECT_EQ(layout.size(), (12 * 16 + 16) + (16 * 16 + 16) + (16 * 6 + 6));
  const Design design = layout.decode(std::vector<double>(std::size_t(layout.size()), 0.1));
  EXPECT_FALSE(design.body.has_value());
  EXPECT_EQ(design.controller.output_size(), 6);
  EXPECT_EQ(design.controller.hidden_sizes(), (std::vector<int>{16, 16}));
  // Output layer in N m: 0.1 * torque_weight_nm / sqrt(16 inputs).
  EXPECT_DOUBLE_EQ(design.controller.layers().back().weights[0],
                   0.1 * config.search.torque_weight_nm / 4.0);
}

TEST(ParameterLayout, InitialMeanDecodesToThePrototypesStartingBody) {
  const RunConfig config = default_run_config();
  const ParameterLayout layout(config);
  const Eigen::VectorXd mean = layout.initial_mean();
  const Design design =
      layout.decode(std::span<const double>(mean.data(), std::size_t(mean.size())));
  ASSERT_TRUE(design.body.has_value());
  for (double r : design.body->moment_arm_m) EXPECT_DOUBLE_EQ(r, 0.05);
  for (double k : design.body->stiffness) EXPECT_DOUBLE_EQ(k, 300.0);
  for (double b : design.body->bias_m) EXPECT_EQ(b, 0.0);
}

TEST(ParameterLayout, SoftConstraintsLetMagnitudesGoNegative) {
  RunConfig config = default_run_config();
  config.train.constraints = ConstraintMode::soft;
  const ParameterLayout layout(config);
  std::vector<double> x(std::size_t(layout.size()), -0.5);
  const Design design = layout.decode(x);
  EXPECT_DOUBLE_EQ(design.body->moment_arm_m[3], -0.025);
  EXPECT_DOUBLE_EQ(design.body->stiffness[2], -150.0);
}

TEST(ParameterLayout, HardConstraintsKeepMagnitudesPositive) {
  RunConfig config = default_run_config();
  config.train.constraints = ConstraintMode::hard;
  const ParameterLayout layout(config);
  std::vector<double> x(std::size_t(layout.size()), -3.0);
  const Design design = layout.decode(x);
  for (double r : design.body->moment_arm_m) EXPECT_DOUBLE_EQ(r, 0.05 * std::exp(-3.0));
  for (double k : design.body->stiffness) EXPECT_DOUBLE_EQ(k, 300.0 * std::exp(-3.0));
  EXPECT_DOUBLE_EQ(design.body->bias_m[0], -0.06);  // biases stay linear
  const Eigen::VectorXd mean = layout.initial_mean();
  const Design start =
      layout.decode(std::span<const double>(mean.data(), std::size_t(mean.size())));
  EXPECT_DOUBLE_EQ(start.body->moment_arm_m[0], 0.05);
}

TEST(ParameterLayout, PhaseClockAddsTwoInputs) {
  RunConfig config = default_run_config();
  config.observation.phase_clock_hz = 1.5;
  const ParameterLayout layout(config);
  EXPECT_EQ(layout.blocks()[0].size, 14);
}

// The velocity inputs' own scale: only the first layer's columns 6..11 change, for both
// controller kinds, the phase clock's columns keep the angles' scale, and encode still undoes
// decode.
TEST(ParameterLayout, VelocityWeightFactorScalesOnlyTheFirstLayersVelocityColumns) {
  for (const ControllerKind kind : {ControllerKind::embodied, ControllerKind::conventional}) {
    RunConfig config = default_run_config();
    config.controller.kind = kind;
    config.controller.hidden_sizes =
        kind == ControllerKind::embodied ? std::vector<int>{2} : std::vector<int>{3, 2};
    config.observation.phase_clock_hz = 1.0;
    const ParameterLayout plain_layout(config);
    const std::vector<double> ones(std::size_t(plain_layout.size()), 1.0);
    const Design plain = plain_layout.decode(ones);
    config.search.velocity_weight_factor = 0.1;
    const ParameterLayout layout(config);
    ASSERT_EQ(layout.size(), plain_layout.size());
    const Design scaled = layout.decode(ones);
    const std::vector<DenseLayer>& before = plain.controller.layers();
    const std::vector<DenseLayer>& after = scaled.controller.layers();
    ASSERT_EQ(before.size(), after.size());
    const int inputs = after[0].inputs;
    ASSERT_EQ(inputs, 14);
    for (std::size_t index = 0; index < after[0].weights.size(); ++index) {
      const int column = int(index) % inputs;
      const double expected = (column >= 6 && column < 12 ? 0.1 : 1.0) * before[0].weights[index];
      EXPECT_DOUBLE_EQ(after[0].weights[index], expected) << "column " << column;
    }
    for (std::size_t layer = 1; layer < after.size(); ++layer) {
      EXPECT_EQ(after[layer].weights, before[layer].weights) << "layer " << layer;
    }
    const Eigen::VectorXd back = layout.encode(scaled);
    for (int index = 0; index < layout.size(); ++index) EXPECT_NEAR(back[index], 1.0, 1e-12);
  }
}

// A starting design's coordinates: encode undoes decode for every shape and constraint mode,
// so training from a design starts exactly where that design is.
TEST(ParameterLayout, EncodeGivesBackTheSearchVectorOfADecodedDesign) {
  Random random(3);
  for (const auto& [kind, hidden, mode] :
       {std::tuple{ControllerKind::embodied, std::vector<int>{1}, ConstraintMode::hard},
        std::tuple{ControllerKind::embodied, std::vector<int>{4}, ConstraintMode::soft},
        std::tuple{ControllerKind::conventional, std::vector<int>{3, 2}, ConstraintMode::hard}}) {
    RunConfig config = default_run_config();
    config.controller.kind = kind;
    config.controller.hidden_sizes = hidden;
    config.train.constraints = mode;
    const ParameterLayout layout(config);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> x(std::size_t(layout.size()));
      for (double& value : x) value = random.uniform(-2, 2);
      const Eigen::VectorXd back = layout.encode(layout.decode(x));
      ASSERT_EQ(back.size(), layout.size());
      for (int index = 0; index < layout.size(); ++index) {
        EXPECT_NEAR(back[index], x[std::size_t(index)], 1e-12) << index;
      }
    }
  }
}

TEST(ParameterLayout, AFixedBodyIsLeftOutOfTheSearchAndInEveryDesign) {
  const RunConfig config = default_run_config();
  const ParameterLayout searched(config);
  const Design start = searched.decode(std::vector<double>(std::size_t(searched.size()), 0.3));
  const ParameterLayout fixed(config, start.body);
  EXPECT_EQ(fixed.size(), searched.size() - 34);
  for (const ParameterBlock& block : fixed.blocks())
    EXPECT_EQ(block.name.rfind("body.", 0), std::string::npos);
  const Design design = fixed.decode(std::vector<double>(std::size_t(fixed.size()), -0.7));
  ASSERT_TRUE(design.body.has_value());
  EXPECT_EQ(design.body->moment_arm_m, start.body->moment_arm_m);
  EXPECT_EQ(design.body->stiffness, start.body->stiffness);
  EXPECT_EQ(design.body->bias_m, start.body->bias_m);
  EXPECT_EQ(fixed.encode(start).size(), fixed.size());
}

TEST(ParameterLayout, EncodeRefusesADesignOfAnotherShapeOrANegativeArmInHardMode) {
  RunConfig config = default_run_config();
  const ParameterLayout layout(config);
  Design design = layout.decode(std::vector<double>(std::size_t(layout.size()), 0.1));
  design.body->moment_arm_m[3] = -0.01;
  EXPECT_THROW(layout.encode(design), InputError);
  config.controller.hidden_sizes = {2};
  const ParameterLayout wider(config);
  EXPECT_THROW(wider.encode(layout.decode(std::vector<double>(std::size_t(layout.size()), 0.1))),
               InputError);
}

}  // namespace
}  // namespace ep::train
