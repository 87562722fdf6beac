// The designs shipped in models/designs: they load, match the shipped model, and the trained
// single-neuron designs still meet the walking target on the model (more than 15 m on each
// of 10 unseen seeds at a 5x finer physics step, every joint within its rated RMS torque): the
// shipped one, refined on robots drawn from models/variations/default.toml, and the nominal one
// it was refined from. A change to the model or the simulation that breaks this needs the
// designs retrained (the commands are in each file's description).
#include <gtest/gtest.h>

#include "host/common/file_hash.h"
#include "host/design/design_file.h"
#include "host/sim/episode_summary.h"
#include "host/sim/robot_model.h"
#include "host/train/population_evaluator.h"
#include "tests/support/paths.h"

namespace ep {
namespace {

class ShippedDesigns : public ::testing::TestWithParam<const char*> {
 protected:
  DesignFile load() const {
    return load_design_file(test::source_dir() / "models" / "designs" / GetParam());
  }
};

TEST_P(ShippedDesigns, NamesTheShippedModelsHashAndCanBeBuilt) {
  const DesignFile file = load();
  EXPECT_NO_THROW(check_model_hash(file, sha256_file_hex(file.model_path)));
  EXPECT_EQ(file.design.controller.hidden_sizes(), std::vector<int>{1});
  ASSERT_TRUE(file.design.body.has_value());
  // Trained with hard constraints: every pulley radius and spring can be made.
  for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
    EXPECT_TRUE(body::muscle_buildable(*file.design.body, muscle)) << muscle;
  }
}

TEST_P(ShippedDesigns, WalksOnUnseenSeedsAtAFinerStepWithinRatedTorque) {
  const DesignFile file = load();
  RunConfig config = file.config;
  config.episode.physics_step_s /= 5.0;
  RobotModel robot = RobotModel::load(file.model_path, config);
  train::PopulationEvaluator evaluator(robot, config, 0);
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t seed = 1000; seed < 1010; ++seed) seeds.push_back(seed);
  const std::vector<EpisodeResult> results =
      evaluator.evaluate(std::span<const Design>(&file.design, 1), seeds);
  const EpisodeSummary summary = summarize_episodes(results, config.actuator);
  EXPECT_GT(summary.min_distance_m, 15.0);
  EXPECT_EQ(summary.success_rate, 1.0);
  EXPECT_TRUE(summary.within_rated_torque);
}

INSTANTIATE_TEST_SUITE_P(TrainedSingleNeurons, ShippedDesigns,
                         ::testing::Values("trained_single_neuron.json",
                                           "nominal_single_neuron.json"));

}  // namespace
}  // namespace ep
