#include "host/export/scaled_design.h"

#include <algorithm>
#include <string>

#include "host/common/input_error.h"
#include "shared/body/equivalence_transform.h"

namespace ep {

Design scaled_design(const Design& design, double scale) {
  if (design.kind != ControllerKind::embodied || !design.body) {
    throw InputError("only an embodied design has a body to scale");
  }
  if (!(scale > 0.0)) throw InputError("the pulley scale a must be positive");
  std::vector<DenseLayer> layers = design.controller.layers();
  DenseLayer& output = layers.back();  // f_a (20): f_a' = f_a / a
  if (output.activation != Activation::identity) {
    throw InputError("the active-force output layer must be linear (identity) to be scaled");
  }
  for (double& weight : output.weights) weight /= scale;
  for (double& bias : output.bias) bias /= scale;
  return Design{design.kind, MlpController(std::move(layers)),
                body::scale_body_design(*design.body, scale)};
}

}  // namespace ep
