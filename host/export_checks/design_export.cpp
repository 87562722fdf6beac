#include "host/export_checks/design_export.h"

#include <cstdio>

#include "host/common/atomic_file.h"
#include "host/common/file_hash.h"
#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/settings.h"
#include "host/export/measured_muscles.h"
#include "host/export/muscle_spec_files.h"
#include "host/export/scaled_design.h"
#include "host/weights/signing.h"
#include "host/export/weights_c_header.h"
#include "host/report/leg_drawing.h"
#include "host/sim/leg_geometry.h"
#include "shared/util/sha256.h"

namespace ep {
namespace {

std::string percent(double fraction) { return fixed_text(100.0 * fraction, 2) + "%"; }

std::string layer_shape_text(const fixed::ControllerWeights& weights) {
  std::string text = std::to_string(weights.input_count);
  for (int index = 0; index < weights.layer_count; ++index) {
    text += "-" + std::to_string(weights.layers[std::size_t(index)].outputs);
  }
  return text;
}

}  // namespace

namespace {

// The design as the robot will run it: the pulley scale a, and the config with the muscles
// the robot has. Refuses what the firmware cannot run.
struct RobotSide {
  double scale = 1.0;
  RunConfig config;
};

RobotSide robot_side(const DesignFile& file, const ExportOptions& options) {
  const Design& design = file.design;
  if (file.config.observation.phase_clock_hz > 0.0) {
    throw InputError("the weights file carries no phase clock frequency: a design with "
                     "observation.phase_clock_hz > 0 cannot be exported for the firmware");
  }
  RobotSide side{1.0, file.config};
  if (design.kind == ControllerKind::embodied) {
    side.config.episode.muscles = options.muscles;
    side.scale = pulley_scale_for_radius(*design.body, options.limits.max_pulley_radius_m);
  }
  return side;
}

// The fixed-point weights of the scaled design, calibrated on `calibration`'s walks and tied
// to the model and settings it was trained on.
fixed::ControllerWeights quantize_design(const DesignFile& file, const RobotModel& robot,
                                         const ExportOptions& options, const DesignExport& result,
                                         const ObservationSet& calibration) {
  const TensorRanges ranges =
      measure_tensor_ranges(result.robot_design, result.config.episode.muscles, calibration);
  QuantizationRequest request{&result.robot_design, &ranges, &result.config, &robot,
                              options.actuators, {}, {}};
  request.model_sha256 = sha256_file_digest(file.model_path);
  util::Sha256 config_hash;
  config_hash.update(run_config_to_json(file.config).dump());
  request.config_sha256 = config_hash.finish();
  return quantize_controller(request);
}

// Open loop on walks the calibration did not see, closed loop in the plant; refuses weights
// that miss either target.
void check_parity(const DesignFile& file, const RobotModel& robot, const ExportOptions& options,
                  DesignExport& result) {
  const Design& design = file.design;
  const ObservationSet held_out =
      simulated_observations(robot, result.config, design, options.parity_seeds);
  result.torque_parity = torque_parity(design, result.config.episode.muscles, result.weights,
                                       result.config.actuator, held_out);
  result.closed_loop = closed_loop_parity(robot, result.config, design, result.robot_design,
                                          result.weights, options.closed_loop_seeds);
  if (result.torque_parity.worst_error_of_range > kTorqueParityTarget) {
    throw InputError("the fixed-point torques differ from the float ones by up to " +
                     percent(result.torque_parity.worst_error_of_range) +
                     " of an actuator's range (target " + percent(kTorqueParityTarget) + ")");
  }
  if (!(result.closed_loop.worst_ratio >= kDistanceParityTarget)) {
    throw InputError("driven by the fixed-point controller the design walks " +
                     percent(result.closed_loop.worst_ratio) +
                     " of the float distance on its worst seed (target at least " +
                     percent(kDistanceParityTarget) + ")");
  }
}

// The weights file's bytes, signed when a key was given, and read back with the firmware's
// checks.
void encode_weights_file(const ExportOptions& options, DesignExport& result) {
  result.is_signed = options.secret_key.has_value();
  result.weights_file.resize(weights::encoded_size(result.weights, result.is_signed));
  if (weights::write_weights(result.weights, result.is_signed, result.weights_file) !=
      result.weights_file.size()) {
    throw std::logic_error("weights file encoding did not fill its buffer");
  }
  if (result.is_signed) sign_weights_file(result.weights_file, *options.secret_key);
  fixed::ControllerWeights read_back;
  const weights::ReadResult check = weights::read_weights(result.weights_file, nullptr, read_back);
  if (!check.ok()) {
    throw std::logic_error(std::string("exported weights do not read back: ") +
                           weights::read_error_message(check.error));
  }
}

}  // namespace

DesignExport export_design(const DesignFile& file, const RobotModel& robot,
                           const ExportOptions& options) {
  const Design& design = file.design;
  const bool embodied = design.kind == ControllerKind::embodied;
  const RobotSide side = robot_side(file, options);
  DesignExport result{.scale = side.scale,
                      .robot_design = embodied ? scaled_design(design, side.scale) : design,
                      .config = side.config,
                      .weights = {},
                      .weights_file = {},
                      .is_signed = false,
                      .torque_parity = {},
                      .closed_loop = {},
                      .spec = std::nullopt};
  const ObservationSet calibration = simulated_observations(
      robot, result.config, result.robot_design, options.calibration_seeds);
  result.weights = quantize_design(file, robot, options, result, calibration);
  check_parity(file, robot, options, result);
  if (embodied) {
    result.spec = manufacturing_spec(*result.robot_design.body, result.scale, robot,
                                     options.limits, &calibration);
    if (!result.spec->problems.empty()) {
      std::string reasons;
      for (const std::string& problem : result.spec->problems) reasons += "\n  " + problem;
      throw InputError("the body cannot be built within the stated limits:" + reasons);
    }
  }
  encode_weights_file(options, result);
  return result;
}

ExportFiles write_design_export(const DesignExport& result, const DesignFile& file,
                                const RobotModel& robot, const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) {
    throw InputError("cannot create output folder '" + folder.string() + "': " + error.message());
  }
  ExportFiles files;
  auto write = [&](const std::string& name, std::string_view content) {
    const std::filesystem::path path = folder / name;
    write_file_atomically(path, content);
    files.paths.push_back(path);
  };
  const std::string bytes(result.weights_file.begin(), result.weights_file.end());
  write("controller.epw", bytes);
  const std::string summary =
      "design: " + file.path.string() + (file.name.empty() ? "" : " (" + file.name + ")") +
      "\nmode " + std::string(result.weights.mode_name()) + ", layers " +
      layer_shape_text(result.weights) + ", control period " +
      std::to_string(result.weights.control_period_us) + " us, " +
      std::to_string(result.weights_file.size()) + " bytes" +
      (result.is_signed ? ", signed (Ed25519)" : ", unsigned");
  write("controller.h", weights_c_header(result.weights_file, summary));
  if (result.spec) {
    const SpecSource source{file.path.string(), file.name, "muscles.svg"};
    write("muscles.json", muscle_spec_json(*result.spec, source).dump(2) + "\n");
    write("muscles.csv", muscle_spec_csv(*result.spec));
    write("muscles.md", muscle_spec_markdown(*result.spec, source));
    write("measured_template.csv", measured_template_csv(*result.spec));
    const std::string title =
        "Scaled body (a = " + fixed_text(result.scale, 4) + ")" +
        (file.name.empty() ? "" : ": " + file.name);
    write("muscles.svg",
          report::leg_drawing_svg(leg_geometry(robot, 0), *result.robot_design.body, title));
  }
  return files;
}

}  // namespace ep
