// `ep inspect FILE.epw [--key KEY]`: what a weights file holds and whether it verifies.
#include <cstdio>
#include <optional>
#include <vector>

#include "host/cli/commands.h"
#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/command_line.h"
#include "host/export_checks/design_export.h"
#include "host/weights/signing.h"
#include "host/weights/weights_file_reader.h"
#include "shared/fixed/scale_conversion.h"
#include "shared/util/sha256.h"
#include "shared/weights/weights_file.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("key", "KEY",
                "Require a signature by this key (signing.pub, or the secret key file), as the "
                "firmware does when it has one."),
};

constexpr CommandSpec kCommand{
    "inspect",
    "Usage: ep inspect FILE.epw [--key KEY]\n\n"
    "Checks a weights file as the firmware does (size, magic, version, CRC, every field and\n"
    "shape, and with --key the Ed25519 signature) and prints what it holds. Exit 0 when it\n"
    "verifies, 2 when it does not (the message names the problem and the byte).\n",
    kOptions,
    {},
    1,
    "one weights file"};

std::string scale_text(const fixed::TensorScale& scale) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", fixed::scale_value(scale));
  return text;
}

std::string hex(const std::array<std::uint8_t, 32>& digest) {
  const auto text = util::to_hex(digest);
  return std::string(text.begin(), text.end());
}

void print_weights(const fixed::ControllerWeights& weights) {
  std::printf("mode %s, control period %u us (%s Hz), %d inputs\n", weights.mode_name(),
              weights.control_period_us, fixed_text(1e6 / weights.control_period_us, 1).c_str(),
              weights.input_count);
  std::printf("trained on model sha256 %s\n           config sha256 %s\n",
              hex(weights.model_sha256).c_str(), hex(weights.config_sha256).c_str());
  std::printf("formats (real value of one int16 step): observation %s, torque %s N m\n",
              scale_text(weights.input_scale).c_str(), scale_text(weights.torque_scale).c_str());
  for (int index = 0; index < weights.layer_count; ++index) {
    const fixed::QuantizedLayer& layer = weights.layers[std::size_t(index)];
    std::printf("layer %d: %d -> %d %s, weights %s, output %s, requantize x%d >> %d\n", index + 1,
                layer.inputs, layer.outputs,
                layer.activation == fixed::LayerActivation::tanh ? "tanh" : "identity",
                scale_text(layer.weight_scale).c_str(), scale_text(layer.output_scale).c_str(),
                layer.requantizer.multiplier, layer.requantizer.shift);
  }
  if (weights.has_body()) {
    const fixed::QuantizedBody& body = weights.body;
    std::printf(
        "body: moment arm %s m, stiffness %s sqrt(N)/m, extension %s m, stretch %s, "
        "force %s N\n  r' [mm]:",
        scale_text(body.moment_arm_scale).c_str(), scale_text(body.stiffness_scale).c_str(),
        scale_text(body.extension_scale).c_str(), scale_text(body.stretch_scale).c_str(),
        scale_text(body.force_scale).c_str());
    for (const std::int16_t value : body.moment_arm) {
      std::printf(" %s",
                  fixed_text(fixed::dequantize(value, body.moment_arm_scale) * 1e3, 2).c_str());
    }
    std::printf("\n  k' [sqrt(N)/m]:");
    for (const std::int16_t value : body.stiffness) {
      std::printf(" %s", fixed_text(fixed::dequantize(value, body.stiffness_scale), 1).c_str());
    }
    std::printf("\n");
  }
  std::printf(
      "actuators:  joint     CAN id  direction  peak torque [N m]  no-load speed [rad/s]"
      "  range [rad]\n");
  for (std::size_t joint = 0; joint < weights.actuators.size(); ++joint) {
    const fixed::JointActuator& actuator = weights.actuators[joint];
    std::printf(
        "            %-8s  %6d  %9d  %17s  %21s  %s .. %s\n",
        std::string(robot::kActuatedJointNames[joint]).c_str(), actuator.can_id, actuator.direction,
        fixed_text(fixed::dequantize(actuator.torque_limit, weights.torque_scale), 2).c_str(),
        fixed_text(double(actuator.no_load_speed_rad_s), 2).c_str(),
        fixed_text(fixed::dequantize(actuator.position_min, weights.input_scale), 3).c_str(),
        fixed_text(fixed::dequantize(actuator.position_max, weights.input_scale), 3).c_str());
  }
}

}  // namespace

int run_inspect(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::string& path = parsed.positional[0];
  std::optional<PublicKey> key;
  if (const std::string* key_path = parsed.value("key")) key = read_public_key(*key_path);
  const WeightsFileContents loaded = read_weights_file(path, key);
  const fixed::ControllerWeights& weights = loaded.weights;
  std::printf(
      "%s: valid weights file, format version %u, %zu bytes, CRC-32 ok, %s\n", path.c_str(),
      unsigned(weights.format_version), loaded.size_bytes,
      loaded.result.signature_verified
          ? ("signature verified with key " + key_fingerprint(*key).substr(0, 16)).c_str()
          : (loaded.result.signature_present ? "signed (not checked: no --key)" : "unsigned"));
  print_weights(weights);
  return 0;
}

}  // namespace ep::cli
