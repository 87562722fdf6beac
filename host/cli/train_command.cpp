// `ep train`: co-design a controller and its body with CMA-ES (host/train/trainer.h), with a
// JSONL log, atomic checkpoints, --resume, and the best design as a design file
// (host/train/training_run.h has the folder layout).
#include <atomic>
#include <cstdio>

#include "host/cli/commands.h"
#include "host/cli/config_options.h"
#include "host/cli/default_model.h"
#include "host/cli/progress.h"
#include "host/cli/stop_signal.h"
#include "host/cli/training_progress.h"
#include "host/common/file_paths.h"
#include "host/common/input_error.h"
#include "host/config/command_line.h"
#include "host/design/design.h"
#include "host/train/process_evaluator.h"
#include "host/train/training_run.h"
#include "shared/util/exit_status.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    text_option("config", "FILE.toml", "Settings file (TOML; the same keys as the flags below)."),
    text_option("controller", "KIND", "embodied or conventional (the setting controller.kind)."),
    text_option("hidden", "N[,N...]", "Hidden layer widths, e.g. 1 or 16,16 (controller.hidden)."),
    integer_option("seed", "N",
                   "Seed of the run: CMA-ES samples and the training episodes' initial angles.", 0,
                   util::kLargestExactInteger, 0),
    text_option("iterations", "N", "CMA-ES generations (the setting train.iterations)."),
    kThreadsOption,
    text_option("model", "FILE.xml", "Robot model (default: the shipped models/wheel_leg.xml)."),
    text_option("out", "DIR",
                "Run folder: best_design.json, log.jsonl, checkpoint.json, run.json."),
    text_option("resume", "DIR", "Continue the stopped run in DIR (takes only --threads besides)."),
};

int train(train::TrainingRun run, int threads, bool primary) {
  train::RunEvaluators evaluator(run.model_path(), run.config(), threads, run.variations());
  train::Trainer trainer = run.make_trainer(evaluator);
  const int iterations = run.config().train.iterations;
  if (primary && run.resumed()) {
    std::printf("resuming %s at iteration %d of %d\n", run.folder().string().c_str(),
                trainer.iteration(), iterations);
  } else if (primary) {
    run.write_run_file(trainer, evaluator.process_count());
    std::printf(
        "training %s controller %s: %d parameters, population %d, %d iterations, %d processes "
        "x %d threads, seed %llu -> %s\n",
        std::string(controller_kind_name(run.config().controller.kind)).c_str(),
        hidden_sizes_text(run.config().controller.hidden_sizes).c_str(), trainer.layout().size(),
        trainer.optimizer().current().population_size(), iterations, evaluator.process_count(),
        evaluator.thread_count(), static_cast<unsigned long long>(run.seed()),
        run.folder().string().c_str());
    const std::string robots = run.variations()
                                   ? "drawn per episode from " + run.config().train.variations
                                   : std::string("the model itself (train.variations none)");
    std::printf("robots: %s\n", robots.c_str());
  }
  const std::atomic<bool>& stop_requested = install_stop_handlers();
  Progress progress(stdout);
  TrainingProgress lines(trainer, run.config().train.episodes_per_candidate, run.wall_before_s());
  int restarts = trainer.optimizer().restarts();
  const bool finished = run.train(
      trainer, evaluator.training(), stop_requested,
      [&](const train::GenerationSummary& summary, double wall_s) {
        progress.update(lines.line(summary, wall_s, iterations));
        if (summary.restarts > restarts) {
          restarts = summary.restarts;
          progress.note("IPOP restart " + std::to_string(restarts) + " of " +
                        std::to_string(run.config().train.restarts) + " after iteration " +
                        std::to_string(summary.iteration) + ": population " +
                        std::to_string(trainer.optimizer().current().population_size()) +
                        ", best design still iteration " +
                        std::to_string(summary.best_ever_iteration) + "'s");
        }
      });
  progress.finish();
  if (!primary) return finished ? 0 : 130;
  if (!finished) {
    std::printf("stopped after iteration %d; continue with: ep train --resume %s\n",
                trainer.iteration(), run.folder().string().c_str());
    return util::kExitInterrupted;
  }
  const std::string best = (run.folder() / train::kBestDesignFileName).string();
  std::printf(
      "done: %d iterations (%d processes x %d threads) in %s; kept design's %s reward %.3f, "
      "found at iteration %d\n",
      trainer.iteration(), evaluator.process_count(), evaluator.thread_count(),
      format_duration(run.wall_s()).c_str(), trainer.validates() ? "validation" : "training",
      trainer.best_reward(), trainer.best_iteration());
  std::printf("best design: %s\n", best.c_str());
  std::printf(
      "judge it on unseen seeds at a 5x finer step: ep eval %s --episodes 10 --seed 1000 "
      "--physics-step %g\n",
      best.c_str(), judging_step_config(run.config()).episode.physics_step_s);
  return 0;
}

constexpr CommandSpec kCommand{
    "train",
    "Usage: ep train [--config FILE.toml] [--controller embodied|conventional] [--hidden N[,N]]\n"
    "                [--seed N] [--iterations N] [--threads N] [--model FILE.xml]\n"
    "                [--SETTING VALUE...] --out DIR\n"
    "       ep train --resume DIR [--threads N]\n\n"
    "Co-designs a controller and (for embodied controllers) its body with CMA-ES. Each\n"
    "generation's candidates are scored by the mean reward of their episodes; the best\n"
    "candidate is written to DIR/best_design.json (loadable by ep eval), one JSON object per\n"
    "generation to DIR/log.jsonl, and DIR/checkpoint.json every train.checkpoint_every\n"
    "generations. Ctrl-C stops after the current generation with a checkpoint. With no\n"
    "--config it trains the shipped default: the single-neuron embodied controller. Each\n"
    "episode runs on a robot drawn from train.variations (default: the shipped\n"
    "models/variations/default.toml, a robot as it may be built; none: the model itself).\n",
    kOptions, kTrainingSettingGroups, 0};

}  // namespace

int run_train(std::span<const std::string> arguments) {
  const std::optional<ParsedCommandLine> command_line = parse_command(kCommand, arguments);
  if (!command_line) return 0;
  const ParsedCommandLine& parsed = *command_line;
  const int threads = int(parsed.integer("threads"));
  const bool primary = train::is_primary_process();
  if (const std::string* folder = parsed.value("resume")) {
    for (const auto& option : parsed.values) {
      if (option.first != "resume" && option.first != "threads") {
        throw InputError("--resume continues a run as it was configured; drop --" + option.first);
      }
    }
    if (!parsed.settings.empty()) {
      throw InputError("--resume continues a run as it was configured; drop --" +
                       parsed.settings.front().first);
    }
    return train(train::TrainingRun::resume(*folder, primary), threads, primary);
  }

  constexpr SettingAlias kAliases[] = {{"controller", "controller.kind"},
                                       {"hidden", "controller.hidden"},
                                       {"iterations", "train.iterations"}};
  const RunConfig config = run_config_from_options(parsed, kAliases);
  const std::uint64_t seed = std::uint64_t(parsed.integer("seed"));
  const std::string& out = parsed.required("out", "DIR (or --resume DIR)");
  require_output_folder("--out", out);
  const std::filesystem::path model =
      parsed.value("model") ? std::filesystem::path(*parsed.value("model")) : default_model_path();
  return train(train::TrainingRun::start(out, config, model, seed, primary), threads, primary);
}

}  // namespace ep::cli
