// A small fully connected controller: obs -> hidden layers (tanh) -> output (identity), in
// double precision, for training and host evaluation. The fixed-point twin for the firmware
// lives in shared/ (a later issue) and is checked against this one.
#pragma once

#include <span>
#include <string_view>
#include <vector>

namespace ep {

enum class Activation { tanh, identity };

// Parses "tanh" / "identity"; returns false for anything else.
bool parse_activation(std::string_view text, Activation& activation);
std::string_view activation_name(Activation activation);

struct DenseLayer {
  int inputs = 0;
  int outputs = 0;
  Activation activation = Activation::tanh;
  std::vector<double> weights;  // (outputs x inputs), row-major
  std::vector<double> bias;     // (outputs)
};

// One layer: output = activation(W input + bias). Sizes: layer.inputs, layer.outputs.
void evaluate_dense_layer(const DenseLayer& layer, std::span<const double> input,
                          std::span<double> output);

class MlpController {
 public:
  // Throws InputError if the layers do not chain (layer i's outputs != layer i+1's inputs) or a
  // layer's weight/bias sizes disagree with its shape.
  explicit MlpController(std::vector<DenseLayer> layers);

  int input_size() const { return layers_.front().inputs; }
  int output_size() const { return layers_.back().outputs; }
  // Doubles of scratch memory evaluate() needs.
  int scratch_size() const { return scratch_size_; }
  const std::vector<DenseLayer>& layers() const { return layers_; }
  // Hidden layer widths, e.g. {1} for the single-neuron controller.
  std::vector<int> hidden_sizes() const;

  // output = f(input). Sizes: input_size(), output_size(), scratch_size(). No allocation; const
  // and so safe to share between threads that bring their own scratch.
  void evaluate(std::span<const double> input, std::span<double> output,
                std::span<double> scratch) const;

 private:
  std::vector<DenseLayer> layers_;
  int scratch_size_ = 0;
};

}  // namespace ep
