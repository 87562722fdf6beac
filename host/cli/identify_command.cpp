// `ep identify STAND.log --design DESIGN --plan PLAN --out DIR`: the built robot fitted from
// its stand recordings (host/identify/identification.h), written as a variations file of that
// robot for ep retune (DIR/robot.toml), every quantity with its prior, estimate and uncertainty
// (DIR/identify.json, DIR/identify.md), and the check segment's joint angles as logged and as
// predicted (DIR/check_angles.svg).
#include <chrono>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "host/cli/commands.h"
#include "host/cli/config_options.h"
#include "host/cli/default_model.h"
#include "host/common/atomic_file.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/command_line.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/identify/identification.h"
#include "host/identify/plan_file.h"
#include "host/identify/stand_log.h"
#include "host/report/identification_figures.h"
#include "host/sim/design_model.h"
#include "host/weights/actuators_file_io.h"
#include "host/weights/weights_file_reader.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("design", "DESIGN.json",
                "The design the robot was built from (its springs and settings)."),
    text_option("plan", "PLAN.json",
                "The calibration plan the robot played (ep calibration-plan)."),
    text_option("out", "DIR",
                "Output folder: robot.toml, identify.json, identify.md, check_angles.svg."),
    text_option("loaded", "LOADED.log",
                "A second recording of the same plan with a known mass hung at each foot: the "
                "absolute reference of every joint's torque (see --load-kg)."),
    real_option("load-kg", "KG", "kg", "The mass hung at each foot for --loaded.", 0.0, 20.0, true),
    with_unit(text_option("leg-mass-kg", "L,R",
                          "Each leg's weighed mass, thigh + shank + foot (a reference too)."),
              "kg"),
    text_option("variations", "FILE.toml",
                "The prior: how the robot may differ from the model (default: the shipped "
                "models/variations/default.toml)."),
    text_option("weights", "FILE.epw",
                "The weights the firmware ran with: the motors' CAN ids and directions (default: "
                "ep export's, ids 1..6, directions +1)."),
    text_option("actuators", "FILE.json",
                "The firmware's actuators file: the drivers' ranges, reply id and zero offsets "
                "(default: the AK80-6-class defaults)."),
    kThreadsOption,
};

constexpr CommandSpec kCommand{
    "identify",
    "Usage: ep identify STAND.log --design DESIGN.json --plan PLAN.json --out DIR\n"
    "                   [--loaded LOADED.log --load-kg KG] [--leg-mass-kg L,R]\n"
    "                   [--variations FILE.toml] [--weights FILE.epw] [--actuators FILE.json]\n"
    "                   [--threads N]\n\n"
    "Fits the stand model to what the robot's drivers reported while it played the calibration\n"
    "plan (a candump -L recording: `candump -L can0 > STAND.log` during `ep-firmware\n"
    "--calibrate PLAN.json`): per joint its damping, dry friction and armature, per motor its\n"
    "torque per command, per link its mass, per spring its rate and natural length, the\n"
    "latency. Reads only the recordings, the design, the plan and the prior. Writes DIR/\n"
    "robot.toml, the identified robot as a variations file (narrow ranges where identified,\n"
    "the prior where not) for ep retune --variations, DIR/identify.json and identify.md (every\n"
    "quantity: prior, estimate, uncertainty, identified or why not) and check_angles.svg (the\n"
    "plan's check segment, which the fit does not use: logged against predicted). A recording\n"
    "that is not candump format, holds no replies from the motors, is truncated, was made with\n"
    "another plan or has the firmware going SAFE during the plan is refused (exit 2) before\n"
    "anything is written. Without --loaded (or --leg-mass-kg) the absolute scale of each\n"
    "joint comes from the prior alone; identify.json says so.\n",
    kOptions,
    {},
    1,
    "one stand recording"};

identify::BusMap bus_map(const ParsedCommandLine& parsed) {
  identify::BusMap map;
  if (const std::string* weights = parsed.value("weights")) {
    const fixed::ControllerWeights read = read_weights_file(*weights).weights;
    for (std::size_t joint = 0; joint < map.can_id.size(); ++joint) {
      map.can_id[joint] = read.actuators[joint].can_id;
      map.direction[joint] = read.actuators[joint].direction;
    }
  }
  if (const std::string* actuators = parsed.value("actuators")) {
    map.actuators = read_actuators_file(*actuators);
  }
  return map;
}

nlohmann::json quantity_json(const identify::QuantityEstimate& quantity) {
  nlohmann::json json = {{"name", quantity.name}, {"identified", quantity.identified}};
  if (!quantity.unit.empty()) {
    json["unit"] = quantity.unit;
    json["prior"] = {quantity.prior.min, quantity.prior.max};
    json["estimate"] = quantity.estimate;
    json["uncertainty"] = quantity.uncertainty;
  }
  if (!quantity.why.empty()) json["why_not"] = quantity.why;
  return json;
}

std::string command_text(std::span<const std::string> arguments) {
  std::string text = "ep identify";
  for (const std::string& argument : arguments) text += " " + argument;
  return text;
}

}  // namespace

int run_identify(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::filesystem::path out = parsed.required("out", "DIR");
  require_output_folder("--out", out);
  const DesignFile file = load_design_file(parsed.required("design", "DESIGN.json"));
  if (!file.design.body || file.config.episode.muscles != MuscleRealization::physical) {
    throw InputError(
        "ep identify identifies a robot with built springs: an embodied design "
        "with physical muscles");
  }
  const std::filesystem::path plan_path = parsed.required("plan", "PLAN.json");
  const calibration::CalibrationPlan plan = identify::read_plan_file(plan_path);
  const std::filesystem::path variations_path =
      parsed.value("variations") ? std::filesystem::path(*parsed.value("variations"))
                                 : default_variations_path();
  const RobotVariations prior = read_variations_file(variations_path);
  identify::IdentifyOptions options;
  options.threads = int(parsed.integer("threads"));
  if (const std::string* masses = parsed.value("leg-mass-kg")) {
    const std::size_t comma = masses->find(',');
    if (comma == std::string::npos) throw InputError("--leg-mass-kg takes L,R: two masses [kg]");
    const double left = parse_real("leg-mass-kg", masses->substr(0, comma));
    const double right = parse_real("leg-mass-kg", masses->substr(comma + 1));
    if (!(left > 0 && right > 0)) throw InputError("--leg-mass-kg: masses must be positive");
    options.leg_mass_kg = std::array<double, 2>{left, right};
  }
  const identify::BusMap map = bus_map(parsed);
  const std::filesystem::path stand_path = parsed.positional[0];
  std::vector<identify::StandRecording> recordings;
  recordings.push_back({identify::read_stand_log(stand_path, map, plan), 0.0});
  if (const std::string* loaded = parsed.value("loaded")) {
    if (!parsed.given("load-kg")) {
      throw InputError("--loaded needs --load-kg KG: the mass hung at each foot");
    }
    const double load_kg = parsed.real("load-kg");
    recordings.push_back({identify::read_stand_log(*loaded, map, plan), load_kg});
  } else if (parsed.value("load-kg")) {
    throw InputError("--load-kg goes with --loaded LOADED.log");
  }
  const RobotModel stand = load_design_model(file, file.config, Mount::stand);

  const auto start = std::chrono::steady_clock::now();
  auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // A line an iteration on stderr (each takes seconds).
  options.progress = [&](const std::string& stage, int iteration, double cost) {
    std::fprintf(stderr, "ep identify: %s, iteration %d, cost %s, %s s\n", stage.c_str(), iteration,
                 fixed_text(cost, 1).c_str(), fixed_text(elapsed_s(), 0).c_str());
  };
  const identify::Identification result =
      identify::identify_robot(recordings, plan, file.design, stand, file.config, prior, options);

  const std::string command = command_text(arguments);
  nlohmann::json quantities = nlohmann::json::array();
  for (const identify::QuantityEstimate& quantity : result.quantities) {
    quantities.push_back(quantity_json(quantity));
  }
  nlohmann::json lumped = nlohmann::json::array();
  for (const identify::QuantityEstimate& quantity : result.lumped_stiffness) {
    lumped.push_back(quantity_json(quantity));
  }
  nlohmann::json recorded = nlohmann::json::array();
  recorded.push_back({{"path", stand_path.string()}, {"foot_load_kg", 0.0}});
  if (recordings.size() > 1) {
    recorded.push_back(
        {{"path", *parsed.value("loaded")}, {"foot_load_kg", recordings[1].foot_load_kg}});
  }
  const nlohmann::json report = {
      {"command", command},
      {"design", file.path.string()},
      {"plan_file", plan_path.string()},
      {"variations", variations_path.string()},
      {"recordings", recorded},
      {"scale_reference", result.scale_reference},
      {"converged", result.converged},
      {"iterations", result.iterations},
      {"fit_rms_rad", result.fit_rms_rad},
      {"latency_periods", result.latency_periods},
      {"latency_costs", result.latency_costs},
      {"check",
       {{"nominal_rms_rad", result.check.nominal_rms_rad},
        {"identified_rms_rad", result.check.identified_rms_rad},
        {"nominal_rms_per_joint_rad", result.check.nominal_rms_per_joint_rad},
        {"identified_rms_per_joint_rad", result.check.identified_rms_per_joint_rad}}},
      {"quantities", quantities},
      {"lumped_stiffness", lumped},
      {"wall_s", elapsed_s()}};
  make_output_folder("--out", out);
  write_file_atomically(out / "robot.toml", "# The robot identified by " + command + "\n" +
                                                variations_toml(result.variations));
  write_file_atomically(out / "identify.json", report.dump(2) + "\n");
  write_file_atomically(out / "identify.md", report::identification_markdown(result, command));
  write_file_atomically(out / "check_angles.svg", report::check_angles_svg(result.check));

  int identified = 0, fitted = 0;
  for (const identify::QuantityEstimate& quantity : result.quantities) {
    fitted += !quantity.unit.empty();
    identified += quantity.identified && !quantity.unit.empty();
  }
  std::printf("%s in %d iterations; latency %d periods; %d of %d quantities identified\n",
              result.converged ? "converged" : "NOT CONVERGED: the estimates are not identified",
              result.iterations, result.latency_periods, identified, fitted);
  std::printf(
      "check segment (not fitted): joint angles predicted to %s rad RMS by the model, "
      "%s rad by the identified robot\n",
      fixed_text(result.check.nominal_rms_rad, 4).c_str(),
      fixed_text(result.check.identified_rms_rad, 4).c_str());
  std::printf("absolute scale: %s\n", result.scale_reference.c_str());
  std::printf("wrote %s, identify.json, identify.md, check_angles.svg (%s s)\n",
              (out / "robot.toml").string().c_str(), fixed_text(elapsed_s(), 0).c_str());
  return 0;
}

}  // namespace ep::cli
