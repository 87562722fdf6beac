#include "host/experiment/sweep_runner.h"

#include "host/common/atomic_file.h"
#include "host/common/file_hash.h"
#include "host/common/input_error.h"
#include "host/common/json_file.h"
#include "host/config/settings.h"
#include "host/sim/episode_summary.h"
#include "host/train/process_evaluator.h"
#include "host/train/training_run.h"

namespace ep::experiment {
namespace {

nlohmann::json sweep_json(const SweepSetup& setup) {
  return {{"format", "ep-sweep"},
          {"version", 1},
          {"plan", sweep_plan_json(setup.plan)},
          {"model", setup.model_path.string()},
          {"model_sha256", setup.model_sha256},
          {"config", run_config_to_json(setup.base_config)}};
}

// Judges the run's best design as `ep eval` and host/train/judge_run.sh do: on the model itself
// (not on drawn robots, whatever the run trained on) at the judging step, on the unseen
// evaluation seeds, through this process's threads and MPI ranks.
nlohmann::json judge_run(const PlannedRun& planned, const train::Trainer& trainer,
                         const train::TrainingRun& run, const std::filesystem::path& model_path,
                         int threads) {
  const RunConfig judging = judging_step_config(run.config());
  const RobotModel robot = RobotModel::load(model_path, judging);
  train::ProcessEvaluator evaluator(robot, judging, threads);
  std::vector<std::uint64_t> seeds;
  for (int index = 0; index < kEvaluationEpisodes; ++index) {
    seeds.push_back(kFirstEvaluationSeed + std::uint64_t(index));
  }
  const Design design = trainer.best_design();
  const std::vector<EpisodeResult> results =
      evaluator.get().evaluate(std::span<const Design>(&design, 1), seeds);
  nlohmann::json distances = nlohmann::json::array();
  for (const EpisodeResult& result : results) distances.push_back(result.distance_m);
  nlohmann::json evaluation = {{"name", planned.name},
                               {"group", planned.group},
                               {"seed", planned.seed},
                               {"first_evaluation_seed", kFirstEvaluationSeed},
                               {"episode_count", kEvaluationEpisodes},
                               {"judged_on", "model"},
                               {"physics_step_s", judging.episode.physics_step_s},
                               {"iterations_run", trainer.iteration()},
                               {"best_found_at_iteration", trainer.best_iteration()},
                               {"parameters", trainer.layout().size()},
                               {"training_wall_s", run.wall_s()},
                               {"distances_m", distances}};
  evaluation.update(episode_summary_json(summarize_episodes(results, judging.actuator)));
  return evaluation;
}

// Whether the run's evaluation.json exists and was judged as judge_run judges now. Sweeps
// before this judged at the training step (on drawn robots when the run trained on them);
// their runs are judged again.
bool judged(const std::filesystem::path& run_folder, const RunConfig& run_config) {
  const std::filesystem::path path = run_folder / kEvaluationFileName;
  if (!std::filesystem::exists(path)) return false;
  const nlohmann::json evaluation = read_json_file(path);
  // Evaluations written before "judged_on" named it "robot".
  return evaluation.value("judged_on", evaluation.value("robot", "")) == "model" &&
         evaluation.value("physics_step_s", 0.0) ==
             judging_step_config(run_config).episode.physics_step_s;
}

}  // namespace

SweepSetup open_sweep(const std::filesystem::path& folder, const SweepPlan& plan,
                      const RunConfig& base_config, const std::filesystem::path& model_path,
                      bool primary) {
  SweepSetup setup{plan, base_config, std::filesystem::absolute(model_path).lexically_normal(),
                   sha256_file_hex(model_path)};
  if (std::filesystem::exists(folder / kSweepFileName)) {
    const SweepSetup existing = read_sweep(folder);
    const std::string where = "'" + folder.string() + "' holds another sweep: ";
    if (sweep_plan_json(existing.plan) != sweep_plan_json(plan)) {
      throw InputError(where + "experiment " +
                       std::string(experiment_letter(existing.plan.experiment)) + ", protocol " +
                       std::string(protocol_name(existing.plan.protocol)) + ", " +
                       std::to_string(existing.plan.seeds) + " seeds x " +
                       std::to_string(existing.plan.iterations) +
                       " iterations; continue it with the same options or choose another --out");
    }
    if (run_config_to_json(existing.base_config) != run_config_to_json(base_config)) {
      throw InputError(where + "its settings differ from these (see its sweep.json)");
    }
    if (existing.model_sha256 != setup.model_sha256) {
      throw InputError(where + "it was run on a model with SHA-256 " + existing.model_sha256 +
                       ", this one has " + setup.model_sha256);
    }
    return existing;
  }
  if (primary) {
    std::error_code error;
    std::filesystem::create_directories(folder / "runs", error);
    if (error) throw InputError("cannot create '" + folder.string() + "': " + error.message());
    write_file_atomically(folder / kSweepFileName, sweep_json(setup).dump(2) + "\n");
  }
  return setup;
}

SweepSetup read_sweep(const std::filesystem::path& folder) {
  const std::filesystem::path path = folder / kSweepFileName;
  if (!std::filesystem::exists(path)) {
    throw InputError("'" + folder.string() + "' is not a sweep folder (it has no sweep.json)");
  }
  const nlohmann::json json = read_json_file(path);
  const std::string where = "'" + path.string() + "'";
  if (!json.is_object() || json.value("format", "") != "ep-sweep") {
    throw InputError(where + " is not an ep sweep description");
  }
  if (json.value("version", 0) != 1) {
    throw InputError(where + " has sweep format version " +
                     json.value("version", nlohmann::json()).dump() + "; this ep reads version 1");
  }
  try {
    SweepSetup setup{sweep_plan_from_json(json.at("plan"), where), default_run_config(),
                     json.at("model").get<std::string>(),
                     json.at("model_sha256").get<std::string>()};
    // Sweeps from before training on variations trained on the model itself.
    const nlohmann::json& config = json.at("config");
    if (!config.contains("train") || !config.at("train").contains("variations")) {
      setup.base_config.train.variations = "none";
    }
    apply_config_json(setup.base_config, json.at("config"), where);
    return setup;
  } catch (const nlohmann::json::exception& error) {
    throw InputError(where + ": " + error.what());
  }
}

SweepProgress run_sweep(const std::filesystem::path& folder, const SweepSetup& setup, int threads,
                        bool primary, const std::atomic<bool>& stop_requested,
                        const SweepObserver& observer) {
  SweepProgress progress;
  if (sha256_file_hex(setup.model_path) != setup.model_sha256) {
    throw InputError("model '" + setup.model_path.string() +
                     "' has changed since the sweep started");
  }
  for (std::size_t index = 0; index < setup.plan.runs.size(); ++index) {
    const PlannedRun& planned = setup.plan.runs[index];
    const std::filesystem::path run_folder = folder / "runs" / planned.name;
    const RunConfig run_config = planned_run_config(setup.plan, planned, setup.base_config);
    if (judged(run_folder, run_config)) {
      ++progress.runs_done;
      ++progress.runs_skipped;
      continue;
    }
    const bool resumed = train::TrainingRun::has_checkpoint(run_folder);
    const RunStart start = !resumed ? RunStart::new_run
                           : std::filesystem::exists(run_folder / kEvaluationFileName)
                               ? RunStart::judged_again
                               : RunStart::resumed;
    train::TrainingRun run =
        resumed ? train::TrainingRun::resume(run_folder, primary)
                : train::TrainingRun::start(run_folder, run_config, setup.model_path, planned.seed,
                                            primary);
    train::RunEvaluators evaluator(setup.model_path, run.config(), threads, run.variations());
    train::Trainer trainer = run.make_trainer(evaluator);
    if (!resumed) run.write_run_file(trainer, evaluator.process_count());
    if (primary && observer.run_started) observer.run_started(index, start);
    if (!run.train(trainer, evaluator.training(), stop_requested, observer.generation))
      return progress;
    const nlohmann::json evaluation = judge_run(planned, trainer, run, setup.model_path, threads);
    if (primary) {
      write_file_atomically(run_folder / kEvaluationFileName, evaluation.dump(2) + "\n");
      if (observer.run_finished) observer.run_finished(index, evaluation);
    }
    ++progress.runs_done;
  }
  progress.finished = true;
  return progress;
}

}  // namespace ep::experiment
