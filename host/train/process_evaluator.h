// The candidate evaluator of this process: its worker threads and, when started by mpirun in
// an MPI build, the other ranks too. `ep train` and `ep sweep` both evaluate through it, so a
// run is the same run whether one process or N ranks do the work.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>

#include "host/config/run_config.h"
#include "host/sim/robot_model.h"
#include "host/train/population_evaluator.h"
#ifdef EP_HAVE_MPI
#include "host/train/mpi_evaluator.h"
#endif

namespace ep::train {

class ProcessEvaluator {
 public:
  // threads < 1: one per hardware thread. `robot` must outlive this object. With
  // `variations`, each episode runs on the robot its seed draws (PopulationEvaluator).
  ProcessEvaluator(const RobotModel& robot, const RunConfig& config, int threads,
                   const RobotVariations* variations = nullptr);

  CandidateEvaluator& get();
  int thread_count() const { return local_.thread_count(); }
  int process_count() const { return processes_; }

 private:
  PopulationEvaluator local_;
#ifdef EP_HAVE_MPI
  std::optional<MpiEvaluator> distributed_;
#endif
  int processes_ = 1;
};

// Both evaluators of a training run on one model file: training episodes at the config's
// physics step, and (when train.validation_episodes > 0) validation episodes on a second copy
// of the model at the finer step; with `variations`, both on drawn robots (the validation
// seeds, and with them their robots, are never training seeds).
class RunEvaluators {
 public:
  // Loads the model (InputError naming the problem); threads as for ProcessEvaluator.
  RunEvaluators(const std::filesystem::path& model_path, const RunConfig& config, int threads,
                const RobotVariations* variations = nullptr);

  CandidateEvaluator& training() { return training_->get(); }
  // nullptr when the config does not validate.
  CandidateEvaluator* validation() { return validation_ ? &validation_->get() : nullptr; }
  int thread_count() const { return training_->thread_count(); }
  int process_count() const { return training_->process_count(); }

 private:
  std::unique_ptr<RobotModel> robot_;
  std::unique_ptr<RobotModel> fine_robot_;
  std::unique_ptr<ProcessEvaluator> training_;
  std::unique_ptr<ProcessEvaluator> validation_;
};

// The config of validation episodes: the physics step divided by train.validation_step_divisor.
RunConfig validation_config(const RunConfig& config);

// Whether this process writes files and prints: true unless it is an MPI rank other than 0.
// Throws InputError when mpirun started a build without MPI (every rank would redo the run).
bool is_primary_process();

}  // namespace ep::train
