#include "host/control/mlp_controller.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "host/common/input_error.h"

namespace ep {

bool parse_activation(std::string_view text, Activation& activation) {
  if (text == "tanh") {
    activation = Activation::tanh;
    return true;
  }
  if (text == "identity") {
    activation = Activation::identity;
    return true;
  }
  return false;
}

std::string_view activation_name(Activation activation) {
  return activation == Activation::tanh ? "tanh" : "identity";
}

MlpController::MlpController(std::vector<DenseLayer> layers) : layers_(std::move(layers)) {
  if (layers_.empty()) throw InputError("controller has no layers");
  for (std::size_t index = 0; index < layers_.size(); ++index) {
    const DenseLayer& layer = layers_[index];
    const std::string where = "controller layer " + std::to_string(index);
    if (layer.inputs < 1 || layer.outputs < 1) {
      throw InputError(where + ": needs at least one input and one output");
    }
    if (layer.weights.size() != std::size_t(layer.inputs) * std::size_t(layer.outputs)) {
      throw InputError(where + ": " + std::to_string(layer.weights.size()) + " weights for a " +
                       std::to_string(layer.outputs) + " x " + std::to_string(layer.inputs) +
                       " layer");
    }
    if (layer.bias.size() != std::size_t(layer.outputs)) {
      throw InputError(where + ": " + std::to_string(layer.bias.size()) + " biases for " +
                       std::to_string(layer.outputs) + " outputs");
    }
    if (index > 0 && layers_[index - 1].outputs != layer.inputs) {
      throw InputError(where + " takes " + std::to_string(layer.inputs) +
                       " inputs but the layer before gives " +
                       std::to_string(layers_[index - 1].outputs));
    }
  }
  // Two ping-pong buffers as wide as the widest hidden layer.
  int widest = 0;
  for (std::size_t index = 0; index + 1 < layers_.size(); ++index) {
    widest = std::max(widest, layers_[index].outputs);
  }
  scratch_size_ = 2 * widest;
}

std::vector<int> MlpController::hidden_sizes() const {
  std::vector<int> sizes;
  for (std::size_t index = 0; index + 1 < layers_.size(); ++index) {
    sizes.push_back(layers_[index].outputs);
  }
  return sizes;
}

void evaluate_dense_layer(const DenseLayer& layer, std::span<const double> input,
                          std::span<double> output) {
  const double* weight = layer.weights.data();
  for (int row = 0; row < layer.outputs; ++row) {
    double sum = layer.bias[std::size_t(row)];
    for (int column = 0; column < layer.inputs; ++column) {
      sum += weight[column] * input[std::size_t(column)];
    }
    weight += layer.inputs;
    output[std::size_t(row)] = layer.activation == Activation::tanh ? std::tanh(sum) : sum;
  }
}

void MlpController::evaluate(std::span<const double> input, std::span<double> output,
                             std::span<double> scratch) const {
  assert(int(input.size()) == input_size());
  assert(int(output.size()) == output_size());
  assert(int(scratch.size()) >= scratch_size_);
  const int half = scratch_size_ / 2;
  std::span<const double> current = input;
  for (std::size_t index = 0; index < layers_.size(); ++index) {
    const DenseLayer& layer = layers_[index];
    const bool last = index + 1 == layers_.size();
    const std::span<double> next =
        last ? output
             : scratch.subspan(index % 2 == 0 ? 0 : std::size_t(half), std::size_t(layer.outputs));
    evaluate_dense_layer(layer, current, next);
    current = next;
  }
}

}  // namespace ep
