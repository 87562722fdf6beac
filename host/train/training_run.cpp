#include "host/train/training_run.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "host/common/atomic_file.h"
#include "host/common/file_hash.h"
#include "host/common/input_error.h"
#include "host/common/json_file.h"
#include "host/config/settings.h"
#include "host/config/toml_config.h"
#include "host/design/design_file.h"
#include "host/train/checkpoint_file.h"

namespace ep::train {
namespace {

nlohmann::json training_metadata(std::uint64_t seed, const Trainer& trainer,
                                 const nlohmann::json& variations, const std::string& start) {
  double distance = 0;
  for (const EpisodeResult& result : trainer.best_results()) {
    distance += result.distance_m / double(trainer.best_results().size());
  }
  return {{"seed", seed},
          {"iterations_run", trainer.iteration()},
          {"found_at_iteration", trainer.best_iteration()},
          // Named by what they were measured on (the design kept: its validation postures and
          // confirmations at the judging step, or its training episodes).
          {trainer.validates() ? "validation_reward" : "training_reward", trainer.best_reward()},
          {trainer.validates() ? "validation_distance_m" : "training_distance_m", distance},
          {trainer.validates() ? "validation_episodes" : "training_episodes",
           trainer.best_results().size()},
          {"evaluations", trainer.optimizer().evaluations()},
          {"parameters", trainer.layout().size()},
          {"variations_document", variations},
          {"started_from", start}};
}

}  // namespace

nlohmann::json generation_log_json(const GenerationSummary& summary, double wall_s) {
  return {{"iteration", summary.iteration},
          {"best_distance_m", summary.best_distance_m},
          {"mean_distance_m", summary.mean_distance_m},
          {"median_distance_m", summary.median_distance_m},
          {"best_reward", summary.best_reward},
          {"mean_reward", summary.mean_reward},
          {"best_energy_penalty", summary.best_energy_penalty},
          {"best_negative_penalty", summary.best_negative_penalty},
          {"best_l1_penalty", summary.best_l1_penalty},
          {"best_pulley_ratio_penalty", summary.best_pulley_ratio_penalty},
          {"best_mean_motor_power_w", summary.best_mean_motor_power_w},
          {"best_success_rate", summary.best_success_rate},
          {"sigma", summary.sigma},
          {"evaluations", summary.evaluations},
          {"episode_count", summary.episodes},
          {"restarts", summary.restarts},
          {summary.best_ever_validated ? "best_ever_validation_reward"
                                       : "best_ever_training_reward",
           summary.best_ever_reward},
          {"best_ever_iteration", summary.best_ever_iteration},
          {"best_ever_meets_target", summary.best_ever_meets_target},
          {"optimizer_s", summary.optimizer_seconds},
          {"evaluation_s", summary.evaluation_seconds},
          {"validation_reward", summary.validation_reward},
          {"validation_distance_m", summary.validation_distance_m},
          {"validation_within_rated_torque", summary.validation_within_rated_torque},
          {"validation_meets_target", summary.validation_meets_target},
          {"confirmation_episodes", summary.confirmation_episodes},
          {"validation_s", summary.validation_seconds},
          {"wall_s", wall_s}};
}

TrainingRun TrainingRun::start(const std::filesystem::path& folder, const RunConfig& config,
                               const std::filesystem::path& model_path, std::uint64_t seed,
                               bool primary) {
  if (has_checkpoint(folder)) {
    throw InputError("'" + folder.string() + "' already holds a training run; continue it " +
                     "with --resume " + folder.string() + " or choose another --out");
  }
  if (!std::filesystem::is_regular_file(model_path)) {
    throw InputError("robot model '" + model_path.string() + "' does not exist");
  }
  TrainingRun run;
  run.primary_ = primary;
  run.folder_ = folder;
  run.config_ = config;
  run.model_path_ = std::filesystem::absolute(model_path).lexically_normal();
  run.model_sha256_ = sha256_file_hex(run.model_path_);
  run.seed_ = seed;
  std::string& variations = run.config_.train.variations;
  if (variations == "default") {
    throw std::logic_error("train.variations 'default' reached TrainingRun::start unresolved");
  }
  if (variations != "none") {
    variations = std::filesystem::absolute(variations).lexically_normal().string();
    run.variations_document_ = read_toml_config(variations, "variations file");
    run.variations_ = read_variations_document(run.variations_document_, variations);
  }
  std::string& start = run.config_.train.initial_design;
  if (start != "none") {
    start = std::filesystem::absolute(start).lexically_normal().string();
    run.start_document_ = read_json_file(start);
    const DesignFile file = read_design_document(run.start_document_, start);
    check_model_hash(file, run.model_sha256_);
    run.start_design_ = file.design;
  }
  if (primary) {
    std::error_code error;
    std::filesystem::create_directories(folder, error);
    if (error) throw InputError("cannot create '" + folder.string() + "': " + error.message());
    std::filesystem::remove(folder / kLogFileName, error);
  }
  return run;
}

bool TrainingRun::has_checkpoint(const std::filesystem::path& folder) {
  return std::filesystem::exists(folder / kCheckpointFileName);
}

TrainingRun TrainingRun::resume(const std::filesystem::path& folder, bool primary) {
  CheckpointFile checkpoint = read_checkpoint(folder / kCheckpointFileName);
  const std::string actual = sha256_file_hex(checkpoint.model_path);
  if (actual != checkpoint.model_sha256) {
    throw InputError("model '" + checkpoint.model_path.string() +
                     "' has changed since the run started (SHA-256 " + actual + ", was " +
                     checkpoint.model_sha256 + ")");
  }
  TrainingRun run;
  run.primary_ = primary;
  run.folder_ = folder;
  run.config_ = std::move(checkpoint.config);
  run.model_path_ = std::move(checkpoint.model_path);
  run.model_sha256_ = std::move(checkpoint.model_sha256);
  run.variations_document_ = std::move(checkpoint.variations);
  if (!run.variations_document_.is_null()) {
    run.variations_ = read_variations_document(
        run.variations_document_, (folder / kCheckpointFileName).string() + " (its copy of " +
                                      run.config_.train.variations + ")");
  }
  run.start_document_ = std::move(checkpoint.start_design);
  if (!run.start_document_.is_null()) {
    run.start_design_ = read_design_document(run.start_document_,
                                             folder / (std::string(kCheckpointFileName) +
                                                       " (its copy of the starting design)"))
                            .design;
  }
  run.seed_ = checkpoint.trainer.seed;
  run.wall_before_s_ = checkpoint.wall_s;
  run.checkpoint_ = std::move(checkpoint.trainer);
  const std::filesystem::path log = folder / kLogFileName;
  if (primary && std::filesystem::exists(log) &&
      long(std::filesystem::file_size(log)) > checkpoint.log_bytes) {
    std::filesystem::resize_file(log, std::uintmax_t(checkpoint.log_bytes));
  }
  return run;
}

Trainer TrainingRun::make_trainer(RunEvaluators& evaluators) const {
  if (checkpoint_) {
    return Trainer(config_, *checkpoint_, evaluators.training(), evaluators.validation(),
                   start_design());
  }
  return Trainer(config_, seed_, evaluators.training(), evaluators.validation(), start_design());
}

void TrainingRun::write_run_file(const Trainer& trainer, int processes) const {
  if (!primary_) return;
  write_file_atomically(
      folder_ / kRunFileName,
      nlohmann::json{{"seed", seed_},
                     {"model", model_path_.string()},
                     {"model_sha256", model_sha256_},
                     {"parameters", trainer.layout().size()},
                     {"population", trainer.optimizer().current().population_size()},
                     {"processes", processes},
                     {"config", run_config_to_json(config_)},
                     {"variations_document", variations_document_},
                     {"start_design", config_.train.initial_design}}
              .dump(2) +
          "\n");
}

// Writes the best design (also kept as history/best_design_iteration_NNNN.json, so that how a
// run progressed can be judged afterwards) and then the checkpoint.
void TrainingRun::save(const Trainer& trainer, double wall_s) const {
  if (!primary_) return;
  const std::filesystem::path log = folder_ / kLogFileName;
  const long log_bytes = std::filesystem::exists(log) ? long(std::filesystem::file_size(log)) : 0;
  const std::string name = std::string(controller_kind_name(config_.controller.kind)) + " " +
                           hidden_sizes_text(config_.controller.hidden_sizes) + ", trained";
  const std::string description = "Best candidate of `ep train` (seed " + std::to_string(seed_) +
                                  ") after " + std::to_string(trainer.iteration()) + " iterations.";
  std::filesystem::create_directories(folder_ / "history");
  char history_name[64];
  std::snprintf(history_name, sizeof history_name, "best_design_iteration_%04d.json",
                trainer.iteration());
  // The designs first: a checkpoint never refers to a best design that is not on disk.
  for (const std::filesystem::path& path :
       {folder_ / "history" / history_name, folder_ / kBestDesignFileName}) {
    write_design_file(path, trainer.best_design(), config_, model_path_, model_sha256_, name,
                      description,
                      training_metadata(seed_, trainer, variations_document_,
                                        config_.train.initial_design));
  }
  write_checkpoint(folder_ / kCheckpointFileName,
                   {config_, model_path_, model_sha256_, variations_document_, start_document_,
                    trainer.checkpoint(), log_bytes, wall_s});
}

bool TrainingRun::train(Trainer& trainer, CandidateEvaluator& evaluator,
                        const std::atomic<bool>& stop_requested,
                        const GenerationObserver& observer) {
  using Clock = std::chrono::steady_clock;
  std::ofstream log;
  if (primary_) {
    log.open(folder_ / kLogFileName, std::ios::app);
    if (!log) throw InputError("cannot write '" + (folder_ / kLogFileName).string() + "'");
  }
  const Clock::time_point start = Clock::now();
  auto wall_now = [&] {
    return wall_before_s_ + std::chrono::duration<double>(Clock::now() - start).count();
  };
  bool stop = false;
  while (!trainer.finished() && !stop) {
    const GenerationSummary summary = trainer.step();
    const double wall_s = wall_now();
    if (primary_) {
      log << generation_log_json(summary, wall_s).dump() << '\n';
      log.flush();
      if (observer) observer(summary, wall_s);
      if (summary.iteration % config_.train.checkpoint_every == 0) save(trainer, wall_s);
    }
    stop = evaluator.agree_to_stop(stop_requested);
  }
  wall_s_ = wall_now();
  save(trainer, wall_s_);
  return trainer.finished();
}

}  // namespace ep::train
