// Muscle tolerances (host/experiment/muscle_tolerances.h): each muscle's tolerance is the
// largest ladder value the design walks at with that muscle off by + and by -, the joint check
// draws every muscle within its tolerance on robots as modelled, the cost of the tolerances is
// measured on robots drawn from the variations file, and the analysis stops tightening when
// exact muscles fail too.
#include "host/experiment/muscle_tolerances.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/common/random.h"
#include "host/design/design_file.h"
#include "host/sim/design_model.h"
#include "host/sim/episode_summary.h"
#include "host/train/population_evaluator.h"
#include "tests/support/paths.h"
#include "tests/support/short_walk.h"

namespace ep::experiment {
namespace {

class MuscleTolerancesTest : public test::ShortWalkTest {
 protected:
  static ToleranceOptions small() {
    ToleranceOptions options;
    options.postures = 2;
    options.robots = 6;
    options.max_tightenings = 2;
    options.threads = 2;
    return options;
  }
};

TEST_F(MuscleTolerancesTest, DrawsEveryMuscleWithinItsToleranceAndLeavesTheRestAsItIs) {
  const RobotVariations variations = read_variations_file(test::default_variations_path());
  Random random(11);
  for (int trial = 0; trial < 50; ++trial) {
    LegTolerances tolerances{};
    for (MuscleTolerance& muscle : tolerances) {
      muscle = {random.uniform(0, 20), random.uniform(0, 3), random.uniform(0, 0.5)};
    }
    const BuiltRobot drawn = draw_robot(variations, robot(), 100 + std::uint64_t(trial));
    BuiltRobot robot = drawn;
    draw_muscles_within(robot, tolerances, std::uint64_t(trial));
    BuiltRobot again = drawn;
    draw_muscles_within(again, tolerances, std::uint64_t(trial));
    EXPECT_EQ(robot.spring_rate_percent, again.spring_rate_percent);
    EXPECT_EQ(robot.pulley_radius_mm, again.pulley_radius_mm);
    for (std::size_t leg = 0; leg < 2; ++leg) {
      for (std::size_t row = 0; row < tolerances.size(); ++row) {
        EXPECT_LE(std::abs(robot.spring_rate_percent[leg][row]),
                  tolerances[row].spring_rate_percent);
        EXPECT_LE(std::abs(robot.natural_length_mm[leg][row]), tolerances[row].natural_length_mm);
        for (double radius : robot.pulley_radius_mm[leg][row]) {
          EXPECT_LE(std::abs(radius), tolerances[row].pulley_radius_mm);
        }
      }
    }
    EXPECT_EQ(robot.ground_friction, drawn.ground_friction);
    EXPECT_EQ(robot.motor_torque_scale, drawn.motor_torque_scale);
    EXPECT_EQ(robot.latency_periods, drawn.latency_periods);
    EXPECT_EQ(robot.link_mass_scale, drawn.link_mass_scale);
  }
}

// The result checked against episodes run here: at +-tolerance every posture walks, and at the
// ladder's next value (when there is one) some posture fails at one of the two signs.
TEST_F(MuscleTolerancesTest, EachToleranceIsTheLargestLadderValueThatWalksAtBothSigns) {
  const RobotVariations variations = read_variations_file(test::default_variations_path());
  const ToleranceResult result =
      analyse_muscle_tolerances(file().design, robot(), file().config, variations, small());
  train::PopulationEvaluator evaluator(robot(), file().config, 2);
  const std::vector<std::uint64_t> postures = {1000, 1001};
  BuiltRobot base = nominal_robot(robot());
  base.quantize_sensing = variations.quantize_sensing;
  base.max_pulley_radius_mm = variations.max_pulley_radius_mm;
  auto walks = [&](std::size_t row, double rate, double length) {
    std::vector<BuiltRobot> robots = {base, base};
    for (std::size_t leg = 0; leg < 2; ++leg) {
      robots[0].spring_rate_percent[leg][row] = rate;
      robots[0].natural_length_mm[leg][row] = length;
      robots[1].spring_rate_percent[leg][row] = -rate;
      robots[1].natural_length_mm[leg][row] = -length;
    }
    return summarize_episodes(evaluator.evaluate_on_robots(file().design, robots, postures),
                              file().config.actuator)
        .all_succeeded;
  };
  const std::vector<double> rates = spring_rate_ladder_percent();
  const std::vector<double> lengths = natural_length_ladder_mm();
  int below_the_top = 0;
  for (std::size_t row = 0; row < result.swept.size(); ++row) {
    const double rate = result.swept[row].spring_rate_percent;
    const double length = result.swept[row].natural_length_mm;
    if (rate > 0) {
      EXPECT_TRUE(walks(row, rate, 0.0)) << row;
    }
    if (length > 0) {
      EXPECT_TRUE(walks(row, 0.0, length)) << row;
    }
    const auto next_rate = std::upper_bound(rates.begin(), rates.end(), rate);
    if (next_rate != rates.end()) {
      ++below_the_top;
      EXPECT_FALSE(walks(row, *next_rate, 0.0)) << row;
    }
    const auto next_length = std::upper_bound(lengths.begin(), lengths.end(), length);
    if (next_length != lengths.end()) {
      ++below_the_top;
      EXPECT_FALSE(walks(row, 0.0, *next_length)) << row;
    }
  }
  EXPECT_GT(below_the_top, 0) << "every muscle at the ladder's top: the sweep's edge untested";
  ASSERT_FALSE(result.checks.empty());
  EXPECT_EQ(result.checks.front().factor, 1.0);
  EXPECT_EQ(result.postures, 2);
  EXPECT_EQ(result.robots, 6);

  // The joint checks and their cost, run here again: the check on robots as modelled (each
  // its own posture, its muscles within the tolerances), the cost on robots drawn from the
  // variations file with exact muscles and with muscles within the stated tolerances.
  std::vector<std::uint64_t> seeds;
  for (int index = 0; index < result.robots; ++index) seeds.push_back(5000 + std::uint64_t(index));
  const auto success = [&](bool drawn_rest, double factor) {
    std::vector<BuiltRobot> robots;
    for (const std::uint64_t seed : seeds) {
      BuiltRobot built = drawn_rest ? draw_robot(variations, robot(), robot_seed(seed)) : base;
      LegTolerances tolerances = result.swept;
      for (MuscleTolerance& muscle : tolerances) {
        muscle = {muscle.spring_rate_percent * factor, muscle.natural_length_mm * factor,
                  muscle.pulley_radius_mm * factor};
      }
      draw_muscles_within(built, tolerances, robot_seed(seed));
      robots.push_back(built);
    }
    return summarize_episodes(evaluator.evaluate_each_robot(file().design, robots, seeds),
                              file().config.actuator)
        .success_rate;
  };
  const ToleranceCheck& last = result.checks.back();
  EXPECT_EQ(success(false, last.factor), last.success_rate);
  EXPECT_EQ(success(true, 0.0), result.drawn_exact_muscles.success_rate);
  EXPECT_EQ(result.drawn_exact_muscles.factor, 0.0);
  EXPECT_EQ(success(true, last.factor), result.drawn_stated_tolerances.success_rate);
  EXPECT_EQ(result.drawn_stated_tolerances.factor, last.factor);
}

TEST_F(MuscleTolerancesTest, StopsWhenExactMusclesFailOnTheRobotAsModelled) {
  DesignFile unreachable = file();
  unreachable.config.reward.success_distance_m = 1000.0;  // nothing walks that far
  const RobotVariations variations;
  const ToleranceResult result = analyse_muscle_tolerances(
      unreachable.design, robot(), unreachable.config, variations, small());
  ASSERT_EQ(result.checks.size(), 2u);
  EXPECT_EQ(result.checks[0].factor, 1.0);
  EXPECT_EQ(result.checks[1].factor, 0.0);
  EXPECT_EQ(result.checks[1].success_rate, 0.0);
  EXPECT_FALSE(result.met);
  for (std::size_t row = 0; row < result.swept.size(); ++row) {
    EXPECT_EQ(result.stated[row].spring_rate_percent, result.swept[row].spring_rate_percent);
  }
}

TEST_F(MuscleTolerancesTest, MeetsTheCheckAtOnceWhenEveryRobotWalks) {
  DesignFile lenient = file();
  lenient.config.reward.success_distance_m = -100.0;  // any unfallen episode succeeds
  lenient.config.episode.control_steps = 40;
  const RobotVariations nominal =
      read_variations_file(test::source_dir() / "models" / "variations" / "nominal.toml");
  const ToleranceResult result =
      analyse_muscle_tolerances(lenient.design, robot(), lenient.config, nominal, small());
  ASSERT_EQ(result.checks.size(), 1u);
  EXPECT_TRUE(result.met);
  EXPECT_EQ(result.checks[0].success_rate, 1.0);
  EXPECT_EQ(result.stated[0].spring_rate_percent, spring_rate_ladder_percent().back());
}

TEST_F(MuscleTolerancesTest, RefusesAConventionalDesignAndOptionsOutOfSense) {
  const RobotVariations variations;
  ToleranceOptions options = small();
  options.tightening_factor = 1.5;
  EXPECT_THROW(
      analyse_muscle_tolerances(file().design, robot(), file().config, variations, options),
      InputError);
  Design conventional = file().design;
  conventional.kind = ControllerKind::conventional;
  conventional.body.reset();
  EXPECT_THROW(analyse_muscle_tolerances(conventional, robot(), file().config, variations, small()),
               InputError);
}

}  // namespace
}  // namespace ep::experiment
