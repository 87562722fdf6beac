// Checkpoint files (host/train/checkpoint_file.h): exact round trips and clear errors.
#include "host/train/checkpoint_file.h"

#include <limits>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "tests/support/temporary_directory.h"

namespace ep::train {
namespace {

CheckpointFile sample_checkpoint() {
  CheckpointFile checkpoint;
  checkpoint.config = default_run_config();
  checkpoint.config.train.iterations = 33;
  checkpoint.model_path = "/models/robot.xml";
  checkpoint.model_sha256 = std::string(64, 'a');
  checkpoint.log_bytes = 1234;
  checkpoint.wall_s = 5.5;
  optimize::CmaEs optimizer(Eigen::VectorXd::Constant(3, 0.1), 0.3, {}, 11);
  std::vector<double> fitness(std::size_t(optimizer.population_size()));
  for (int generation = 0; generation < 4; ++generation) {
    const Eigen::MatrixXd& candidates = optimizer.ask();
    for (int k = 0; k < candidates.cols(); ++k)
      fitness[std::size_t(k)] = candidates.col(k).norm() / 3.0;
    optimizer.tell(fitness);
  }
  checkpoint.trainer.seed = 0xFFFFFFFFFFFFFFFFull;  // the whole uint64 range survives JSON
  checkpoint.trainer.iteration = 4;
  checkpoint.trainer.episodes = 99;
  checkpoint.trainer.optimizer = {1,
                                  40,
                                  4,
                                  Eigen::VectorXd::Constant(3, 1.0 / 3.0),
                                  std::numeric_limits<double>::infinity(),
                                  optimizer.state()};
  checkpoint.trainer.best_x = {0.1, 1.0 / 3.0, -2e-300};
  checkpoint.trainer.best_reward = -std::numeric_limits<double>::infinity();
  checkpoint.trainer.best_iteration = 2;
  EpisodeResult result;
  result.distance_m = 1.0 / 7.0;
  result.steps = 12;
  result.rms_motor_torque_nm = {1, 2, 3, 4, 5, 6.0000000001};
  checkpoint.trainer.best_results = {result};
  return checkpoint;
}

TEST(CheckpointFile, RoundTripsEveryValueExactly) {
  test::TemporaryDirectory directory;
  const CheckpointFile original = sample_checkpoint();
  write_checkpoint(directory.path() / "c.json", original);
  const CheckpointFile read = read_checkpoint(directory.path() / "c.json");
  EXPECT_EQ(checkpoint_json(read), checkpoint_json(original));
  EXPECT_EQ(read.trainer.seed, original.trainer.seed);
  EXPECT_EQ(read.trainer.best_x, original.trainer.best_x);
  EXPECT_TRUE(std::isinf(read.trainer.best_reward));
  EXPECT_TRUE(read.trainer.optimizer.current.covariance_matrix ==
              original.trainer.optimizer.current.covariance_matrix);
  EXPECT_EQ(read.trainer.optimizer.current.random.uniform_state,
            original.trainer.optimizer.current.random.uniform_state);
  EXPECT_EQ(read.config.train.iterations, 33);
}

TEST(CheckpointFile, MalformedOrForeignFilesAreInputErrors) {
  test::TemporaryDirectory directory;
  EXPECT_THROW(read_checkpoint(directory.path() / "missing.json"), InputError);
  EXPECT_THROW(read_checkpoint(directory.write("a.json", "{not json")), InputError);
  EXPECT_THROW(read_checkpoint(directory.write("b.json", "{\"format\": \"ep-design\"}")),
               InputError);
  nlohmann::json truncated = checkpoint_json(sample_checkpoint());
  truncated["optimizer"]["current"]["mean"] = {1.0};  // wrong dimension
  EXPECT_THROW(read_checkpoint(directory.write("c.json", truncated.dump())), InputError);
  nlohmann::json future = checkpoint_json(sample_checkpoint());
  future["version"] = 2;
  EXPECT_THROW(read_checkpoint(directory.write("d.json", future.dump())), InputError);
}

}  // namespace
}  // namespace ep::train
