// Runs a sweep (sweep_plan.h) into one folder, resumably:
//   DIR/sweep.json                 the plan, the base config and the model's SHA-256
//   DIR/runs/NAME/                 each run's training folder (host/train/training_run.h)
//   DIR/runs/NAME/evaluation.json  its best design judged on unseen seeds on the model itself
//                                  at the judging step (as `ep eval`): the run is done
// Runs go one after another, each spreading its candidates over this process's threads and,
// under mpirun, over every rank (host/train/process_evaluator.h). Started again on the same
// folder, a sweep skips the runs that are done, resumes the one that was cut off from its last
// checkpoint, and goes on; a run judged otherwise by an older ep (at the training step) is
// judged again from its final checkpoint. Under MPI every rank must see the same folder.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "host/config/run_config.h"
#include "host/experiment/sweep_plan.h"
#include "host/train/trainer.h"

namespace ep::experiment {

inline constexpr const char* kSweepFileName = "sweep.json";
inline constexpr const char* kEvaluationFileName = "evaluation.json";
// A run's best design is judged on these initial-angle seeds, none of which any training run
// uses (training seeds come from generation_episode_seed), at the judging physics step
// (judging_step_config), as host/train/judge_run.sh judges a run's final design.
inline constexpr std::uint64_t kFirstEvaluationSeed = 1000;
inline constexpr int kEvaluationEpisodes = 10;

struct SweepSetup {
  SweepPlan plan;
  RunConfig base_config;
  std::filesystem::path model_path;
  std::string model_sha256;
};

// Opens the sweep in `folder`: writes sweep.json for a new folder, or checks that the folder's
// sweep is this one (same plan, config and model) and throws InputError naming what differs.
SweepSetup open_sweep(const std::filesystem::path& folder, const SweepPlan& plan,
                      const RunConfig& base_config, const std::filesystem::path& model_path,
                      bool primary);
// Reads the sweep.json of an existing sweep (InputError if missing or malformed).
SweepSetup read_sweep(const std::filesystem::path& folder);

// How a run of the sweep begins: from scratch, from its checkpoint, or (trained to the end by
// an ep that judged otherwise) from its final checkpoint only to be judged again.
enum class RunStart { new_run, resumed, judged_again };

struct SweepObserver {
  // Before each run: its index in plan.runs, and how it begins.
  std::function<void(std::size_t index, RunStart start)> run_started;
  std::function<void(const train::GenerationSummary& summary, double wall_s)> generation;
  // After each run's evaluation, with what was written to evaluation.json.
  std::function<void(std::size_t index, const nlohmann::json& evaluation)> run_finished;
};

struct SweepProgress {
  int runs_done = 0;     // including those done before this session
  int runs_skipped = 0;  // done before this session
  bool finished = false;
};

// Runs every run of the sweep that is not done. Stops after the current generation once every
// process agrees that `stop_requested` is set (the run can then be resumed).
SweepProgress run_sweep(const std::filesystem::path& folder, const SweepSetup& setup, int threads,
                        bool primary, const std::atomic<bool>& stop_requested,
                        const SweepObserver& observer);

}  // namespace ep::experiment
