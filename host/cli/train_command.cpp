// `ep train`: co-design a controller and its body with CMA-ES (host/train/trainer.h), with a
// JSONL log, atomic checkpoints, --resume, and the best design as a design file.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "host/cli/command_line.h"
#include "host/cli/commands.h"
#include "host/cli/default_model.h"
#include "host/cli/progress.h"
#include "host/common/atomic_file.h"
#include "host/common/file_hash.h"
#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "host/config/toml_config.h"
#include "host/design/design_file.h"
#include "host/sim/episode_result_json.h"
#include "host/train/checkpoint_file.h"
#include "host/train/mpi_session.h"
#ifdef EP_HAVE_MPI
#include "host/train/mpi_evaluator.h"
#endif
#include "host/train/trainer.h"

namespace ep::cli {
namespace {

constexpr OptionSpec kOptions[] = {
    {"config", "FILE.toml", "Settings file (TOML; the same keys as the flags below)."},
    {"controller", "KIND", "embodied or conventional (the setting controller.kind)."},
    {"hidden", "N[,N...]", "Hidden layer widths, e.g. 1 or 16,16 (controller.hidden)."},
    {"seed", "N", "Seed of the run: CMA-ES samples and the training episodes' initial angles."},
    {"iterations", "N", "CMA-ES generations (train.iterations)."},
    {"threads", "N", "Worker threads for the episodes; 0 (default) uses every core."},
    {"model", "FILE.xml", "Robot model (default: the shipped models/wheel_leg.xml)."},
    {"out", "DIR", "Run folder: best_design.json, log.jsonl, checkpoint.json, run.json."},
    {"resume", "DIR", "Continue the stopped run in DIR (takes only --threads besides)."},
};

constexpr const char* kCheckpointName = "checkpoint.json";
constexpr const char* kLogName = "log.jsonl";
constexpr const char* kBestDesignName = "best_design.json";

std::atomic<bool> stop_requested{false};

extern "C" void request_stop(int) { stop_requested = true; }

using Clock = std::chrono::steady_clock;

struct Run {
  bool primary = true;  // writes files and prints; false on MPI ranks other than 0
  std::filesystem::path folder;
  RunConfig config;
  std::filesystem::path model_path;
  std::string model_sha256;
  std::uint64_t seed = 0;
};

nlohmann::json training_metadata(const Run& run, const train::Trainer& trainer) {
  double distance = 0;
  for (const EpisodeResult& result : trainer.best_results()) {
    distance += result.distance_m / double(trainer.best_results().size());
  }
  return {{"seed", run.seed},
          {"iterations_run", trainer.iteration()},
          {"found_at_iteration", trainer.best_iteration()},
          {"training_reward", trainer.best_reward()},
          {"training_distance_m", distance},
          {"evaluations", trainer.optimizer().evaluations()},
          {"parameters", trainer.layout().size()}};
}

// Writes the best design (also kept as history/best_design_iteration_NNNN.json, so that how a
// run progressed can be judged afterwards) and then the checkpoint.
void save(const Run& run, const train::Trainer& trainer, double wall_s) {
  if (!run.primary) return;
  const std::filesystem::path log = run.folder / kLogName;
  const long log_bytes = std::filesystem::exists(log) ? long(std::filesystem::file_size(log)) : 0;
  const std::string name = std::string(controller_kind_name(run.config.controller.kind)) + " " +
                           hidden_sizes_text(run.config.controller.hidden_sizes) + ", trained";
  const std::string description = "Best candidate of `ep train` (seed " + std::to_string(run.seed) +
                                  ") after " + std::to_string(trainer.iteration()) + " iterations.";
  std::filesystem::create_directories(run.folder / "history");
  char history_name[64];
  std::snprintf(history_name, sizeof history_name, "best_design_iteration_%04d.json",
                trainer.iteration());
  // The designs first: a checkpoint never refers to a best design that is not on disk.
  for (const std::filesystem::path& path :
       {run.folder / "history" / history_name, run.folder / kBestDesignName}) {
    write_design_file(path, trainer.best_design(), run.config, run.model_path, run.model_sha256,
                      name, description, training_metadata(run, trainer));
  }
  train::write_checkpoint(
      run.folder / kCheckpointName,
      {run.config, run.model_path, run.model_sha256, trainer.checkpoint(), log_bytes, wall_s});
}

int train_loop(const Run& run, train::Trainer& trainer, train::CandidateEvaluator& evaluator,
               int thread_count, int process_count, double wall_before_s) {
  std::ofstream log;
  if (run.primary) {
    log.open(run.folder / kLogName, std::ios::app);
    if (!log) throw InputError("cannot write '" + (run.folder / kLogName).string() + "'");
  }
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  Progress progress(stdout);
  const Clock::time_point start = Clock::now();
  const int iterations = run.config.train.iterations;
  const int first_iteration = trainer.iteration();
  bool stop = false;
  while (!trainer.finished() && !stop) {
    const train::GenerationSummary summary = trainer.step();
    const double session_s = std::chrono::duration<double>(Clock::now() - start).count();
    const double wall_s = wall_before_s + session_s;
    const nlohmann::json line = {{"iteration", summary.iteration},
                                 {"best_distance_m", summary.best_distance_m},
                                 {"mean_distance_m", summary.mean_distance_m},
                                 {"median_distance_m", summary.median_distance_m},
                                 {"best_reward", summary.best_reward},
                                 {"mean_reward", summary.mean_reward},
                                 {"best_energy_penalty", summary.best_energy_penalty},
                                 {"best_negative_penalty", summary.best_negative_penalty},
                                 {"best_l1_penalty", summary.best_l1_penalty},
                                 {"best_mean_motor_power_w", summary.best_mean_motor_power_w},
                                 {"best_success_rate", summary.best_success_rate},
                                 {"sigma", summary.sigma},
                                 {"evaluations", summary.evaluations},
                                 {"episodes", summary.episodes},
                                 {"restarts", summary.restarts},
                                 {"best_ever_reward", summary.best_ever_reward},
                                 {"best_ever_iteration", summary.best_ever_iteration},
                                 {"optimizer_s", summary.optimizer_seconds},
                                 {"evaluation_s", summary.evaluation_seconds},
                                 {"wall_s", wall_s}};
    stop = evaluator.agree_to_stop(stop_requested);
    if (!run.primary) continue;
    log << line.dump() << '\n';
    log.flush();
    const int done = summary.iteration - first_iteration;
    const double per_iteration_s = session_s / std::max(1, done);
    progress.update({summary.iteration, iterations, summary.best_distance_m,
                     summary.mean_distance_m, summary.best_ever_reward, summary.sigma,
                     double(trainer.optimizer().current().population_size() *
                            run.config.train.episodes_per_candidate) /
                         std::max(1e-9, summary.evaluation_seconds),
                     per_iteration_s * (iterations - summary.iteration)});
    if (summary.iteration % run.config.train.checkpoint_every == 0) save(run, trainer, wall_s);
  }
  progress.finish();
  const double wall_s = wall_before_s + std::chrono::duration<double>(Clock::now() - start).count();
  save(run, trainer, wall_s);
  const std::string best = (run.folder / kBestDesignName).string();
  if (!run.primary) return stop ? 130 : 0;
  if (stop) {
    std::printf("stopped after iteration %d; continue with: ep train --resume %s\n",
                trainer.iteration(), run.folder.string().c_str());
    return 130;
  }
  std::printf(
      "done: %d iterations (%d processes x %d threads) in %s; best reward %.3f found at "
      "iteration %d\n",
      trainer.iteration(), process_count, thread_count, format_duration(wall_s).c_str(),
      trainer.best_reward(), trainer.best_iteration());
  std::printf("best design: %s\n", best.c_str());
  std::printf(
      "judge it on unseen seeds at a 5x finer step: ep eval %s --episodes 10 --seed 1000 "
      "--physics-step %g\n",
      best.c_str(), run.config.episode.physics_step_s / 5.0);
  return 0;
}

// The evaluator for this process: its threads, and under mpirun the other ranks too.
struct Evaluators {
  train::PopulationEvaluator local;
#ifdef EP_HAVE_MPI
  std::optional<train::MpiEvaluator> distributed;
#endif
  int processes = 1;

  Evaluators(const RobotModel& robot, const RunConfig& config, int threads)
      : local(robot, config, threads) {
#ifdef EP_HAVE_MPI
    const train::MpiSession* session = train::current_mpi_session();
    if (session && session->active() && session->size() > 1) {
      distributed.emplace(local, session->rank(), session->size());
      processes = session->size();
    }
#endif
  }
  train::CandidateEvaluator& get() {
#ifdef EP_HAVE_MPI
    if (distributed) return *distributed;
#endif
    return local;
  }
};

bool is_primary_process() {
  if (train::launched_by_mpi_launcher() && !train::mpi_available()) {
    throw InputError(
        "ep was started by an MPI launcher but built without MPI; install "
        "libopenmpi-dev and rebuild, or run ep train without mpirun");
  }
  const train::MpiSession* session = train::current_mpi_session();
  return !session || !session->active() || session->rank() == 0;
}

void print_usage() {
  std::printf(
      "Usage: ep train [--config FILE.toml] [--controller embodied|conventional] [--hidden N[,N]]\n"
      "                [--seed N] [--iterations N] [--threads N] [--model FILE.xml]\n"
      "                [--SETTING VALUE...] --out DIR\n"
      "       ep train --resume DIR [--threads N]\n\n"
      "Co-designs a controller and (for embodied controllers) its body with CMA-ES. Each\n"
      "generation's candidates are scored by the mean reward of their episodes; the best\n"
      "candidate is written to DIR/best_design.json (loadable by ep eval), one JSON object per\n"
      "generation to DIR/log.jsonl, and DIR/checkpoint.json every train.checkpoint_every\n"
      "generations. Ctrl-C stops after the current generation with a checkpoint. With no\n"
      "--config it trains the shipped default: the single-neuron embodied controller.\n\n%s",
      options_help(kOptions, true).c_str());
}

int resume(const ParsedCommandLine& parsed, int threads) {
  for (const auto& option : parsed.values) {
    if (option.first != "resume" && option.first != "threads") {
      throw InputError("--resume continues a run as it was configured; drop --" + option.first);
    }
  }
  if (!parsed.settings.empty()) {
    throw InputError("--resume continues a run as it was configured; drop --" +
                     parsed.settings.front().first);
  }
  Run run;
  run.folder = *parsed.value("resume");
  const train::CheckpointFile checkpoint = train::read_checkpoint(run.folder / kCheckpointName);
  run.config = checkpoint.config;
  run.model_path = checkpoint.model_path;
  run.model_sha256 = checkpoint.model_sha256;
  run.seed = checkpoint.trainer.seed;
  const std::string actual = sha256_file_hex(run.model_path);
  if (actual != run.model_sha256) {
    throw InputError("model '" + run.model_path.string() +
                     "' has changed since the run started "
                     "(SHA-256 " +
                     actual + ", was " + run.model_sha256 + ")");
  }
  run.primary = is_primary_process();
  // Generations after the checkpoint are redone: drop their log lines.
  const std::filesystem::path log = run.folder / kLogName;
  if (run.primary && std::filesystem::exists(log) &&
      long(std::filesystem::file_size(log)) > checkpoint.log_bytes) {
    std::filesystem::resize_file(log, std::uintmax_t(checkpoint.log_bytes));
  }
  RobotModel robot = RobotModel::load(run.model_path);
  robot.set_physics_step_s(run.config.episode.physics_step_s);
  Evaluators evaluators(robot, run.config, threads);
  train::Trainer trainer(run.config, checkpoint.trainer, evaluators.get());
  if (run.primary) {
    std::printf("resuming %s at iteration %d of %d\n", run.folder.string().c_str(),
                trainer.iteration(), run.config.train.iterations);
  }
  return train_loop(run, trainer, evaluators.get(), evaluators.local.thread_count(),
                    evaluators.processes, checkpoint.wall_s);
}

}  // namespace

int run_train(std::span<const std::string> arguments) {
  const ParsedCommandLine parsed = parse_command_line("train", arguments, kOptions, true);
  if (parsed.help) {
    print_usage();
    return 0;
  }
  if (!parsed.positional.empty()) {
    throw InputError("ep train takes no positional arguments, got '" + parsed.positional[0] +
                     "' (see 'ep train --help')");
  }
  const int threads =
      parsed.value("threads") ? int(parse_unsigned("threads", *parsed.value("threads"))) : 0;
  if (parsed.value("resume")) return resume(parsed, threads);

  Run run;
  run.primary = is_primary_process();
  run.config = default_run_config();
  if (const std::string* config_path = parsed.value("config")) {
    apply_config_json(run.config, read_toml_config(*config_path), "config '" + *config_path + "'");
  }
  if (const std::string* kind = parsed.value("controller")) {
    apply_setting_text(run.config, "controller.kind", *kind);
  }
  if (const std::string* hidden = parsed.value("hidden")) {
    apply_setting_text(run.config, "controller.hidden",
                       hidden->front() == '[' ? *hidden : "[" + *hidden + "]");
  }
  if (const std::string* iterations = parsed.value("iterations")) {
    apply_setting_text(run.config, "train.iterations", *iterations);
  }
  for (const auto& [key, text] : parsed.settings) apply_setting_text(run.config, key, text);
  validate_run_config(run.config);
  run.seed = parsed.value("seed") ? parse_unsigned("seed", *parsed.value("seed")) : 0;

  const std::string* out = parsed.value("out");
  if (!out) throw InputError("ep train needs --out DIR (or --resume DIR)");
  run.folder = *out;
  if (std::filesystem::exists(run.folder / kCheckpointName)) {
    throw InputError("'" + run.folder.string() + "' already holds a training run; continue it " +
                     "with --resume " + run.folder.string() + " or choose another --out");
  }
  std::error_code error;
  if (run.primary) std::filesystem::create_directories(run.folder, error);
  if (error) {
    throw InputError("cannot create '" + run.folder.string() + "': " + error.message());
  }
  run.model_path =
      parsed.value("model") ? std::filesystem::path(*parsed.value("model")) : default_model_path();
  run.model_path = std::filesystem::absolute(run.model_path).lexically_normal();
  RobotModel robot = RobotModel::load(run.model_path);
  run.model_sha256 = sha256_file_hex(run.model_path);
  robot.set_physics_step_s(run.config.episode.physics_step_s);

  Evaluators evaluators(robot, run.config, threads);
  train::Trainer trainer(run.config, run.seed, evaluators.get());
  if (!run.primary) {
    return train_loop(run, trainer, evaluators.get(), evaluators.local.thread_count(),
                      evaluators.processes, 0.0);
  }
  std::filesystem::remove(run.folder / kLogName, error);
  write_file_atomically(
      run.folder / "run.json",
      nlohmann::json{{"seed", run.seed},
                     {"model", run.model_path.string()},
                     {"model_sha256", run.model_sha256},
                     {"parameters", trainer.layout().size()},
                     {"population", trainer.optimizer().current().population_size()},
                     {"processes", evaluators.processes},
                     {"config", run_config_to_json(run.config)}}
              .dump(2) +
          "\n");
  std::printf(
      "training %s controller %s: %d parameters, population %d, %d iterations, %d processes x "
      "%d threads, seed %llu -> %s\n",
      std::string(controller_kind_name(run.config.controller.kind)).c_str(),
      hidden_sizes_text(run.config.controller.hidden_sizes).c_str(), trainer.layout().size(),
      trainer.optimizer().current().population_size(), run.config.train.iterations,
      evaluators.processes, evaluators.local.thread_count(),
      static_cast<unsigned long long>(run.seed), run.folder.string().c_str());
  return train_loop(run, trainer, evaluators.get(), evaluators.local.thread_count(),
                    evaluators.processes, 0.0);
}

}  // namespace ep::cli
