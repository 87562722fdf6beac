#include "host/train/checkpoint_file.h"

#include <cmath>
#include <fstream>
#include <limits>

#include "host/common/atomic_file.h"
#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "host/sim/episode_result_json.h"

namespace ep::train {
namespace {

using nlohmann::json;
constexpr int kCheckpointVersion = 1;

// JSON has no infinities; best-so-far values start at +-inf.
json real(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return value;
}
double real_from(const json& value) {
  if (value.is_string()) {
    if (value == "inf") return std::numeric_limits<double>::infinity();
    if (value == "-inf") return -std::numeric_limits<double>::infinity();
  }
  return value.get<double>();
}

json vector_json(const Eigen::VectorXd& vector) {
  return std::vector<double>(vector.data(), vector.data() + vector.size());
}
Eigen::VectorXd vector_from(const json& value) {
  const std::vector<double> values = value.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(values.data(), Eigen::Index(values.size()));
}
json matrix_json(const Eigen::MatrixXd& matrix) {
  std::vector<double> values(std::size_t(matrix.size()));
  Eigen::Map<Eigen::MatrixXd>(values.data(), matrix.rows(), matrix.cols()) = matrix;
  return {{"rows", matrix.rows()}, {"columns", matrix.cols()}, {"column_major", values}};
}
Eigen::MatrixXd matrix_from(const json& value) {
  const std::vector<double> values = value.at("column_major").get<std::vector<double>>();
  const Eigen::Index rows = value.at("rows").get<Eigen::Index>();
  const Eigen::Index columns = value.at("columns").get<Eigen::Index>();
  if (Eigen::Index(values.size()) != rows * columns)
    throw json::other_error::create(501, "matrix size", nullptr);
  return Eigen::Map<const Eigen::MatrixXd>(values.data(), rows, columns);
}

json cma_state_json(const optimize::CmaEsState& state) {
  return {{"dimension", state.dimension},
          {"population_size", state.population_size},
          {"covariance", state.covariance == optimize::CovarianceModel::full ? "full" : "diagonal"},
          {"mean", vector_json(state.mean)},
          {"sigma", state.sigma},
          {"covariance_matrix", matrix_json(state.covariance_matrix)},
          {"eigenvectors", matrix_json(state.eigenvectors)},
          {"axis_lengths", vector_json(state.axis_lengths)},
          {"evolution_path_c", vector_json(state.evolution_path_c)},
          {"evolution_path_sigma", vector_json(state.evolution_path_sigma)},
          {"generation", state.generation},
          {"eigen_generation", state.eigen_generation},
          {"evaluations", state.evaluations},
          {"best_x", vector_json(state.best_x)},
          {"best_fitness", real(state.best_fitness)},
          {"recent_best_fitness", state.recent_best_fitness},
          {"last_fitness", state.last_fitness},
          {"random",
           {{"uniform_state", state.random.uniform_state},
            {"has_spare", state.random.has_spare},
            {"spare", state.random.spare}}}};
}

optimize::CmaEsState cma_state_from(const json& value) {
  optimize::CmaEsState state;
  state.dimension = value.at("dimension").get<int>();
  state.population_size = value.at("population_size").get<int>();
  state.covariance = value.at("covariance") == "full" ? optimize::CovarianceModel::full
                                                      : optimize::CovarianceModel::diagonal;
  state.mean = vector_from(value.at("mean"));
  state.sigma = value.at("sigma").get<double>();
  state.covariance_matrix = matrix_from(value.at("covariance_matrix"));
  state.eigenvectors = matrix_from(value.at("eigenvectors"));
  state.axis_lengths = vector_from(value.at("axis_lengths"));
  state.evolution_path_c = vector_from(value.at("evolution_path_c"));
  state.evolution_path_sigma = vector_from(value.at("evolution_path_sigma"));
  state.generation = value.at("generation").get<int>();
  state.eigen_generation = value.at("eigen_generation").get<int>();
  state.evaluations = value.at("evaluations").get<long>();
  state.best_x = vector_from(value.at("best_x"));
  state.best_fitness = real_from(value.at("best_fitness"));
  state.recent_best_fitness = value.at("recent_best_fitness").get<std::vector<double>>();
  state.last_fitness = value.at("last_fitness").get<std::vector<double>>();
  const json& random = value.at("random");
  state.random = {random.at("uniform_state").get<std::uint64_t>(),
                  random.at("has_spare").get<bool>(), random.at("spare").get<double>()};
  const Eigen::Index n = state.dimension;
  if (state.mean.size() != n || state.covariance_matrix.rows() != n ||
      state.covariance_matrix.cols() != n || state.eigenvectors.rows() != n ||
      state.axis_lengths.size() != n || state.evolution_path_c.size() != n ||
      state.evolution_path_sigma.size() != n || state.best_x.size() != n) {
    throw json::other_error::create(501, "optimizer state sizes disagree", nullptr);
  }
  return state;
}

}  // namespace

json checkpoint_json(const CheckpointFile& checkpoint) {
  const TrainerCheckpoint& trainer = checkpoint.trainer;
  json best_results = json::array();
  for (const EpisodeResult& result : trainer.best_results) {
    best_results.push_back(episode_result_json(result));
  }
  return {{"format", "ep-train-checkpoint"},
          {"version", kCheckpointVersion},
          {"config", run_config_to_json(checkpoint.config)},
          {"model", checkpoint.model_path.string()},
          {"model_sha256", checkpoint.model_sha256},
          {"variations", checkpoint.variations},
          {"start_design", checkpoint.start_design},
          {"seed", trainer.seed},
          {"iteration", trainer.iteration},
          {"episodes", trainer.episodes},
          {"log_bytes", checkpoint.log_bytes},
          {"wall_s", checkpoint.wall_s},
          {"optimizer",
           {{"restarts", trainer.optimizer.restarts},
            {"evaluations_before", trainer.optimizer.evaluations_before},
            {"generations_before", trainer.optimizer.generations_before},
            {"best_x", vector_json(trainer.optimizer.best_x)},
            {"best_fitness", real(trainer.optimizer.best_fitness)},
            {"current", cma_state_json(trainer.optimizer.current)}}},
          {"best",
           {{"x", trainer.best_x},
            {"reward", real(trainer.best_reward)},
            {"iteration", trainer.best_iteration},
            {"results", best_results}}}};
}

CheckpointFile checkpoint_from_json(const json& value, const std::filesystem::path& path) {
  const std::string where = "checkpoint '" + path.string() + "'";
  try {
    if (value.at("format") != "ep-train-checkpoint") throw InputError(where + ": not a checkpoint");
    if (value.at("version") != kCheckpointVersion) {
      throw InputError(where + ": version " + value.at("version").dump() + ", this program reads " +
                       std::to_string(kCheckpointVersion));
    }
    CheckpointFile checkpoint;
    checkpoint.config = default_run_config();
    apply_config_json(checkpoint.config, value.at("config"), where + ": config");
    validate_run_config(checkpoint.config);
    checkpoint.model_path = value.at("model").get<std::string>();
    checkpoint.model_sha256 = value.at("model_sha256").get<std::string>();
    // Checkpoints from before training on variations trained on the model itself.
    checkpoint.start_design = value.value("start_design", json());
    if (value.contains("variations")) {
      checkpoint.variations = value.at("variations");
    } else {
      checkpoint.config.train.variations = "none";
    }
    checkpoint.log_bytes = value.at("log_bytes").get<long>();
    checkpoint.wall_s = value.at("wall_s").get<double>();
    TrainerCheckpoint& trainer = checkpoint.trainer;
    trainer.seed = value.at("seed").get<std::uint64_t>();
    trainer.iteration = value.at("iteration").get<int>();
    trainer.episodes = value.at("episodes").get<long>();
    const json& optimizer = value.at("optimizer");
    trainer.optimizer.restarts = optimizer.at("restarts").get<int>();
    trainer.optimizer.evaluations_before = optimizer.at("evaluations_before").get<long>();
    trainer.optimizer.generations_before = optimizer.at("generations_before").get<int>();
    trainer.optimizer.best_x = vector_from(optimizer.at("best_x"));
    trainer.optimizer.best_fitness = real_from(optimizer.at("best_fitness"));
    trainer.optimizer.current = cma_state_from(optimizer.at("current"));
    const json& best = value.at("best");
    trainer.best_x = best.at("x").get<std::vector<double>>();
    trainer.best_reward = real_from(best.at("reward"));
    trainer.best_iteration = best.at("iteration").get<int>();
    for (const json& result : best.at("results")) {
      trainer.best_results.push_back(episode_result_from_json(result, where + ": best.results"));
    }
    return checkpoint;
  } catch (const json::exception& error) {
    throw InputError(where + " is malformed: " + error.what());
  }
}

void write_checkpoint(const std::filesystem::path& path, const CheckpointFile& checkpoint) {
  write_file_atomically(path, checkpoint_json(checkpoint).dump() + "\n");
}

CheckpointFile read_checkpoint(const std::filesystem::path& path) {
  std::ifstream stream(path);
  if (!stream) throw InputError("checkpoint '" + path.string() + "' cannot be opened");
  const json value = json::parse(stream, nullptr, false);
  if (value.is_discarded())
    throw InputError("checkpoint '" + path.string() + "' is not valid JSON");
  return checkpoint_from_json(value, path);
}

}  // namespace ep::train
