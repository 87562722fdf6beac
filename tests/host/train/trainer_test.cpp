// The training loop (host/train/trainer.h): results independent of the thread count, and a
// checkpointed run that continues bit-identically, through the JSON checkpoint file too.
#include "host/train/trainer.h"

#include <cmath>
#include <cstring>
#include <set>

#include <gtest/gtest.h>

#include "host/config/settings.h"
#include "host/train/checkpoint_file.h"
#include "host/train/process_evaluator.h"
#include "tests/support/paths.h"
#include "tests/support/temporary_directory.h"

namespace ep::train {
namespace {

RunConfig small_config() {
  RunConfig config = default_run_config();
  config.episode.control_steps = 120;
  config.train.iterations = 8;
  config.train.episodes_per_candidate = 2;
  return config;
}

RobotModel load_robot(const RunConfig& config) {
  RobotModel robot = RobotModel::load(test::model_path());
  robot.set_physics_step_s(config.episode.physics_step_s);
  return robot;
}

struct RunOutcome {
  std::vector<double> best_x;
  double best_reward;
  Eigen::VectorXd mean;
  double sigma;
  std::vector<double> best_distances;  // per generation
};

RunOutcome run(const RunConfig& config, const RobotModel& robot, int threads) {
  PopulationEvaluator evaluator(robot, config, threads);
  Trainer trainer(config, 17, evaluator);
  RunOutcome outcome;
  while (!trainer.finished()) outcome.best_distances.push_back(trainer.step().best_distance_m);
  outcome.best_x = trainer.best_x();
  outcome.best_reward = trainer.best_reward();
  outcome.mean = trainer.optimizer().current().mean();
  outcome.sigma = trainer.optimizer().current().sigma();
  return outcome;
}

TEST(Trainer, ResultIsBitIdenticalWhateverTheThreadCount) {
  const RunConfig config = small_config();
  const RobotModel robot = load_robot(config);
  const RunOutcome one = run(config, robot, 1);
  const RunOutcome two = run(config, robot, 2);
  const RunOutcome five = run(config, robot, 5);
  EXPECT_EQ(one.best_x, two.best_x);
  EXPECT_EQ(one.best_x, five.best_x);
  EXPECT_EQ(one.best_distances, two.best_distances);
  EXPECT_EQ(one.best_distances, five.best_distances);
  EXPECT_TRUE(one.mean == five.mean);
  EXPECT_EQ(one.sigma, five.sigma);
  EXPECT_EQ(one.best_distances.size(), 8u);
}

TEST(Trainer, CheckpointThroughJsonContinuesBitIdentically) {
  const RunConfig config = small_config();
  const RobotModel robot = load_robot(config);
  const RunOutcome uninterrupted = run(config, robot, 2);

  test::TemporaryDirectory directory;
  const auto path = directory.path() / "checkpoint.json";
  {
    PopulationEvaluator evaluator(robot, config, 2);
    Trainer first(config, 17, evaluator);
    for (int generation = 0; generation < 3; ++generation) first.step();
    write_checkpoint(path, {config, test::model_path(), "0", first.checkpoint(), 0, 0.0});
  }
  const CheckpointFile checkpoint = read_checkpoint(path);
  PopulationEvaluator evaluator(robot, checkpoint.config, 2);
  Trainer resumed(checkpoint.config, checkpoint.trainer, evaluator);
  EXPECT_EQ(resumed.iteration(), 3);
  std::vector<double> later_distances;
  while (!resumed.finished()) later_distances.push_back(resumed.step().best_distance_m);
  EXPECT_EQ(resumed.best_x(), uninterrupted.best_x);
  EXPECT_EQ(resumed.best_reward(), uninterrupted.best_reward);
  EXPECT_TRUE(resumed.optimizer().current().mean() == uninterrupted.mean);
  EXPECT_EQ(std::vector<double>(uninterrupted.best_distances.begin() + 3,
                                uninterrupted.best_distances.end()),
            later_distances);
}

TEST(Trainer, GenerationSeedsDifferAcrossGenerationsAndEpisodes) {
  EXPECT_NE(generation_episode_seed(1, 0, 0), generation_episode_seed(1, 1, 0));
  EXPECT_NE(generation_episode_seed(1, 0, 0), generation_episode_seed(1, 0, 1));
  EXPECT_NE(generation_episode_seed(1, 0, 0), generation_episode_seed(2, 0, 0));
  EXPECT_EQ(generation_episode_seed(5, 3, 1), generation_episode_seed(5, 3, 1));
}

TEST(Trainer, ValidationSeedsAreNeverTrainingSeeds) {
  std::set<std::uint64_t> training;
  for (int generation = 0; generation < 2000; ++generation) {
    for (int episode = 0; episode < 4; ++episode) {
      training.insert(generation_episode_seed(3, generation, episode));
    }
  }
  std::set<std::uint64_t> validation;
  for (int episode = 0; episode < 100; ++episode) {
    validation.insert(validation_episode_seed(3, episode));
    EXPECT_EQ(training.count(validation_episode_seed(3, episode)), 0u) << episode;
  }
  EXPECT_EQ(validation.size(), 100u);
}

// With a validator the run's best design is chosen by its episodes on the held-out seeds at
// the finer step, those within rated torque first, and its recorded results are exactly those
// episodes.
void check_validated_selection(double rated_torque_nm, bool expect_feasible) {
  RunConfig config = small_config();
  config.actuator.rated_torque_nm.fill(rated_torque_nm);
  config.train.iterations = 4;
  config.train.validation_episodes = 3;
  config.train.validation_step_divisor = 5;
  const RobotModel robot = load_robot(config);
  const RunConfig fine = validation_config(config);
  EXPECT_DOUBLE_EQ(fine.episode.physics_step_s, config.episode.physics_step_s / 5);
  RobotModel fine_robot = RobotModel::load(test::model_path());
  fine_robot.set_physics_step_s(fine.episode.physics_step_s);
  PopulationEvaluator evaluator(robot, config, 2);
  PopulationEvaluator validator(fine_robot, fine, 2);
  Trainer trainer(config, 17, evaluator, &validator);
  double best_feasible = -1e300;
  double best_any = -1e300;
  while (!trainer.finished()) {
    const GenerationSummary summary = trainer.step();
    best_any = std::max(best_any, summary.validation_reward);
    if (summary.validation_within_rated_torque) {
      best_feasible = std::max(best_feasible, summary.validation_reward);
    }
  }
  ASSERT_EQ(trainer.best_results().size(), 3u);
  EXPECT_EQ(best_feasible > -1e300, expect_feasible);
  EXPECT_EQ(trainer.best_reward(), best_feasible > -1e300 ? best_feasible : best_any);
  const Design best = trainer.best_design();
  const std::vector<std::uint64_t> seeds = {validation_episode_seed(17, 0),
                                            validation_episode_seed(17, 1),
                                            validation_episode_seed(17, 2)};
  const std::vector<EpisodeResult> again =
      validator.evaluate(std::span<const Design>(&best, 1), seeds);
  double mean_reward = 0;
  for (std::size_t episode = 0; episode < 3; ++episode) {
    EXPECT_EQ(again[episode].distance_m, trainer.best_results()[episode].distance_m);
    EXPECT_EQ(again[episode].steps, trainer.best_results()[episode].steps);
    mean_reward += again[episode].reward / 3;
  }
  EXPECT_NEAR(mean_reward, trainer.best_reward(), 1e-12);
}

TEST(Trainer, ValidatedBestDesignIsTheBestWithinRatedTorque) {
  check_validated_selection(6.0, true);
}

// With a rated torque no candidate can keep to, the best validation reward decides.
TEST(Trainer, ValidatedBestDesignFallsBackToTheBestRewardWhenNoneIsWithinRatedTorque) {
  check_validated_selection(1e-3, false);
}

// The initial mean has no active force (the robot stands on its springs); within eight
// generations of 12.5 s episodes the search finds candidates that walk.
TEST(Trainer, SingleNeuronImprovesOnItsStartingDesign) {
  RunConfig config = small_config();
  config.episode.control_steps = 2500;
  config.train.iterations = 8;
  config.train.episodes_per_candidate = 1;
  const RobotModel robot = load_robot(config);
  const RunOutcome outcome = run(config, robot, 2);
  PopulationEvaluator evaluator(robot, config, 1);
  const ParameterLayout layout(config);
  const Eigen::VectorXd mean = layout.initial_mean();
  const Design start =
      layout.decode(std::span<const double>(mean.data(), std::size_t(mean.size())));
  const std::vector<std::uint64_t> seeds = {generation_episode_seed(17, 0, 0)};
  const double start_reward =
      evaluator.evaluate(std::span<const Design>(&start, 1), seeds)[0].reward;
  EXPECT_LT(std::abs(start_reward), 0.2);
  EXPECT_GT(outcome.best_reward, start_reward + 0.5);
}

}  // namespace
}  // namespace ep::train
