// `ep retune DESIGN --variations ROBOT.toml --out DIR` (a robot identified by ep identify) or
// `ep retune DESIGN --measured MEASURED.csv --out DIR` (muscles measured by hand), or both: the
// controller re-trained for the robot that was built. DIR/robot.toml is the variations file of
// that robot: --variations (default the shipped file) with the measured muscles, when given, in
// place of its muscles. CMA-ES then searches the controller alone (train.body fixed), starting
// from the design's, in a training run in DIR/training, and the best controller with the spec's
// body is DIR/best_design.json. Before and after: the design and the re-tuned one on robots
// drawn from DIR/robot.toml (each unseen posture its own robot, as ep eval --variations draws
// them), at the judging step.
#include <cmath>
#include <cstdio>
#include <string>

#include "host/cli/commands.h"
#include "host/cli/config_options.h"
#include "host/cli/default_model.h"
#include "host/cli/progress.h"
#include "host/cli/stop_signal.h"
#include "host/cli/training_progress.h"
#include "host/common/atomic_file.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/command_line.h"
#include "host/config/pulley_limits.h"
#include "host/config/settings.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/retune/controller_retune.h"
#include "host/retune/robot_as_built.h"
#include "host/sim/design_model.h"
#include "host/train/process_evaluator.h"
#include "host/train/training_run.h"
#include "shared/util/exit_status.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("measured", "MEASURED.csv",
                "The built muscles measured by hand: the export's measured_template.csv filled "
                "in (pulley radii [mm], spring coefficient kappa' [N/m^2], natural length [mm] "
                "of every muscle)."),
    text_option("out", "DIR",
                "Output folder: robot.toml, training/, best_design.json, retune.json."),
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
    kRetrainingSettingGroups,
    1,
    "one design file"};

void print_judgement(const char* label, const retune::Judgement& judgement) {
  const EpisodeSummary& summary = judgement.summary;
  std::printf("%s mean %s m, min %s m, %d/%d walk past the success distance\n", label,
              fixed_text(summary.mean_distance_m, 2).c_str(),
              fixed_text(summary.min_distance_m, 2).c_str(),
              int(std::lround(summary.success_rate * double(judgement.distances_m.size()))),
              int(judgement.distances_m.size()));
}

}  // namespace

int run_retune(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const std::filesystem::path out = parsed.required("out", "DIR");
  require_output_folder("--out", out);
  retune::RobotAsBuiltSource source;
  if (parsed.given("variations")) source.variations = parsed.text("variations");
  if (parsed.given("measured")) source.measured = parsed.text("measured");
  source.max_pulley_radius_m = parsed.real("max-pulley-radius");
  const int threads = int(parsed.integer("threads"));
  const DesignFile file = load_design_file(parsed.positional[0]);
  retune::require_built_springs(file);

  // The design's settings with the command line's: every walk below runs with them.
  RunConfig base = file.config;
  for (const auto& [key, text] : parsed.settings) apply_setting_text(base, key, text);
  validate_run_config(base);

  const RobotModel robot = load_design_model(file, base);
  const RobotVariations variations =
      retune::robot_as_built(file, robot, source, default_variations_path());
  const std::string robot_name = retune::robot_as_built_name(source);
  retune::require_standing(file, robot, base, variations, robot_name);

  const RunConfig judging = judging_config(base, parsed);
  const RobotModel judging_robot = load_design_model(file, judging);
  make_output_folder("--out", out);
  const std::filesystem::path robot_file = std::filesystem::absolute(out / "robot.toml");
  const RunConfig config = retune::retune_training_config(
      base, file, robot_file, int(parsed.integer("iterations")), parsed.settings);

  const std::vector<BuiltRobot> robots = retune::judging_robots(variations, judging_robot);
  const retune::Judgement before =
      retune::judge(file.design, judging_robot, judging, robots, threads);
  print_judgement("before: the design on the robot as built:", before);

  const std::filesystem::path folder = out / "training";
  const bool primary = train::is_primary_process();
  const bool resumed = train::TrainingRun::has_checkpoint(folder);
  if (!resumed) write_file_atomically(robot_file, variations_toml(variations));
  train::TrainingRun run =
      resumed ? train::TrainingRun::resume(folder, primary)
              : train::TrainingRun::start(folder, config, file.model_path,
                                          std::uint64_t(parsed.integer("seed")), primary);
  train::RunEvaluators evaluators(run.model_path(), run.config(), threads, run.variations());
  train::Trainer trainer = run.make_trainer(evaluators);
  if (!resumed) run.write_run_file(trainer, evaluators.process_count());
  std::printf("re-tuning the controller: %d parameters, %d iterations, robots of %s -> %s\n",
              trainer.layout().size(), run.config().train.iterations, robot_name.c_str(),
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
    return util::kExitInterrupted;
  }

  const DesignFile best = load_design_file(folder / train::kBestDesignFileName);
  const std::filesystem::path best_path = out / train::kBestDesignFileName;
  write_design_file(best_path, best.design, file.config, file.model_path, file.model_sha256,
                    (file.name.empty() ? std::string("design") : file.name) + ", re-tuned",
                    "The controller re-tuned by `ep retune` for the robot in robot.toml (" +
                        robot_name + "), the spec's body.",
                    best.training);
  const retune::Judgement after =
      retune::judge(best.design, judging_robot, judging, robots, threads);
  print_judgement("after: the re-tuned design on the robot as built:", after);
  const nlohmann::json report = {
      {"design", file.path.string()},
      {"measured_file", source.measured ? nlohmann::json(source.measured->string()) : nlohmann::json()},
      {"variations",
       source.variations ? nlohmann::json(source.variations->string()) : nlohmann::json()},
      {"robot_file", robot_file.string()},
      {"physics_step_s", judging.episode.physics_step_s},
      {"first_seed", retune::kFirstJudgingSeed},
      {"before", retune::judgement_json(before)},
      {"after", retune::judgement_json(after)}};
  write_file_atomically(out / "retune.json", report.dump(2) + "\n");
  std::printf("wrote %s, %s, %s\n", best_path.string().c_str(), robot_file.string().c_str(),
              (out / "retune.json").string().c_str());
  return 0;
}

}  // namespace ep::cli
