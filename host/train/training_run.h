// A training run and its folder: how `ep train` and each run of `ep sweep` start, continue and
// record a co-design run.
//
// Folder contents (only the primary process writes):
//   run.json                      seed, model and its SHA-256, parameter count, full config,
//                                 the variations file's contents (train.variations)
//   log.jsonl                     one JSON object per generation (GenerationSummary + wall_s)
//   checkpoint.json               everything --resume needs, every train.checkpoint_every gens
//   best_design.json              the best design so far (a design file for `ep eval`)
//   history/best_design_iteration_NNNN.json   the best design at each checkpoint
// Every file is written atomically, so a run killed at any moment can be resumed.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "host/config/run_config.h"
#include "host/config/variations_file.h"
#include "host/design/design.h"
#include "host/train/process_evaluator.h"
#include "host/train/trainer.h"

namespace ep::train {

inline constexpr const char* kRunFileName = "run.json";
inline constexpr const char* kLogFileName = "log.jsonl";
inline constexpr const char* kCheckpointFileName = "checkpoint.json";
inline constexpr const char* kBestDesignFileName = "best_design.json";

// The JSONL log line of one generation.
nlohmann::json generation_log_json(const GenerationSummary& summary, double wall_s);

class TrainingRun {
 public:
  // A new run in `folder` (created if missing), on the robots config.train.variations names:
  // "none" or a variations file ("default" must have been replaced by the shipped file's path),
  // from config.train.initial_design ("none" or a design file for the same model).
  // Throws InputError if the folder already holds a run with a checkpoint, or if the model or
  // the variations file cannot be read.
  static TrainingRun start(const std::filesystem::path& folder, const RunConfig& config,
                           const std::filesystem::path& model_path, std::uint64_t seed,
                           bool primary);
  // The stopped run in `folder`, from its checkpoint. Throws InputError if the checkpoint is
  // missing or malformed or the model changed since. Drops log lines of generations after the
  // checkpoint, which the resumed run redoes.
  static TrainingRun resume(const std::filesystem::path& folder, bool primary);
  // Whether `folder` holds a run that can be resumed.
  static bool has_checkpoint(const std::filesystem::path& folder);

  const RunConfig& config() const { return config_; }
  const std::filesystem::path& folder() const { return folder_; }
  const std::filesystem::path& model_path() const { return model_path_; }
  const std::string& model_sha256() const { return model_sha256_; }
  std::uint64_t seed() const { return seed_; }
  // The design the search starts from (train.initial_design); nullptr: the layout's mean.
  const Design* start_design() const { return start_design_ ? &*start_design_ : nullptr; }
  // The robots training episodes run on; nullptr: the model itself.
  const RobotVariations* variations() const { return variations_ ? &*variations_ : nullptr; }
  bool resumed() const { return checkpoint_.has_value(); }
  double wall_before_s() const { return wall_before_s_; }

  // The trainer for this run: fresh, or continuing the checkpoint.
  Trainer make_trainer(RunEvaluators& evaluators) const;

  // Writes run.json for a fresh run (`processes`: MPI ranks taking part).
  void write_run_file(const Trainer& trainer, int processes) const;

  // Called after every generation on the primary process with the summary, the run's wall
  // time so far and the wall time this session has spent.
  using GenerationObserver = std::function<void(const GenerationSummary&, double wall_s)>;

  // Runs generations until the trainer is finished or every process agrees to stop (when
  // `stop_requested` is set), logging each and saving at every checkpoint and at the end.
  // Returns whether the run is finished (false: it stopped early and can be resumed).
  bool train(Trainer& trainer, CandidateEvaluator& evaluator,
             const std::atomic<bool>& stop_requested, const GenerationObserver& observer);

  // Wall time of the run when it stopped or finished, set by train().
  double wall_s() const { return wall_s_; }

 private:
  TrainingRun() = default;
  void save(const Trainer& trainer, double wall_s) const;

  bool primary_ = true;
  std::filesystem::path folder_;
  RunConfig config_;
  std::filesystem::path model_path_;
  std::string model_sha256_;
  nlohmann::json variations_document_;  // null: the model itself
  std::optional<RobotVariations> variations_;
  nlohmann::json start_document_;  // the design file started from; null: none
  std::optional<Design> start_design_;
  std::uint64_t seed_ = 0;
  std::optional<TrainerCheckpoint> checkpoint_;
  double wall_before_s_ = 0;
  double wall_s_ = 0;
};

}  // namespace ep::train
