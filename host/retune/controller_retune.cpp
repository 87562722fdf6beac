#include "host/retune/controller_retune.h"

#include <algorithm>

#include "host/common/input_error.h"
#include "host/common/number_text.h"
#include "host/config/settings.h"
#include "host/sim/episode_result_json.h"
#include "host/sim/episode_runner.h"
#include "host/train/population_evaluator.h"

namespace ep::retune {
namespace {

// The standing check: this many control steps (a second at 200 Hz) from this posture.
constexpr int kStandingControlSteps = 200;
constexpr std::uint64_t kStandingSeed = kFirstJudgingSeed;

}  // namespace

void require_built_springs(const DesignFile& file) {
  if (!file.design.body || file.config.episode.muscles != MuscleRealization::physical) {
    throw InputError(
        "ep retune re-tunes a design with built springs: an embodied design with "
        "physical muscles");
  }
}

void require_standing(const DesignFile& file, const RobotModel& robot, const RunConfig& config,
                      const RobotVariations& variations, const std::string& robot_name) {
  RunConfig standing = config;
  standing.episode.control_steps = std::min(config.episode.control_steps, kStandingControlSteps);
  EpisodeRunner runner(robot, standing);
  const BuiltRobot built = draw_robot(variations, robot, robot_seed(kStandingSeed));
  const EpisodeResult result = runner.run(file.design, kStandingSeed, nullptr, nullptr, &built);
  if (result.fell) {
    throw InputError(
        "on the robot of " + robot_name + " the design cannot stand: it falls after " +
        fixed_text(double(result.steps) * standing.episode.control_period_s, 2) +
        " s; check the measurements or the identification against the spec (muscles.csv), "
        "nothing was written");
  }
}

RunConfig retune_training_config(const RunConfig& config, const DesignFile& file,
                                 const std::filesystem::path& robot_file, int iterations,
                                 const std::vector<std::pair<std::string, std::string>>& settings) {
  RunConfig training = config;
  training.train.iterations = iterations;
  training.train.restarts = 0;
  training.train.stagnation_generations = 0;
  training.train.initial_sigma = 0.1;
  training.train.body = BodyTraining::fixed;
  training.train.initial_design = std::filesystem::absolute(file.path).lexically_normal().string();
  training.train.variations = std::filesystem::absolute(robot_file).lexically_normal().string();
  for (const auto& [key, text] : settings) apply_setting_text(training, key, text);
  validate_run_config(training);
  return training;
}

std::vector<BuiltRobot> judging_robots(const RobotVariations& variations, const RobotModel& robot) {
  std::vector<BuiltRobot> robots;
  for (int index = 0; index < kJudgingEpisodes; ++index) {
    robots.push_back(
        draw_robot(variations, robot, robot_seed(kFirstJudgingSeed + std::uint64_t(index))));
  }
  return robots;
}

Judgement judge(const Design& design, const RobotModel& robot, const RunConfig& config,
                const std::vector<BuiltRobot>& robots, int threads) {
  std::vector<std::uint64_t> seeds;
  for (int index = 0; index < kJudgingEpisodes; ++index) {
    seeds.push_back(kFirstJudgingSeed + std::uint64_t(index));
  }
  train::PopulationEvaluator evaluator(robot, config, threads);
  const std::vector<EpisodeResult> results = evaluator.evaluate_each_robot(design, robots, seeds);
  Judgement judgement{summarize_episodes(results, config.actuator), {}};
  for (const EpisodeResult& result : results) judgement.distances_m.push_back(result.distance_m);
  return judgement;
}

nlohmann::json judgement_json(const Judgement& judgement) {
  nlohmann::json json = episode_summary_json(judgement.summary);
  json["distances_m"] = judgement.distances_m;
  return json;
}

}  // namespace ep::retune
