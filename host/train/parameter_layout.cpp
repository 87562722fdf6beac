#include "host/train/parameter_layout.h"

#include <cmath>

#include "host/common/input_error.h"
#include "host/control/observation.h"

namespace ep::train {

ParameterLayout::ParameterLayout(const RunConfig& config,
                                 std::optional<body::BodyDesign<double>> fixed_body)
    : kind_(config.controller.kind), fixed_body_(std::move(fixed_body)) {
  if (fixed_body_ && kind_ != ControllerKind::embodied) {
    throw InputError("only an embodied controller has a body to keep fixed");
  }
  if (config.controller.hidden_sizes.empty()) {
    throw InputError("controller.hidden: a controller needs at least one hidden layer");
  }
  layer_widths_.push_back(observation_size(config.observation));
  for (int width : config.controller.hidden_sizes) {
    if (width < 1) throw InputError("controller.hidden: layer widths must be at least 1");
    layer_widths_.push_back(width);
  }
  layer_widths_.push_back(controller_output_size(kind_));

  const SearchScaleConfig& search = config.search;
  const bool embodied = kind_ == ControllerKind::embodied;
  auto add = [this](std::string name, int size, double scale, bool exponential, double initial) {
    blocks_.push_back({std::move(name), size_, size, scale, exponential, initial});
    size_ += size;
  };
  const int layers = int(layer_widths_.size()) - 1;
  for (int layer = 0; layer < layers; ++layer) {
    const bool output = layer == layers - 1;
    const int inputs = layer_widths_[std::size_t(layer)];
    const int outputs = layer_widths_[std::size_t(layer + 1)];
    // Output weights are divided by sqrt(fan-in), so that the initial output spread (and with
    // it the starting torques) does not grow with the hidden width: networks of different
    // sizes start from the same place.
    const double weight_scale = !output ? search.hidden_weight
                                : embodied
                                    ? search.active_force_weight_n / std::sqrt(double(inputs))
                                    : search.torque_weight_nm / std::sqrt(double(inputs));
    const double bias_scale = !output    ? search.hidden_weight
                              : embodied ? search.active_force_bias_n
                                         : search.torque_bias_nm;
    const std::string prefix = "layer" + std::to_string(layer);
    add(prefix + ".weights", outputs * inputs, weight_scale, false, 0.0);
    if (layer == 0 && search.velocity_weight_factor != 1.0) {
      // Columns 6..11 of the observation are the joint velocities (host/control/observation.h).
      std::vector<double> factor(std::size_t(inputs), 1.0);
      for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
        factor[std::size_t(robot::kActuatedJointCount + joint)] = search.velocity_weight_factor;
      }
      blocks_.back().column_factor = std::move(factor);
    }
    add(prefix + ".bias", outputs, bias_scale, false, 0.0);
  }
  if (embodied && !fixed_body_) {
    const bool hard = config.train.constraints == ConstraintMode::hard;
    add("body.moment_arm_m", body::kMomentArmCount, search.moment_arm_m, hard, hard ? 0.0 : 1.0);
    add("body.stiffness", body::kMusclesPerLeg, search.stiffness, hard, hard ? 0.0 : 1.0);
    add("body.bias_m", body::kMusclesPerLeg, search.bias_m, false, 0.0);
  }
}

Eigen::VectorXd ParameterLayout::initial_mean() const {
  Eigen::VectorXd mean(size_);
  for (const ParameterBlock& block : blocks_) {
    mean.segment(block.offset, block.size).setConstant(block.initial_x);
  }
  return mean;
}

Design ParameterLayout::decode(std::span<const double> x) const {
  auto value = [&](const ParameterBlock& block, int index) {
    const double coordinate = x[std::size_t(block.offset + index)];
    const double scale = block.scale_of(index);
    return block.exponential ? scale * std::exp(coordinate) : scale * coordinate;
  };
  std::vector<DenseLayer> layers;
  const int layer_count = int(layer_widths_.size()) - 1;
  for (int layer = 0; layer < layer_count; ++layer) {
    const ParameterBlock& weights = blocks_[std::size_t(2 * layer)];
    const ParameterBlock& bias = blocks_[std::size_t(2 * layer + 1)];
    DenseLayer dense;
    dense.inputs = layer_widths_[std::size_t(layer)];
    dense.outputs = layer_widths_[std::size_t(layer + 1)];
    dense.activation = layer == layer_count - 1 ? Activation::identity : Activation::tanh;
    for (int index = 0; index < weights.size; ++index)
      dense.weights.push_back(value(weights, index));
    for (int index = 0; index < bias.size; ++index) dense.bias.push_back(value(bias, index));
    layers.push_back(std::move(dense));
  }
  Design design{kind_, MlpController(std::move(layers)), fixed_body_};
  if (kind_ == ControllerKind::embodied && !fixed_body_) {
    const std::size_t first = std::size_t(2 * layer_count);
    body::BodyDesign<double> body{};
    for (int index = 0; index < body::kMomentArmCount; ++index) {
      body.moment_arm_m[std::size_t(index)] = value(blocks_[first], index);
    }
    for (int index = 0; index < body::kMusclesPerLeg; ++index) {
      body.stiffness[std::size_t(index)] = value(blocks_[first + 1], index);
      body.bias_m[std::size_t(index)] = value(blocks_[first + 2], index);
    }
    design.body = body;
  }
  return design;
}

Eigen::VectorXd ParameterLayout::encode(const Design& design) const {
  const std::vector<DenseLayer>& layers = design.controller.layers();
  const int layer_count = int(layer_widths_.size()) - 1;
  bool same_shape = design.kind == kind_ && int(layers.size()) == layer_count;
  for (int layer = 0; same_shape && layer < layer_count; ++layer) {
    same_shape = layers[std::size_t(layer)].inputs == layer_widths_[std::size_t(layer)] &&
                 layers[std::size_t(layer)].outputs == layer_widths_[std::size_t(layer + 1)];
  }
  if (!same_shape) {
    throw InputError("the starting design's controller has another shape than the run's "
                     "(controller.kind, controller.hidden, observation.phase_clock_hz)");
  }
  Eigen::VectorXd x(size_);
  auto put = [&](const ParameterBlock& block, int index, double value) {
    if (block.exponential && !(value > 0.0)) {
      throw InputError("the starting design's " + block.name + "[" + std::to_string(index) +
                       "] = " + std::to_string(value) +
                       " is not positive, which hard constraints cannot represent");
    }
    const double scale = block.scale_of(index);
    x[block.offset + index] = block.exponential ? std::log(value / scale) : value / scale;
  };
  for (int layer = 0; layer < layer_count; ++layer) {
    const DenseLayer& dense = layers[std::size_t(layer)];
    const ParameterBlock& weights = blocks_[std::size_t(2 * layer)];
    const ParameterBlock& bias = blocks_[std::size_t(2 * layer + 1)];
    for (int index = 0; index < weights.size; ++index) {
      put(weights, index, dense.weights[std::size_t(index)]);
    }
    for (int index = 0; index < bias.size; ++index) {
      put(bias, index, dense.bias[std::size_t(index)]);
    }
  }
  if (kind_ == ControllerKind::embodied && !fixed_body_) {
    const std::size_t first = std::size_t(2 * layer_count);
    for (int index = 0; index < body::kMomentArmCount; ++index) {
      put(blocks_[first], index, design.body->moment_arm_m[std::size_t(index)]);
    }
    for (int index = 0; index < body::kMusclesPerLeg; ++index) {
      put(blocks_[first + 1], index, design.body->stiffness[std::size_t(index)]);
      put(blocks_[first + 2], index, design.body->bias_m[std::size_t(index)]);
    }
  }
  return x;
}

}  // namespace ep::train
