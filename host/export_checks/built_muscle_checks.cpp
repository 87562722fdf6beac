#include "host/export_checks/built_muscle_checks.h"

#include "host/common/input_error.h"
#include "host/sim/built_robot.h"
#include "host/sim/episode_summary.h"
#include "host/train/population_evaluator.h"

namespace ep {

void check_built_muscles(DesignExport& result, const DesignFile& file,
                         const RobotModel& judging_robot, const RunConfig& judging_config,
                         const BuiltMuscleCheckOptions& options,
                         const experiment::ToleranceProgress& progress) {
  if (!result.spec || judging_config.episode.muscles != MuscleRealization::physical) {
    throw InputError(
        "tolerances and linear springs are for built springs: export with "
        "--mode physical");
  }
  ManufacturingSpec& spec = *result.spec;
  if (options.tolerances) {
    RobotVariations variations = options.variations;
    variations.max_pulley_radius_mm = 1e3 * spec.limits.max_pulley_radius_m;
    experiment::ToleranceOptions tolerance = options.tolerance;
    tolerance.threads = options.threads;
    spec.tolerances = experiment::analyse_muscle_tolerances(
        file.design, judging_robot, judging_config, variations, tolerance, progress);
    for (MuscleSpec& muscle : spec.muscles) {
      muscle.tolerance = spec.tolerances->stated[std::size_t(muscle.row)];
    }
  }

  // The scaled design with each spec muscle's linear spring, in the same built units.
  BuiltRobot linear = nominal_robot(judging_robot);
  LegLinearSprings springs{};
  for (const MuscleSpec& muscle : spec.muscles) {
    if (!muscle.linear_fit) throw std::logic_error("a spec without walks has no linear springs");
    springs[std::size_t(muscle.leg)][std::size_t(muscle.row)] = *muscle.linear_fit;
  }
  linear.linear_springs = springs;
  train::PopulationEvaluator evaluator(judging_robot, judging_config, options.threads);
  const std::vector<EpisodeResult> episodes = evaluator.evaluate_on_robots(
      result.robot_design, std::span(&linear, 1), options.linear_fit_seeds);
  const EpisodeSummary summary = summarize_episodes(episodes, judging_config.actuator);
  spec.linear_fit_walk =
      LinearFitWalk{int(episodes.size()), judging_config.episode.physics_step_s,
                    summary.success_rate, summary.mean_distance_m, summary.min_distance_m};
  if (progress) progress("linear springs", long(episodes.size()));
}

}  // namespace ep
