// `ep robustness DESIGN`: how the design holds up on robots built differently from the model
// (host/experiment/robustness.h), as a table, robustness.json, robustness.md and a figure per
// swept quantity.
#include <chrono>
#include <cstdio>
#include <string>

#include "host/cli/commands.h"
#include "host/cli/config_options.h"
#include "host/cli/default_model.h"
#include "host/common/atomic_file.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/command_line.h"
#include "host/config/settings.h"
#include "host/design/design_file.h"
#include "host/experiment/robustness.h"
#include "host/report/robustness_figures.h"
#include "host/sim/design_model.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("variations", "FILE.toml",
                "How built robots may differ (default: the shipped "
                "models/variations/default.toml)."),
    integer_option("robots", "N", "Monte Carlo robots, everything drawn at once, one episode each.",
                   1, 100000, experiment::RobustnessOptions{}.robots),
    integer_option("seed", "S", "Episode seed of the first Monte Carlo robot (unseen in training).",
                   0, util::kLargestExactInteger,
                   double(experiment::RobustnessOptions{}.first_robot_seed)),
    integer_option("points", "N",
                   "Evenly spaced values per swept quantity, the range's ends included; the "
                   "model's own value is swept too, as one more when it is not among them.",
                   2, 1000, experiment::RobustnessOptions{}.points),
    integer_option("postures", "N", "Initial postures per value, seeds 1000 on.", 1, 10000,
                   experiment::RobustnessOptions{}.postures),
    kJudgingStepOption,
    kThreadsOption,
    text_option("out", "DIR",
                "Write robustness.json, robustness.md and one SVG per quantity there."),
    flag_option("json", "Print robustness.json instead of the table."),
};

constexpr CommandSpec kCommand{
    "robustness",
    "Usage: ep robustness DESIGN.json [--variations FILE.toml] [--robots N] [--seed S]\n"
    "                     [--points N] [--postures N] [--physics-step DT] [--threads N]\n"
    "                     [--out DIR] [--json] [--SETTING VALUE...]\n\n"
    "Judges the design on robots built differently from the model: (a) each quantity of the\n"
    "variations file alone, swept over its range with the rest as modelled, on the same\n"
    "postures, giving the range over which every posture still walks past the success\n"
    "distance; (b) a Monte Carlo of robots with everything drawn at once. Prints the table\n"
    "and a progress line on stderr.\n",
    kOptions,
    kJudgingSettingGroups,
    1,
    "one design file"};

void print_table(const experiment::RobustnessResult& result) {
  std::printf("%-30s %-8s %-18s %-18s %s\n", "quantity", "unit", "range", "passing range",
              "worst min [m]");
  for (const experiment::ParameterSweep& sweep : result.parameters) {
    const std::string range =
        "[" + fixed_text(sweep.range.min, 3) + ", " + fixed_text(sweep.range.max, 3) + "]";
    const std::string passing = sweep.passing_range
                                    ? "[" + fixed_text(sweep.passing_range->min, 3) + ", " +
                                          fixed_text(sweep.passing_range->max, 3) + "]"
                                    : std::string("none");
    double worst = sweep.min_distance_m.front();
    for (const double distance : sweep.min_distance_m) worst = std::min(worst, distance);
    std::printf("%-30s %-8s %-18s %-18s %.2f\n", sweep.name.c_str(), sweep.unit.c_str(),
                range.c_str(), passing.c_str(), worst);
  }
  const experiment::MonteCarloResult& monte_carlo = result.monte_carlo;
  std::printf("monte carlo: %d robots, %.0f%% walk past %.0f m; distance mean %.2f m, min %.2f m\n",
              monte_carlo.robots, 100.0 * monte_carlo.success_rate, result.success_distance_m,
              monte_carlo.mean_distance_m, monte_carlo.min_distance_m);
  if (monte_carlo.factors.empty()) return;
  std::printf("%-30s %-8s %14s %14s %12s\n", "drawn quantity", "unit", "mean walking",
              "mean failing", "correlation");
  for (const experiment::MonteCarloFactor& factor : monte_carlo.factors) {
    std::printf("%-30s %-8s %14.3f %14.3f %12.2f\n", factor.name.c_str(), factor.unit.c_str(),
                factor.walking_mean, factor.failing_mean, factor.distance_correlation);
  }
}

std::string command_text(std::span<const std::string> arguments) {
  std::string text = "ep robustness";
  for (const std::string& argument : arguments) text += " " + argument;
  return text;
}

void write_outputs(const std::filesystem::path& folder, const nlohmann::json& document,
                   const experiment::RobustnessResult& result, const DesignFile& file,
                   const std::string& command) {
  make_output_folder("--out", folder);
  for (const experiment::ParameterSweep& sweep : result.parameters) {
    write_file_atomically(folder / report::parameter_sweep_file_name(sweep),
                          report::parameter_sweep_svg(sweep, result.success_distance_m));
  }
  const std::string name = file.name.empty() ? file.path.filename().string() : file.name;
  write_file_atomically(folder / "robustness.md",
                        report::robustness_markdown(result, name, command, 1));
  // Last: a folder with robustness.json is complete.
  write_file_atomically(folder / "robustness.json", document.dump(2) + "\n");
}

}  // namespace

int run_robustness(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  if (parsed.given("out")) require_output_folder("--out", parsed.text("out"));
  const DesignFile file = load_design_file(parsed.positional[0]);
  RunConfig design_config = file.config;
  for (const auto& [key, text] : parsed.settings) apply_setting_text(design_config, key, text);
  const RunConfig config = judging_config(design_config, parsed);
  const std::filesystem::path variations_path =
      parsed.value("variations") ? std::filesystem::path(*parsed.value("variations"))
                                 : default_variations_path();
  const RobotVariations variations = read_variations_file(variations_path);
  experiment::RobustnessOptions options;
  options.robots = int(parsed.integer("robots"));
  options.points = int(parsed.integer("points"));
  options.postures = int(parsed.integer("postures"));
  options.threads = int(parsed.integer("threads"));
  options.first_robot_seed = std::uint64_t(parsed.integer("seed"));
  const RobotModel robot = load_design_model(file, config);
  const auto start = std::chrono::steady_clock::now();
  const experiment::RobustnessResult result = experiment::run_robustness(
      file.design, robot, config, variations, options,
      [&](const std::string& what, long done, long total) {
        const double elapsed_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(stderr, "ep robustness: %s done, %ld of %ld episodes, %.0f s\n", what.c_str(),
                     done, total, elapsed_s);
      });
  const std::string command = command_text(arguments);
  nlohmann::json document = experiment::robustness_json(result);
  document["design"] = file.path.string();
  document["variations"] = variations_path.string();
  document["physics_step_s"] = config.episode.physics_step_s;
  document["command"] = command;
  if (const std::string* out = parsed.value("out"))
    write_outputs(*out, document, result, file, command);
  if (parsed.has_flag("json")) {
    std::printf("%s\n", document.dump().c_str());
  } else {
    print_table(result);
  }
  return 0;
}

}  // namespace ep::cli
