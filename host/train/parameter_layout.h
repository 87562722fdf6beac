// The one layout of the CMA-ES search vector x for a controller shape (docs/design.md 6.4):
// named blocks, each a physical tensor times a scale, so that logs, checkpoints and design files
// say which number is which.
//
//   embodied, hidden [n]:   layer0.weights (n x obs), layer0.bias (n),
//                           layer1.weights (20 x n) [N], layer1.bias (20) [N],
//                           body.moment_arm_m (14) r_0..r_13, body.stiffness (10) k,
//                           body.bias_m (10) b
//   conventional, [n1, n2]: layer0..layer2 weights and biases, the last giving 6 torques [N m]
//
// Mapping (settings search.*): value = scale * x, except in hard-constraint mode, where moment
// arms and stiffnesses are scale * exp(x) and so always positive. Output-layer weight scales are
// divided by sqrt(fan-in) so that every network size starts with the same output spread. The
// first layer's weights on joint velocities [rad/s] have their scale times
// search.velocity_weight_factor (1: the same as the angles' [rad]).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "host/config/run_config.h"
#include "host/design/design.h"

namespace ep::train {

struct ParameterBlock {
  std::string name;
  int offset;  // first index in x
  int size;
  double scale;
  bool exponential;  // value = scale * exp(x) rather than scale * x
  double initial_x;  // the block's entries in the initial mean
  // A weight matrix's per-input-column factor on `scale` (entry i is in column i % columns);
  // empty: 1 for every entry. The first layer's velocity columns get
  // search.velocity_weight_factor.
  std::vector<double> column_factor = {};

  // The scale of entry `index`.
  double scale_of(int index) const {
    return column_factor.empty() ? scale
                                 : scale * column_factor[std::size_t(index) % column_factor.size()];
  }
};

class ParameterLayout {
 public:
  // Throws InputError if the controller shape is impossible (no hidden layer, zero width).
  // With `fixed_body` (embodied controllers), x holds the controller alone and every decoded
  // design has this body: re-tuning the controller of a body already built.
  explicit ParameterLayout(const RunConfig& config,
                           std::optional<body::BodyDesign<double>> fixed_body = std::nullopt);

  int size() const { return size_; }
  const std::vector<ParameterBlock>& blocks() const { return blocks_; }
  ControllerKind kind() const { return kind_; }

  // The initial CMA-ES mean: every block at its initial_x.
  Eigen::VectorXd initial_mean() const;
  // The design a search vector stands for.
  Design decode(std::span<const double> x) const;
  // The search vector of `design`, decode's inverse (up to rounding); a fixed body is not in
  // it. Throws InputError when the design has another shape, or a moment arm or stiffness
  // that is not positive in hard-constraint mode (exp() cannot give it).
  Eigen::VectorXd encode(const Design& design) const;

 private:
  ControllerKind kind_;
  std::vector<int> layer_widths_;  // observation, hidden..., output
  std::vector<ParameterBlock> blocks_;
  std::optional<body::BodyDesign<double>> fixed_body_;
  int size_ = 0;
};

}  // namespace ep::train
