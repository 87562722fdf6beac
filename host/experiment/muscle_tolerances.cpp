#include "host/experiment/muscle_tolerances.h"

#include <algorithm>
#include <cmath>

#include "host/common/input_error.h"
#include "host/common/random.h"
#include "host/design/pulley_scale.h"
#include "host/sim/episode_summary.h"
#include "host/train/population_evaluator.h"

namespace ep::experiment {
namespace {

// One quantity of a muscle: its ladder, the variations file's range a sweep starts from, where
// a tolerance keeps it, and which of a built robot's muscle fields it sets.
struct MuscleQuantity {
  const char* name;
  std::vector<double> ladder;
  ValueSpan RobotVariations::*span;
  double MuscleTolerance::*tolerance;
  BuiltMuscleQuantity built;
};

std::vector<MuscleQuantity> muscle_quantities() {
  return {
      {"spring_rate_percent", spring_rate_ladder_percent(), &RobotVariations::spring_rate_percent,
       &MuscleTolerance::spring_rate_percent, BuiltMuscleQuantity::spring_rate_percent},
      {"natural_length_mm", natural_length_ladder_mm(), &RobotVariations::natural_length_mm,
       &MuscleTolerance::natural_length_mm, BuiltMuscleQuantity::natural_length_mm},
      {"pulley_radius_mm", pulley_radius_ladder_mm(), &RobotVariations::pulley_radius_mm,
       &MuscleTolerance::pulley_radius_mm, BuiltMuscleQuantity::pulley_radius_mm}};
}

// The ladder's step to start from: the one nearest the variations file's half-range, the
// tolerance a workshop is expected to hold.
std::size_t start_step(const std::vector<double>& ladder, const ValueSpan& span) {
  const double expected = 0.5 * (span.max - span.min);
  std::size_t best = 0;
  for (std::size_t step = 1; step < ladder.size(); ++step) {
    if (std::abs(ladder[step] - expected) < std::abs(ladder[best] - expected)) best = step;
  }
  return best;
}

// The smallest built pulley radius of muscle `row` [mm], for a body scaled to
// `max_pulley_radius_mm`: a radius tolerance may not reach it.
double smallest_pulley_mm(const body::BodyDesign<double>& body, int row,
                          double max_pulley_radius_mm) {
  const double scale = pulley_scale_for_radius(body, 1e-3 * max_pulley_radius_mm);
  const body::MomentArmMatrix<double> arms = body::moment_arm_matrix(body.moment_arm_m);
  double smallest = INFINITY;
  for (double arm : arms[std::size_t(row)]) {
    if (arm != 0.0) smallest = std::min(smallest, 1e3 * scale * std::abs(arm));
  }
  return smallest;
}

LegTolerances scaled(const LegTolerances& tolerances, double factor) {
  LegTolerances result = tolerances;
  for (MuscleTolerance& muscle : result) {
    muscle.spring_rate_percent *= factor;
    muscle.natural_length_mm *= factor;
    muscle.pulley_radius_mm *= factor;
  }
  return result;
}

}  // namespace

std::vector<double> spring_rate_ladder_percent() { return {1, 2, 3, 5, 7.5, 10, 15, 20, 30}; }
std::vector<double> natural_length_ladder_mm() { return {0.1, 0.25, 0.5, 0.75, 1, 1.5, 2, 3, 5}; }
std::vector<double> pulley_radius_ladder_mm() { return {0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 1}; }

void draw_muscles_within(BuiltRobot& robot, const LegTolerances& tolerances, std::uint64_t seed) {
  // A stream apart from the robot's own: the rest of the robot stays as it is.
  Random random(seed ^ 0x7011E2A3CEull);
  for (int leg = 0; leg < robot::kLegCount; ++leg) {
    for (int row = 0; row < body::kMusclesPerLeg; ++row) {
      const std::size_t side = std::size_t(leg), muscle = std::size_t(row);
      const MuscleTolerance& tolerance = tolerances[muscle];
      robot.spring_rate_percent[side][muscle] =
          random.uniform(-tolerance.spring_rate_percent, tolerance.spring_rate_percent);
      robot.natural_length_mm[side][muscle] =
          random.uniform(-tolerance.natural_length_mm, tolerance.natural_length_mm);
      for (double& radius : robot.pulley_radius_mm[side][muscle]) {
        radius = random.uniform(-tolerance.pulley_radius_mm, tolerance.pulley_radius_mm);
      }
    }
  }
}

ToleranceResult analyse_muscle_tolerances(const Design& design, const RobotModel& robot,
                                          const RunConfig& config,
                                          const RobotVariations& variations,
                                          const ToleranceOptions& options,
                                          const ToleranceProgress& progress) {
  if (design.kind != ControllerKind::embodied || !design.body) {
    throw InputError("muscle tolerances need an embodied design with a body");
  }
  if (options.postures < 1 || options.robots < 1 || !(options.tightening_factor > 0.0) ||
      !(options.tightening_factor < 1.0) || options.max_tightenings < 0 ||
      !(options.required_success_rate > 0.0 && options.required_success_rate <= 1.0)) {
    throw InputError(
        "a tolerance analysis needs at least 1 posture and 1 robot, a tightening factor in "
        "(0, 1) and a required success rate in (0, 1]");
  }
  ToleranceResult result;
  result.postures = options.postures;
  result.robots = options.robots;
  result.first_robot_seed = options.first_robot_seed;
  result.required_success_rate = options.required_success_rate;
  train::PopulationEvaluator evaluator(robot, config, options.threads);
  std::vector<std::uint64_t> postures;
  for (int index = 0; index < options.postures; ++index) {
    postures.push_back(options.first_posture_seed + std::uint64_t(index));
  }
  BuiltRobot base = nominal_robot(robot);
  base.quantize_sensing = variations.quantize_sensing;
  base.max_pulley_radius_mm = variations.max_pulley_radius_mm;

  // 1. Each muscle alone.
  for (const MuscleQuantity& quantity : muscle_quantities()) {
    for (int row = 0; row < body::kMusclesPerLeg; ++row) {
      // How far the quantity can go before the part is no part: a pulley of no radius, a
      // spring of no rate.
      double limit = INFINITY;
      if (quantity.tolerance == &MuscleTolerance::pulley_radius_mm) {
        limit = smallest_pulley_mm(*design.body, row, variations.max_pulley_radius_mm);
      } else if (quantity.tolerance == &MuscleTolerance::spring_rate_percent) {
        limit = 100.0;
      }
      // Whether the design walks from every posture at +tolerance and at -tolerance. The
      // episodes run a batch per worker at a time and stop at the first failure: most of a
      // sweep's values fail, and one failure decides.
      auto walks_within = [&](double tolerance) {
        if (!(tolerance < limit)) return false;  // the part would vanish
        std::vector<BuiltRobot> robots;
        std::vector<std::uint64_t> seeds;
        for (const double sign : {1.0, -1.0}) {
          BuiltRobot off = base;
          set_built_muscles(off, quantity.built, std::size_t(row), sign * tolerance);
          for (const std::uint64_t posture : postures) {
            robots.push_back(off);
            seeds.push_back(posture);
          }
        }
        const std::size_t batch = std::size_t(evaluator.thread_count());
        for (std::size_t first = 0; first < robots.size(); first += batch) {
          const std::size_t count = std::min(batch, robots.size() - first);
          const std::vector<EpisodeResult> episodes =
              evaluator.evaluate_each_robot(design, std::span(robots).subspan(first, count),
                                            std::span(seeds).subspan(first, count));
          result.episodes += long(episodes.size());
          if (!summarize_episodes(episodes, config.actuator).all_succeeded) return false;
        }
        return true;
      };
      const std::vector<double>& ladder = quantity.ladder;
      std::size_t step = start_step(ladder, variations.*(quantity.span));
      double tolerance = 0;
      if (walks_within(ladder[step])) {
        tolerance = ladder[step];
        while (step + 1 < ladder.size() && walks_within(ladder[step + 1])) {
          tolerance = ladder[++step];
        }
      } else {
        while (step > 0) {
          if (walks_within(ladder[--step])) {
            tolerance = ladder[step];
            break;
          }
        }
      }
      result.swept[std::size_t(row)].*(quantity.tolerance) = tolerance;
      if (progress) {
        progress(std::string(body::kMuscleNames[std::size_t(row)]) + " " + quantity.name,
                 result.episodes);
      }
    }
  }

  // 2. Jointly on robots as modelled, tightening until the check passes. Each robot its own
  // posture and its own muscles.
  std::vector<std::uint64_t> seeds;
  for (int index = 0; index < options.robots; ++index) {
    seeds.push_back(options.first_robot_seed + std::uint64_t(index));
  }
  // The success of `base_robots` with every muscle within the single-muscle tolerances times
  // `factor` (0: exact muscles).
  auto check_on = [&](const std::vector<BuiltRobot>& base_robots, double factor) {
    const LegTolerances stated = scaled(result.swept, factor);
    std::vector<BuiltRobot> robots = base_robots;
    for (std::size_t index = 0; index < robots.size(); ++index) {
      draw_muscles_within(robots[index], stated, robot_seed(seeds[index]));
    }
    const std::vector<EpisodeResult> episodes =
        evaluator.evaluate_each_robot(design, robots, seeds);
    result.episodes += long(episodes.size());
    const EpisodeSummary summary = summarize_episodes(episodes, config.actuator);
    return ToleranceCheck{factor, summary.success_rate, summary.mean_distance_m,
                          summary.min_distance_m};
  };
  const std::vector<BuiltRobot> as_modelled(seeds.size(), base);
  auto passes = [&](double factor) {
    result.checks.push_back(check_on(as_modelled, factor));
    if (progress) {
      progress("joint check at " + std::to_string(int(std::lround(100 * factor))) +
                   "% of the single-muscle tolerances",
               result.episodes);
    }
    return result.checks.back().success_rate >= options.required_success_rate;
  };
  double factor = 1.0;
  if (passes(factor)) {
    result.met = true;
  } else if (passes(0.0)) {
    // Exact muscles pass: tighten until the tolerances do too.
    for (int round = 0; round < options.max_tightenings && !result.met; ++round) {
      factor *= options.tightening_factor;
      result.met = passes(factor);
    }
  } else {
    factor = 1.0;  // exact muscles fail from these postures: no tolerance can pass
  }
  result.stated = scaled(result.swept, factor);

  // 3. What the stated tolerances cost on robots drawn from the variations file.
  std::vector<BuiltRobot> drawn;
  for (const std::uint64_t seed : seeds) drawn.push_back(draw_robot(variations, robot, robot_seed(seed)));
  result.drawn_exact_muscles = check_on(drawn, 0.0);
  result.drawn_stated_tolerances = check_on(drawn, factor);
  if (progress) progress("the stated tolerances on drawn robots", result.episodes);
  return result;
}

}  // namespace ep::experiment
