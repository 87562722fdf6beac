// `ep retune DESIGN --variations ROBOT.toml --out DIR` (a robot identified by ep identify) or
// `ep retune DESIGN --measured MEASURED.csv --out DIR` (muscles measured by hand), or both: the
// controller re-trained for the robot that was built. DIR/robot.toml is the variations file of
// that robot: --variations (default the shipped file) with the measured muscles, when given, in
// place of its muscles. CMA-ES then searches the controller alone (train.body fixed), starting
// from the design's, in a training run in DIR/training, and the best controller with the spec's
// body is DIR/best_design.json. Before and after: the design and the re-tuned one on robots
// drawn from DIR/robot.toml (each unseen posture its own robot, as ep eval --variations draws
// them), at the judging step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "host/cli/commands.h"
#include "host/cli/config_options.h"
#include "host/cli/default_model.h"
#include "host/cli/progress.h"
#include "host/cli/training_progress.h"
#include "host/cli/stop_signal.h"
#include "host/common/atomic_file.h"
#include "host/common/file_hash.h"
#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/command_line.h"
#include "host/config/pulley_limits.h"
#include "host/config/settings.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/export/measured_muscles.h"
#include "host/export/muscle_spec.h"
#include "host/export/scaled_design.h"
#include "host/sim/built_robot.h"
#include "host/sim/design_model.h"
#include "host/sim/episode_result_json.h"
#include "host/sim/episode_runner.h"
#include "host/sim/episode_summary.h"
#include "host/train/population_evaluator.h"
#include "host/train/process_evaluator.h"
#include "host/train/training_run.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("measured", "MEASURED.csv",
                "The built muscles measured by hand: the export's measured_template.csv filled "
                "in (pulley radii [mm], spring coefficient kappa' [N/m^2], natural length [mm] "
                "of every muscle)."),
    text_option("out", "DIR", "Output folder: robot.toml, training/, best_design.json, retune.json."),
    integer_option("iterations", "N", "CMA-ES generations of the controller.", 1, 1'000'000, 40),
    text_option("variations", "FILE.toml",
                "The robot as built: ep identify's robot.toml, or how it may differ from the "
                "model (default: the shipped models/variations/default.toml); with --measured "
                "its muscles are replaced by the measured ones."),
    real_option("max-pulley-radius", "M", "m",
                "The largest pulley radius the spec was exported with.", 0.0, 1.0, true,
                kDefaultMaxPulleyRadiusM),
    integer_option("seed", "N", "Seed of the training run.", 0, util::kLargestExactInteger, 0),
    kJudgingStepOption,
    kThreadsOption,
};

constexpr CommandSpec kCommand{
    "retune",
    "Usage: ep retune DESIGN.json --variations ROBOT.toml --out DIR [--measured MEASURED.csv]\n"
    "       ep retune DESIGN.json --measured MEASURED.csv --out DIR [--variations FILE.toml]\n"
    "                 [--iterations N] [--max-pulley-radius M] [--seed N] [--SETTING VALUE...]\n\n"
    "Re-trains the controller of a design for the robot as it was built: the robot that ep\n"
    "identify fitted to its stand recordings (its robot.toml as --variations), or whose\n"
    "springs and pulleys the builder measured into the template ep export wrote\n"
    "(measured_template.csv, mapped back through the pulley scale a), or both. DIR/robot.toml\n"
    "is the variations file of that robot (usable with ep eval --variations). CMA-ES then\n"
    "trains the controller alone, from the design's, on robots drawn from it (a training run\n"
    "in DIR/training; run the same command again to continue a stopped one).\n"
    "DIR/best_design.json is the re-tuned controller with the spec's body: judge it with ep\n"
    "eval DIR/best_design.json --variations DIR/robot.toml, export it with ep export. Prints\n"
    "the distances before and after on robots drawn from DIR/robot.toml, each unseen posture\n"
    "on its own robot as ep eval --variations draws them. A muscle missing from the CSV, a\n"
    "value that is not a positive number, or a robot so far from the spec that it cannot stand\n"
    "are refused (exit 2) before anything is written.\n",
    kOptions,
    true,
    1,
    "one design file"};

// Seconds of the standing check, and its posture.
constexpr int kStandingControlSteps = 200;
constexpr std::uint64_t kStandingSeed = 1000;
constexpr int kJudgingEpisodes = 10;
constexpr std::uint64_t kFirstJudgingSeed = 1000;

struct Judgement {
  EpisodeSummary summary;
  std::vector<double> distances_m;
};

// The robots of the judgement: one for each unseen posture, drawn from `variations` by the
// posture's seed (ep eval --variations draws the same).
std::vector<BuiltRobot> judging_robots(const RobotVariations& variations, const RobotModel& robot) {
  std::vector<BuiltRobot> robots;
  for (int index = 0; index < kJudgingEpisodes; ++index) {
    robots.push_back(
        draw_robot(variations, robot, robot_seed(kFirstJudgingSeed + std::uint64_t(index))));
  }
  return robots;
}

Judgement judge(const Design& design, const RobotModel& robot, const RunConfig& config,
                const std::vector<BuiltRobot>& robots, int threads) {
  std::vector<std::uint64_t> seeds;
  for (int index = 0; index < kJudgingEpisodes; ++index) {
    seeds.push_back(kFirstJudgingSeed + std::uint64_t(index));
  }
  train::PopulationEvaluator evaluator(robot, config, threads);
  const std::vector<EpisodeResult> results = evaluator.evaluate_each_robot(design, robots, seeds);
  Judgement judgement{summarize_episodes(results, config.actuator), {}};
  for (const EpisodeResult& result : results) judgement.distances_m.push_back(result.distance_m);
  return judgement;
}

void print_judgement(const char* label, const Judgement& judgement) {
  const EpisodeSummary& summary = judgement.summary;
  std::printf("%s mean %s m, min %s m, %d/%d walk past the success distance\n", label,
              fixed_text(summary.mean_distance_m, 2).c_str(),
              fixed_text(summary.min_distance_m, 2).c_str(),
              int(std::lround(summary.success_rate * double(judgement.distances_m.size()))),
              int(judgement.distances_m.size()));
}

nlohmann::json judgement_json(const Judgement& judgement) {
  nlohmann::json json = episode_summary_json(judgement.summary);
  json["distances_m"] = judgement.distances_m;
  return json;
}

}  // namespace

int run_retune(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::filesystem::path out = parsed.required("out", "DIR");
  const std::string* measured_text = parsed.value("measured");
  const std::string* variations_text = parsed.value("variations");
  if (!measured_text && !variations_text) {
    throw InputError("ep retune needs the robot as built: --variations ROBOT.toml (ep "
                     "identify's) or --measured MEASURED.csv, or both");
  }
  const DesignFile file = load_design_file(parsed.positional[0]);
  if (!file.design.body || file.config.episode.muscles != MuscleRealization::physical) {
    throw InputError(
        "ep retune re-tunes a design with built springs: an embodied design with "
        "physical muscles");
  }
  const double max_pulley_radius_m = parsed.real("max-pulley-radius");
  const int threads = int(parsed.integer("threads"));

  // The design's settings with the command line's: every walk below runs with them.
  RunConfig base = file.config;
  for (const auto& [key, text] : parsed.settings) apply_setting_text(base, key, text);
  validate_run_config(base);

  const RobotModel robot = load_design_model(file, base);
  RobotVariations variations = read_variations_file(
      variations_text ? std::filesystem::path(*variations_text) : default_variations_path());
  if (measured_text) {
    // The spec the robot was built from, and the measurements as deviations from it.
    const std::filesystem::path measured_path = *measured_text;
    const double scale = pulley_scale_for_radius(*file.design.body, max_pulley_radius_m);
    SpringLimits limits;
    limits.max_pulley_radius_m = max_pulley_radius_m;
    const ManufacturingSpec spec =
        manufacturing_spec(*scaled_design(file.design, scale).body, scale, robot, limits);
    variations.measured_muscles = read_measured_muscles_csv(measured_path, spec);
    variations.spring_rate_percent = variations.natural_length_mm =
        variations.pulley_radius_mm = {0.0, 0.0};
    variations.max_pulley_radius_mm = 1e3 * max_pulley_radius_m;
  }
  const std::string robot_source =
      measured_text && variations_text
          ? std::filesystem::path(*variations_text).filename().string() + " with the muscles of " +
                std::filesystem::path(*measured_text).filename().string()
      : measured_text ? "the measured muscles of " +
                            std::filesystem::path(*measured_text).filename().string()
                      : std::filesystem::path(*variations_text).filename().string();

  {
    // The robot must stand: the design on the robot of the first judging posture.
    RunConfig standing = base;
    standing.episode.control_steps = std::min(base.episode.control_steps, kStandingControlSteps);
    EpisodeRunner runner(robot, standing);
    const BuiltRobot built = draw_robot(variations, robot, robot_seed(kStandingSeed));
    const EpisodeResult result = runner.run(file.design, kStandingSeed, nullptr, nullptr, &built);
    if (result.fell) {
      throw InputError(
          "on the robot of " + robot_source + " the design cannot stand: it falls after " +
          fixed_text(double(result.steps) * standing.episode.control_period_s, 2) +
          " s; check the measurements or the identification against the spec (muscles.csv), "
          "nothing was written");
    }
  }

  const RunConfig judging = judging_config(base, parsed);
  const RobotModel judging_robot = load_design_model(file, judging);

  // The training run: the design's settings, the controller alone from the design's, plain
  // CMA-ES (an IPOP restart would return to the start and throw the progress away).
  RunConfig config = base;
  config.train.iterations = int(parsed.integer("iterations"));
  config.train.restarts = 0;
  config.train.stagnation_generations = 0;
  config.train.initial_sigma = 0.1;
  config.train.body = BodyTraining::fixed;
  config.train.initial_design = std::filesystem::absolute(file.path).lexically_normal().string();
  std::filesystem::create_directories(out);
  const std::filesystem::path robot_file = std::filesystem::absolute(out / "robot.toml");
  config.train.variations = robot_file.lexically_normal().string();
  // Settings named on the command line win over these choices too (e.g. --train.restarts).
  for (const auto& [key, text] : parsed.settings) apply_setting_text(config, key, text);
  validate_run_config(config);

  const std::vector<BuiltRobot> robots = judging_robots(variations, judging_robot);
  const Judgement before = judge(file.design, judging_robot, judging, robots, threads);
  print_judgement("before: the design on the robot as built:", before);

  const std::filesystem::path folder = out / "training";
  const bool primary = train::is_primary_process();
  const bool resumed = train::TrainingRun::has_checkpoint(folder);
  if (!resumed) write_file_atomically(robot_file, variations_toml(variations));
  train::TrainingRun run =
      resumed
          ? train::TrainingRun::resume(folder, primary)
          : train::TrainingRun::start(
                folder, config, file.model_path,
                std::uint64_t(parsed.integer("seed")), primary);
  train::RunEvaluators evaluators(run.model_path(), run.config(), threads, run.variations());
  train::Trainer trainer = run.make_trainer(evaluators);
  if (!resumed) run.write_run_file(trainer, evaluators.process_count());
  std::printf(
      "re-tuning the controller: %d parameters, %d iterations, robots of %s -> %s\n",
      trainer.layout().size(), run.config().train.iterations, robot_source.c_str(),
      folder.string().c_str());
  Progress progress(stdout);
  TrainingProgress lines(trainer, run.config().train.episodes_per_candidate, run.wall_before_s());
  const bool finished =
      run.train(trainer, evaluators.training(), install_stop_handlers(),
                [&](const train::GenerationSummary& summary, double wall_s) {
                  progress.update(lines.line(summary, wall_s, run.config().train.iterations));
                });
  progress.finish();
  if (!finished) {
    std::printf("stopped; continue with the same command\n");
    return 130;
  }

  const DesignFile best = load_design_file(folder / train::kBestDesignFileName);
  const std::filesystem::path best_path = out / train::kBestDesignFileName;
  write_design_file(best_path, best.design, file.config, file.model_path, file.model_sha256,
                    (file.name.empty() ? std::string("design") : file.name) + ", re-tuned",
                    "The controller re-tuned by `ep retune` for the robot in robot.toml (" +
                        robot_source + "), the spec's body.",
                    best.training);
  const Judgement after = judge(best.design, judging_robot, judging, robots, threads);
  print_judgement("after: the re-tuned design on the robot as built:", after);
  const nlohmann::json report = {
      {"design", file.path.string()},
      {"measured", measured_text ? nlohmann::json(*measured_text) : nlohmann::json()},
      {"variations", variations_text ? nlohmann::json(*variations_text) : nlohmann::json()},
      {"robot", robot_file.string()},    {"physics_step_s", judging.episode.physics_step_s},
      {"first_seed", kFirstJudgingSeed}, {"before", judgement_json(before)},
      {"after", judgement_json(after)}};
  write_file_atomically(out / "retune.json", report.dump(2) + "\n");
  std::printf("wrote %s, %s, %s\n", best_path.string().c_str(), robot_file.string().c_str(),
              (out / "retune.json").string().c_str());
  return 0;
}

}  // namespace ep::cli
