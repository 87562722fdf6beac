// `ep export DESIGN.json --out DIR`: the fixed-point controller weights for the robot and the
// manufacturing spec of its muscles and pulleys (host/export_checks/design_export.h).
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "host/cli/commands.h"
#include "host/cli/config_options.h"
#include "host/cli/default_model.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/command_line.h"
#include "host/config/settings.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/export/scaled_design.h"
#include "host/export_checks/built_muscle_checks.h"
#include "host/export_checks/design_export.h"
#include "host/sim/design_model.h"
#include "host/weights/signing.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("out", "DIR", "Output folder (created if missing)."),
    text_option("mode", "physical|emulated",
                "physical: the robot has the springs and pulleys, the motors give R'^T f_a'; "
                "emulated: no springs, the motors render the whole body network.",
                "physical"),
    real_option("max-pulley-radius", "M", "m",
                "Largest pulley radius: the body is scaled so its largest moment arm is this.", 0.0,
                1.0, true, SpringLimits{}.max_pulley_radius_m),
    real_option("min-pulley-radius", "M", "m", "Smallest pulley radius that can be made.", 0.0, 1.0,
                true, SpringLimits{}.min_pulley_radius_m),
    real_option("max-spring-force", "N", "N",
                "Largest spring force over the joint ranges (default: none).", 0.0, 1e6, true),
    real_option("max-spring-extension", "M", "m",
                "Largest spring extension over the joint ranges (default: none).", 0.0, 10.0, true),
    text_option("key", "KEY", "Sign the weights file with this secret key (from ep keygen)."),
    text_option("can-ids", "LIST",
                "CAN ids of the motors of hip_l knee_l ankle_l hip_r knee_r ankle_r.",
                "1,2,3,4,5,6"),
    text_option("motor-directions", "LIST",
                "+1 or -1 per joint in the same order: -1 where the motor turns against the "
                "joint's positive (extension) direction.",
                "1,1,1,1,1,1"),
    text_option("variations", "FILE.toml",
                "How the rest of the built robot may differ, for what the tolerances cost on "
                "drawn robots (default: the shipped models/variations/default.toml)."),
    integer_option("tolerance-robots", "N",
                   "Robots of the tolerances' joint check and of their cost on drawn robots; 0 "
                   "leaves the tolerances out.",
                   0, 100000, experiment::ToleranceOptions{}.robots),
    integer_option("tolerance-postures", "N",
                   "Unseen postures each muscle's sweep walks from at every value.", 1, 1000,
                   experiment::ToleranceOptions{}.postures),
    integer_option("linear-fit-postures", "N",
                   "Unseen postures the design walks from on the linear springs.", 1, 10000, 10),
    kJudgingStepOption,
    kThreadsOption,
};

constexpr CommandSpec kCommand{
    "export",
    "Usage: ep export DESIGN.json --out DIR [--mode physical|emulated]\n"
    "                 [--max-pulley-radius M] [--key KEY] [options]\n\n"
    "Writes what leaves the workstation for a trained design:\n"
    "  DIR/controller.epw   fixed-point controller weights for the firmware\n"
    "                       (docs/weights-format.md), signed with --key\n"
    "  DIR/controller.h     the same bytes as a C array, for targets that compile them in\n"
    "  DIR/muscles.json, muscles.csv, muscles.md, muscles.svg   (embodied designs)\n"
    "                       the muscles and pulleys to build: radii, sides, spring\n"
    "                       coefficients, natural lengths, worst-case extension and force\n"
    "With physical muscles the spec also gives each muscle's force-extension table and the\n"
    "linear spring (rate, preload, free length) nearest it, with the distance the design\n"
    "walks on those; and each muscle's tolerances (+- spring rate, natural length, pulley\n"
    "radius) within which it still walks, swept muscle by muscle and checked jointly on\n"
    "--tolerance-robots robots as modelled with every muscle within them: at least 95%\n"
    "must walk, else the tolerances are tightened and the spec says so. Beside it, what the\n"
    "tolerances cost on as many robots drawn from --variations (exact muscles against\n"
    "muscles within the tolerances). That takes minutes (progress on stderr).\n"
    "The body is first scaled so its largest pulley has --max-pulley-radius (the\n"
    "equivalence transform: R' = aR, K' = a^-3/2 K, b' = ab, f_a' = f_a/a). The integer\n"
    "controller is calibrated on simulated walks and checked against the float design:\n"
    "torques within 1% of each actuator's range on held-out walks, and at least 95% of the\n"
    "float distance walked in closed loop. A missed target or a body that cannot be built\n"
    "within the limits refuses the export (exit 2) and writes nothing.\n",
    kOptions,
    {},
    1,
    "one design file"};

std::string millimetres(double metres) { return fixed_text(metres * 1e3, 2) + " mm"; }

void print_export(const DesignExport& result, const DesignFile& file) {
  std::printf("design: %s%s%s\n", file.path.string().c_str(), file.name.empty() ? "" : " - ",
              file.name.c_str());
  if (file.design.body) {
    std::printf("pulley scale a = %s: largest moment arm %s -> %s\n",
                fixed_text(result.scale, 4).c_str(),
                millimetres(largest_moment_arm_m(*file.design.body)).c_str(),
                millimetres(largest_moment_arm_m(*result.robot_design.body)).c_str());
  }
  const TorqueParity& torque = result.torque_parity;
  std::printf(
      "open loop, %zu held-out observations: largest torque error %s of an actuator's "
      "range (target <= 1%%)\n  per joint [N m]:",
      torque.observations, (fixed_text(100 * torque.worst_error_of_range, 3) + "%").c_str());
  for (std::size_t joint = 0; joint < torque.largest_error_nm.size(); ++joint) {
    std::printf(" %s %s", std::string(robot::kActuatedJointNames[joint]).c_str(),
                fixed_text(torque.largest_error_nm[joint], 4).c_str());
  }
  std::printf("\nclosed loop, %zu seeds x %d steps: fixed-point / float distance",
              result.closed_loop.seeds.size(), result.config.episode.control_steps);
  for (std::size_t index = 0; index < result.closed_loop.seeds.size(); ++index) {
    std::printf(" %s/%s m", fixed_text(result.closed_loop.fixed_distance_m[index], 2).c_str(),
                fixed_text(result.closed_loop.float_distance_m[index], 2).c_str());
  }
  std::printf("; worst %s (target >= 95%%)\n",
              (fixed_text(100 * result.closed_loop.worst_ratio, 2) + "%").c_str());
}

void print_built_muscle_checks(const ManufacturingSpec& spec) {
  if (spec.linear_fit_walk) {
    const LinearFitWalk& walk = *spec.linear_fit_walk;
    std::printf(
        "linear springs in place of the quadratic ones: %d postures at %s ms, mean %s m, "
        "min %s m, %s walk past the success distance\n",
        walk.episodes, fixed_text(walk.physics_step_s * 1e3, 2).c_str(),
        fixed_text(walk.mean_distance_m, 2).c_str(), fixed_text(walk.min_distance_m, 2).c_str(),
        (fixed_text(100 * walk.success_rate, 0) + "%").c_str());
  }
  if (!spec.tolerances) return;
  const ToleranceResult& tolerances = *spec.tolerances;
  std::printf(
      "tolerances (both legs alike, +-): muscle, spring rate %%, natural length mm, "
      "pulley radius mm\n");
  for (int row = 0; row < body::kMusclesPerLeg; ++row) {
    const MuscleTolerance& tolerance = tolerances.stated[std::size_t(row)];
    std::printf("  %-22s %6s %7s %7s\n", std::string(body::kMuscleNames[std::size_t(row)]).c_str(),
                fixed_text(tolerance.spring_rate_percent, 2).c_str(),
                fixed_text(tolerance.natural_length_mm, 3).c_str(),
                fixed_text(tolerance.pulley_radius_mm, 3).c_str());
  }
  for (const ToleranceCheck& check : tolerances.checks) {
    std::printf(
        "joint check at %s of the single-muscle tolerances: %s of %d robots as "
        "modelled walk\n",
        (fixed_text(100 * check.factor, 0) + "%").c_str(),
        (fixed_text(100 * check.success_rate, 0) + "%").c_str(), tolerances.robots);
  }
  std::printf("tolerances %s (required %s)\n", tolerances.met ? "met" : "NOT met",
              (fixed_text(100 * tolerances.required_success_rate, 0) + "%").c_str());
  std::printf(
      "on %d robots drawn from the variations file: %s walk with exact muscles, %s "
      "within the stated tolerances\n",
      tolerances.robots,
      (fixed_text(100 * tolerances.drawn_exact_muscles.success_rate, 0) + "%").c_str(),
      (fixed_text(100 * tolerances.drawn_stated_tolerances.success_rate, 0) + "%").c_str());
}

}  // namespace

int run_export(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::string& out = parsed.required("out", "DIR");
  require_output_folder("--out", out);
  ExportOptions options;
  const std::string mode = parsed.text("mode");
  if (mode == "physical") {
    options.muscles = MuscleRealization::physical;
  } else if (mode == "emulated") {
    options.muscles = MuscleRealization::emulated;
  } else {
    throw InputError("--mode expects physical or emulated, got '" + mode + "'");
  }
  options.limits.max_pulley_radius_m = parsed.real("max-pulley-radius");
  options.limits.min_pulley_radius_m = parsed.real("min-pulley-radius");
  if (parsed.given("max-spring-force"))
    options.limits.max_force_n = parsed.real("max-spring-force");
  if (parsed.given("max-spring-extension")) {
    options.limits.max_extension_m = parsed.real("max-spring-extension");
  }
  if (options.limits.min_pulley_radius_m > options.limits.max_pulley_radius_m) {
    throw InputError("--min-pulley-radius is larger than --max-pulley-radius");
  }
  const auto can_ids =
      parse_integer_list("can-ids", parsed.text("can-ids"), robot::kActuatedJointCount);
  for (std::size_t joint = 0; joint < can_ids.size(); ++joint) {
    options.actuators.can_id[joint] = int(std::clamp<long long>(can_ids[joint], -1, 1000));
  }
  const auto directions = parse_integer_list("motor-directions", parsed.text("motor-directions"),
                                             robot::kActuatedJointCount);
  for (std::size_t joint = 0; joint < directions.size(); ++joint) {
    options.actuators.direction[joint] = int(std::clamp<long long>(directions[joint], -2, 2));
  }
  // Read the key first: a bad key path should not wait for the calibration walks.
  if (const std::string* key = parsed.value("key")) options.secret_key = read_secret_key(*key);

  BuiltMuscleCheckOptions checks;
  const int tolerance_robots = int(parsed.integer("tolerance-robots"));
  checks.tolerances = tolerance_robots > 0;
  checks.tolerance.robots = std::max(1, tolerance_robots);
  checks.tolerance.postures = int(parsed.integer("tolerance-postures"));
  checks.threads = int(parsed.integer("threads"));
  const int linear_fit_postures = int(parsed.integer("linear-fit-postures"));
  checks.linear_fit_seeds.clear();
  for (int index = 0; index < linear_fit_postures; ++index) {
    checks.linear_fit_seeds.push_back(1000 + std::uint64_t(index));
  }
  checks.variations = read_variations_file(parsed.value("variations")
                                               ? std::filesystem::path(*parsed.value("variations"))
                                               : default_variations_path());

  const DesignFile file = load_design_file(parsed.positional[0]);
  const RobotModel robot = load_design_model(file, file.config);
  DesignExport result = export_design(file, robot, options);
  print_export(result, file);
  if (result.spec && result.config.episode.muscles == MuscleRealization::physical) {
    const RunConfig judging = judging_config(result.config, parsed);
    const RobotModel judging_robot = load_design_model(file, judging);
    const auto start = std::chrono::steady_clock::now();
    check_built_muscles(
        result, file, judging_robot, judging, checks, [&](const std::string& what, long episodes) {
          const double elapsed_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          std::fprintf(stderr, "ep export: %s done, %ld episodes, %.0f s\n", what.c_str(), episodes,
                       elapsed_s);
        });
    print_built_muscle_checks(*result.spec);
  }
  const ExportFiles files = write_design_export(result, file, robot, out);
  for (const std::filesystem::path& path : files.paths) {
    std::printf("wrote %s\n", path.string().c_str());
  }
  return 0;
}

}  // namespace ep::cli
