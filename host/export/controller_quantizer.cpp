#include "host/export/controller_quantizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include "host/common/input_error.h"
#include "shared/fixed/scale_conversion.h"
#include "shared/fixed/tanh_table.h"
#include "shared/weights/weights_file.h"

namespace ep {
namespace {

using fixed::TensorScale;

constexpr double kInt16Max = 32767.0;

// The scale that maps `full_scale` to 32767, rounded to the representable one.
TensorScale scale_for(double full_scale, const std::string& tensor) {
  const auto scale = fixed::tensor_scale_from_real(full_scale / kInt16Max);
  if (!scale) {
    throw InputError("cannot represent " + tensor + " (full scale " + std::to_string(full_scale) +
                     ") in the fixed-point format");
  }
  return *scale;
}

fixed::Requantizer requantizer_for(double multiplier, const std::string& tensor) {
  const auto requantizer = fixed::requantizer_from_real(multiplier);
  if (!requantizer) {
    throw InputError("the rescaling into " + tensor + " (factor " + std::to_string(multiplier) +
                     ") is outside the requantizer's range");
  }
  return *requantizer;
}

std::int32_t quantize_int32(double value, double scale, const std::string& tensor) {
  const double steps = std::round(value / scale);
  if (!(std::abs(steps) <= double(std::numeric_limits<std::int32_t>::max()))) {
    throw InputError(tensor + " value " + std::to_string(value) + " does not fit int32 at its scale");
  }
  return std::int32_t(steps);
}

double largest_magnitude(std::span<const double> values) {
  double largest = 0.0;
  for (const double value : values) largest = std::max(largest, std::abs(value));
  return largest;
}

// A calibrated full scale: headroom over what was seen, or `fallback` when nothing was seen.
double calibrated_full_scale(double seen, double fallback) {
  return seen > 0.0 ? kCalibrationHeadroom * seen : fallback;
}

// Largest |angle| of any joint's range [rad]: the observation format must cover it.
double widest_joint_range_rad(const RobotModel& robot) {
  double widest = 0.0;
  for (const JointBinding& joint : robot.joints()) {
    widest = std::max({widest, std::abs(joint.range_min_rad), std::abs(joint.range_max_rad)});
  }
  return widest;
}

// The request's shape against what the firmware runs.
void check_quantizable(const QuantizationRequest& request) {
  const Design& design = *request.design;
  if (design.controller.layers().size() > std::size_t(fixed::kMaxLayers)) {
    throw InputError("the firmware runs at most " + std::to_string(fixed::kMaxLayers) +
                     " layers; the design has " + std::to_string(design.controller.layers().size()));
  }
  if (design.controller.input_size() > fixed::kMaxInputs) {
    throw InputError("the firmware takes at most " + std::to_string(fixed::kMaxInputs) +
                     " inputs; the design takes " + std::to_string(design.controller.input_size()));
  }
}

// request -> the header fields, the observation and torque scales.
void quantize_header(const QuantizationRequest& request, fixed::ControllerWeights& weights) {
  const RunConfig& config = *request.config;
  weights.format_version = weights::kFormatVersion;
  weights.output = request.design->kind == ControllerKind::embodied
                       ? fixed::ControllerOutput::muscle_forces
                       : fixed::ControllerOutput::joint_torques;
  weights.muscles = config.episode.muscles;
  weights.layer_count = std::uint8_t(request.design->controller.layers().size());
  weights.input_count = std::uint8_t(request.design->controller.input_size());
  weights.control_period_us = std::uint32_t(std::lround(config.episode.control_period_s * 1e6));
  weights.model_sha256 = request.model_sha256;
  weights.config_sha256 = request.config_sha256;
  weights.input_scale =
      scale_for(std::max(kCalibrationHeadroom * request.ranges->observation,
                         widest_joint_range_rad(*request.robot)),
                "the observation");
  const JointArray& peak_nm = config.actuator.peak_torque_nm;
  weights.torque_scale = scale_for(
      kTorqueFullScaleOfPeak * *std::max_element(peak_nm.begin(), peak_nm.end()), "the joint torque");
}

// request's actuator map, the config's envelope and the model's joint ranges -> actuators.
void quantize_actuators(const QuantizationRequest& request, fixed::ControllerWeights& weights) {
  const ActuatorConfig& actuator = request.config->actuator;
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    const std::size_t index = std::size_t(joint);
    const int can_id = request.actuators.can_id[index];
    const int direction = request.actuators.direction[index];
    if (can_id < 1 || can_id > 127) {
      throw InputError("CAN id of " + std::string(robot::kActuatedJointNames[index]) +
                       " must be 1..127, got " + std::to_string(can_id));
    }
    for (std::size_t other = 0; other < index; ++other) {
      if (request.actuators.can_id[other] == can_id) {
        throw InputError("CAN id " + std::to_string(can_id) + " is given to both " +
                         std::string(robot::kActuatedJointNames[other]) + " and " +
                         std::string(robot::kActuatedJointNames[index]));
      }
    }
    if (direction != 1 && direction != -1) {
      throw InputError("motor direction must be 1 or -1, got " + std::to_string(direction));
    }
    const JointBinding& binding = request.robot->joints()[index];
    weights.actuators[index] = {
        std::uint8_t(can_id), std::int8_t(direction),
        fixed::quantize_int16(actuator.peak_torque_nm[index], weights.torque_scale),
        fixed::quantize_int16(binding.range_min_rad, weights.input_scale),
        fixed::quantize_int16(binding.range_max_rad, weights.input_scale),
        float(actuator.no_load_speed_rad_s[index])};
  }
}

// One dense layer at `input_scale` -> its int16 weights, int32 bias, requantizer and output
// scale; returns the real value of one step of its output. `output_scale`: the last layer's
// (the force or torque format), else chosen from the calibration.
double quantize_layer(const DenseLayer& source, std::size_t index, bool last,
                      double input_scale, const TensorRanges& ranges,
                      const TensorScale& last_output_scale, fixed::QuantizedLayer& layer) {
  const std::string name = "layer " + std::to_string(index + 1);
  if (source.outputs > fixed::kMaxLayerWidth) {
    throw InputError(name + " has " + std::to_string(source.outputs) +
                     " neurons; the firmware runs at most " + std::to_string(fixed::kMaxLayerWidth));
  }
  if (last && source.activation != Activation::identity) {
    throw InputError("the output layer must be linear (identity) for the firmware");
  }
  layer.inputs = std::uint16_t(source.inputs);
  layer.outputs = std::uint16_t(source.outputs);
  layer.activation = source.activation == Activation::tanh ? fixed::LayerActivation::tanh
                                                           : fixed::LayerActivation::identity;
  const double largest_weight = largest_magnitude(source.weights);
  layer.weight_scale = scale_for(largest_weight > 0.0 ? largest_weight : 1.0, name + " weights");
  const double accumulator_scale = fixed::scale_value(layer.weight_scale) * input_scale;
  for (std::size_t item = 0; item < source.weights.size(); ++item) {
    layer.weights[item] = fixed::quantize_int16(source.weights[item], layer.weight_scale);
  }
  for (std::size_t item = 0; item < source.bias.size(); ++item) {
    layer.bias[item] = quantize_int32(source.bias[item], accumulator_scale, name + " bias");
  }
  if (layer.activation == fixed::LayerActivation::tanh) {
    const double pre_activation_scale = std::ldexp(1.0, -fixed::kTanhInputFractionBits);
    layer.requantizer = requantizer_for(accumulator_scale / pre_activation_scale, name);
    // 2^-15 as significand 2^14 times 2^-29.
    layer.output_scale = {fixed::kScaleSignificandMin, -fixed::kTanhOutputFractionBits - 14};
    return std::ldexp(1.0, -fixed::kTanhOutputFractionBits);
  }
  layer.output_scale =
      last ? last_output_scale
           : scale_for(calibrated_full_scale(ranges.layer_output[index], 1.0), name + " output");
  const double output_scale = fixed::scale_value(layer.output_scale);
  layer.requantizer = requantizer_for(accumulator_scale / output_scale, name);
  return output_scale;
}

// The scaled body (R', K', b') -> its int16 tensors and the requantizers between them. Worst
// cases over the joint ranges stand in for tensors the calibration walks never excited.
void quantize_body(const body::BodyDesign<double>& body, const TensorRanges& ranges,
                   double widest_joint_range, const TensorScale& force_scale,
                   fixed::ControllerWeights& weights) {
  fixed::QuantizedBody& quantized = weights.body;
  quantized.force_scale = force_scale;
  quantized.moment_arm_scale = scale_for(largest_magnitude(body.moment_arm_m), "the moment arms");
  quantized.stiffness_scale = scale_for(largest_magnitude(body.stiffness), "the stiffnesses");
  const body::LegBody<double> leg_body = body::make_leg_body(body);
  double worst_extension_m = 0.0;
  double worst_stretch = 0.0;
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    double extension_m = std::abs(body.bias_m[std::size_t(muscle)]);
    for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
      extension_m += std::abs(leg_body.moment_arm_m[std::size_t(muscle)][std::size_t(joint)]) *
                     widest_joint_range;
    }
    worst_extension_m = std::max(worst_extension_m, extension_m);
    worst_stretch =
        std::max(worst_stretch, std::abs(body.stiffness[std::size_t(muscle)]) * extension_m);
  }
  quantized.extension_scale = scale_for(
      calibrated_full_scale(ranges.extension_m, worst_extension_m), "the muscle extension");
  quantized.stretch_scale =
      scale_for(calibrated_full_scale(ranges.stretch, worst_stretch), "the muscle stretch");
  for (std::size_t item = 0; item < body.moment_arm_m.size(); ++item) {
    quantized.moment_arm[item] =
        fixed::quantize_int16(body.moment_arm_m[item], quantized.moment_arm_scale);
  }
  for (std::size_t item = 0; item < body.stiffness.size(); ++item) {
    quantized.stiffness[item] = fixed::quantize_int16(body.stiffness[item], quantized.stiffness_scale);
  }
  const double input_scale = fixed::scale_value(weights.input_scale);
  const double moment_arm_scale = fixed::scale_value(quantized.moment_arm_scale);
  const double stiffness_scale = fixed::scale_value(quantized.stiffness_scale);
  const double extension_scale = fixed::scale_value(quantized.extension_scale);
  const double stretch_scale = fixed::scale_value(quantized.stretch_scale);
  const double force = fixed::scale_value(force_scale);
  for (std::size_t item = 0; item < body.bias_m.size(); ++item) {
    quantized.bias[item] =
        quantize_int32(body.bias_m[item], moment_arm_scale * input_scale, "body bias b'");
  }
  quantized.extension =
      requantizer_for(moment_arm_scale * input_scale / extension_scale, "the muscle extension");
  quantized.stretch =
      requantizer_for(stiffness_scale * extension_scale / stretch_scale, "the muscle stretch");
  quantized.tension = requantizer_for(stretch_scale * stretch_scale / force, "the muscle tension");
  quantized.torque = requantizer_for(moment_arm_scale * force / fixed::scale_value(weights.torque_scale),
                                     "the joint torque");
}

}  // namespace

fixed::ControllerWeights quantize_controller(const QuantizationRequest& request) {
  check_quantizable(request);
  const Design& design = *request.design;
  const TensorRanges& ranges = *request.ranges;
  const bool embodied = design.kind == ControllerKind::embodied;
  fixed::ControllerWeights weights;
  quantize_header(request, weights);
  quantize_actuators(request, weights);
  // The force scale (f_a', p, f_a' - p) is the last layer's output scale for muscle forces.
  const TensorScale force_scale =
      embodied ? scale_for(calibrated_full_scale(std::max(ranges.muscle_force_n, ranges.tension_n),
                                                 1.0),
                           "the muscle force")
               : TensorScale{};
  const std::vector<DenseLayer>& layers = design.controller.layers();
  double previous_scale = fixed::scale_value(weights.input_scale);
  for (std::size_t index = 0; index < layers.size(); ++index) {
    previous_scale = quantize_layer(layers[index], index, index + 1 == layers.size(),
                                    previous_scale, ranges,
                                    embodied ? force_scale : weights.torque_scale,
                                    weights.layers[index]);
  }
  if (embodied) {
    quantize_body(*design.body, ranges, widest_joint_range_rad(*request.robot), force_scale,
                  weights);
  }
  return weights;
}

}  // namespace ep
