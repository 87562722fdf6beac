// `ep calibration-plan DESIGN --out plan.json`: the excitation a built robot plays on its stand
// (`ep-firmware --calibrate plan.json`) so that `ep identify` can fit the model to what its
// drivers report (host/identify/plan_design.h). Checked by simulation on the model and on robots
// drawn from the variations file before it is written.
#include <chrono>
#include <cstdio>
#include <string>

#include "host/cli/commands.h"
#include "host/cli/default_model.h"
#include "host/common/atomic_file.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/command_line.h"
#include "host/config/settings.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/identify/plan_design.h"
#include "host/identify/plan_file.h"
#include "host/sim/design_model.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("out", "PLAN.json", "The plan file to write."),
    text_option("variations", "FILE.toml",
                "The robots the plan must be safe on (default: the shipped "
                "models/variations/default.toml)."),
    real_option("margin", "RAD", "rad",
                "Least distance every joint keeps to its range's ends on every checked robot.", 0.0,
                0.5, false, identify::PlanDesignOptions{}.margin_rad),
    integer_option("robots", "N",
                   "Robots drawn from the variations to check the plan on, besides the model's.", 0,
                   1000, identify::PlanDesignOptions{}.check_robots),
};

constexpr CommandSpec kCommand{
    "calibration-plan",
    "Usage: ep calibration-plan DESIGN.json --out PLAN.json [--variations FILE.toml]\n"
    "                           [--margin RAD] [--robots N]\n\n"
    "Writes the excitation for the robot on its calibration stand (torso clamped, feet off the\n"
    "ground): every joint follows a reference about the centre of its range through a low-gain\n"
    "PD law the firmware computes, one joint of each leg at a time (chirps), then all together\n"
    "(multisines), then a held-out check segment on other frequencies. The amplitudes are the\n"
    "largest for which the plan, simulated on the model and on robots drawn from the\n"
    "variations, keeps every joint --margin inside its range with every torque within the\n"
    "motors' rated torque and envelope. Prints each segment, the plan's duration and the\n"
    "check. Play it with ep-firmware --calibrate PLAN.json, record the bus with candump -L, and\n"
    "fit the model with ep identify.\n",
    kOptions,
    {},
    1,
    "one design file"};

void print_plan(const identify::DesignedPlan& designed) {
  const calibration::CalibrationPlan& plan = designed.plan;
  std::printf("segment    use    duration [s]\n");
  for (int index = 0; index < plan.segment_count; ++index) {
    const calibration::Segment& segment = plan.segments[std::size_t(index)];
    std::printf(
        "%-10s %-6s %s\n", segment.name.data(),
        segment.use == calibration::SegmentUse::check ? "check" : "fit",
        fixed_text(double(segment.ticks) * 1e-6 * double(plan.control_period_us), 1).c_str());
  }
  std::printf(
      "duration %s s at %u us a tick (%llu ticks), excitation at %s of the joints' "
      "reach\n",
      fixed_text(plan.duration_s(), 1).c_str(), plan.control_period_us,
      static_cast<unsigned long long>(plan.total_ticks()),
      fixed_text(designed.amplitude_scale, 2).c_str());
  const identify::PlanCheck& check = designed.check;
  std::printf(
      "checked on %zu robots: least margin %s rad to a joint's range end, largest "
      "torque %s of the envelope\n",
      check.robots.size(), fixed_text(check.least_margin_rad, 3).c_str(),
      fixed_text(check.largest_torque_fraction, 2).c_str());
}

}  // namespace

int run_calibration_plan(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::filesystem::path out = parsed.required("out", "PLAN.json");
  require_output_file("--out", out);
  const DesignFile file = load_design_file(parsed.positional[0]);
  if (!file.design.body || file.config.episode.muscles != MuscleRealization::physical) {
    throw InputError(
        "ep calibration-plan plans for a design with built springs: an embodied "
        "design with physical muscles");
  }
  const std::filesystem::path variations_path =
      parsed.value("variations") ? std::filesystem::path(*parsed.value("variations"))
                                 : default_variations_path();
  const RobotVariations variations = read_variations_file(variations_path);
  identify::PlanDesignOptions options;
  options.margin_rad = parsed.real("margin");
  options.check_robots = int(parsed.integer("robots"));
  const RobotModel stand = load_design_model(file, file.config, Mount::stand);
  const auto start = std::chrono::steady_clock::now();
  const identify::DesignedPlan designed =
      identify::design_calibration_plan(file.design, stand, file.config, variations, options);
  write_file_atomically(out, identify::plan_file_text(designed.plan));
  print_plan(designed);
  std::printf(
      "wrote %s (%s s)\n", out.string().c_str(),
      fixed_text(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1)
          .c_str());
  return 0;
}

}  // namespace ep::cli
