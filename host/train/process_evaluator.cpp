#include "host/train/process_evaluator.h"

#include "host/common/input_error.h"
#include "host/train/mpi_session.h"

namespace ep::train {

ProcessEvaluator::ProcessEvaluator(const RobotModel& robot, const RunConfig& config, int threads,
                                   const RobotVariations* variations)
    : local_(robot, config, threads, variations) {
#ifdef EP_HAVE_MPI
  const MpiSession* session = current_mpi_session();
  if (session && session->active() && session->size() > 1) {
    distributed_.emplace(local_, session->rank(), session->size());
    processes_ = session->size();
  }
#endif
}

CandidateEvaluator& ProcessEvaluator::get() {
#ifdef EP_HAVE_MPI
  if (distributed_) return *distributed_;
#endif
  return local_;
}

RunConfig validation_config(const RunConfig& config) {
  RunConfig fine = config;
  fine.episode.physics_step_s =
      config.episode.physics_step_s / config.train.validation_step_divisor;
  return fine;
}

RunEvaluators::RunEvaluators(const std::filesystem::path& model_path, const RunConfig& config,
                             int threads, const RobotVariations* variations)
    : robot_(std::make_unique<RobotModel>(RobotModel::load(model_path, config))) {
  training_ = std::make_unique<ProcessEvaluator>(*robot_, config, threads, variations);
  if (config.train.validation_episodes > 0) {
    const RunConfig fine = validation_config(config);
    fine_robot_ = std::make_unique<RobotModel>(RobotModel::load(model_path, fine));
    validation_ = std::make_unique<ProcessEvaluator>(*fine_robot_, fine, threads, variations);
  }
}

bool is_primary_process() {
  if (launched_by_mpi_launcher() && !mpi_available()) {
    throw InputError(
        "ep was started by an MPI launcher but built without MPI; install "
        "libopenmpi-dev and rebuild, or run ep without mpirun");
  }
  const MpiSession* session = current_mpi_session();
  return !session || !session->active() || session->rank() == 0;
}

}  // namespace ep::train
