#include "host/experiment/robustness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "host/common/input_error.h"
#include "host/sim/built_robot.h"
#include "host/sim/episode_summary.h"
#include "host/train/population_evaluator.h"

namespace ep::experiment {
namespace {

// One quantity of the file: its name, unit, range, nominal value, how a robot takes it (every
// part alike) and what a drawn robot has of it (the mean over its parts).
struct Quantity {
  const char* name;
  const char* unit;
  ValueSpan RobotVariations::*span;
  double nominal;
  bool integer;
  std::function<void(BuiltRobot&, double)> apply;
  std::function<double(const BuiltRobot&)> read;
};

template <typename Values>
double mean_of(const Values& values) {
  double sum = 0.0;
  for (double value : values) sum += value;
  return sum / double(values.size());
}

std::vector<Quantity> quantities() {
  const auto all_joints = [](JointArray BuiltRobot::*field) {
    return [field](BuiltRobot& robot, double value) { (robot.*field).fill(value); };
  };
  const auto joints_mean = [](JointArray BuiltRobot::*field) {
    return [field](const BuiltRobot& robot) { return mean_of(robot.*field); };
  };
  const auto all_muscles = [](BuiltMuscleQuantity quantity) {
    return [quantity](BuiltRobot& robot, double value) {
      set_built_muscles(robot, quantity, kAllMuscleRows, value);
    };
  };
  const auto muscles_mean = [](auto BuiltRobot::*field) {
    return [field](const BuiltRobot& robot) {
      double sum = 0.0;
      for (const auto& leg : robot.*field) sum += mean_of(leg);
      return sum / double((robot.*field).size());
    };
  };
  const auto pulleys_mean = [](const BuiltRobot& robot) {
    double sum = 0.0;
    for (const auto& leg : robot.pulley_radius_mm) {
      for (const auto& row : leg) sum += mean_of(row) / double(leg.size());
    }
    return sum / double(robot.pulley_radius_mm.size());
  };
  return {
      {"ground.friction", "", &RobotVariations::ground_friction, 1.0, false,
       [](BuiltRobot& robot, double value) { robot.ground_friction = value; },
       [](const BuiltRobot& robot) { return robot.ground_friction; }},
      {"mass.link_scale", "x", &RobotVariations::link_mass_scale, 1.0, false,
       [](BuiltRobot& robot, double value) {
         std::fill(robot.link_mass_scale.begin() + 1, robot.link_mass_scale.end(), value);
       },
       [](const BuiltRobot& robot) {  // the world (body 0) has no mass to scale
         const std::span<const double> links(robot.link_mass_scale);
         return mean_of(links.subspan(1));
       }},
      {"mass.torso_payload_kg", "kg", &RobotVariations::torso_payload_kg, 0.0, false,
       [](BuiltRobot& robot, double value) { robot.torso_payload_kg = value; },
       [](const BuiltRobot& robot) { return robot.torso_payload_kg; }},
      {"joints.damping_scale", "x", &RobotVariations::joint_damping_scale, 1.0, false,
       all_joints(&BuiltRobot::joint_damping_scale), joints_mean(&BuiltRobot::joint_damping_scale)},
      {"joints.coulomb_friction_nm", "N m", &RobotVariations::joint_coulomb_friction_nm, 0.0, false,
       all_joints(&BuiltRobot::joint_coulomb_friction_nm),
       joints_mean(&BuiltRobot::joint_coulomb_friction_nm)},
      {"joints.armature_scale", "x", &RobotVariations::rotor_armature_scale, 1.0, false,
       all_joints(&BuiltRobot::rotor_armature_scale),
       joints_mean(&BuiltRobot::rotor_armature_scale)},
      {"motors.torque_scale", "x", &RobotVariations::motor_torque_scale, 1.0, false,
       all_joints(&BuiltRobot::motor_torque_scale), joints_mean(&BuiltRobot::motor_torque_scale)},
      {"motors.latency_periods", "periods", &RobotVariations::latency_periods, 0.0, true,
       [](BuiltRobot& robot, double value) { robot.latency_periods = int(value); },
       [](const BuiltRobot& robot) { return double(robot.latency_periods); }},
      {"sensing.velocity_noise_rad_s", "rad/s", &RobotVariations::velocity_noise_rad_s, 0.0, false,
       [](BuiltRobot& robot, double value) { robot.velocity_noise_rad_s = value; },
       [](const BuiltRobot& robot) { return robot.velocity_noise_rad_s; }},
      {"muscles.spring_rate_percent", "%", &RobotVariations::spring_rate_percent, 0.0, false,
       all_muscles(BuiltMuscleQuantity::spring_rate_percent),
       muscles_mean(&BuiltRobot::spring_rate_percent)},
      {"muscles.natural_length_mm", "mm", &RobotVariations::natural_length_mm, 0.0, false,
       all_muscles(BuiltMuscleQuantity::natural_length_mm),
       muscles_mean(&BuiltRobot::natural_length_mm)},
      {"muscles.pulley_radius_mm", "mm", &RobotVariations::pulley_radius_mm, 0.0, false,
       all_muscles(BuiltMuscleQuantity::pulley_radius_mm), pulleys_mean},
  };
}

// Pearson's correlation of `x` and `y`; 0 when either is constant.
double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double mean_x = mean_of(x);
  const double mean_y = mean_of(y);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t index = 0; index < x.size(); ++index) {
    sxy += (x[index] - mean_x) * (y[index] - mean_y);
    sxx += (x[index] - mean_x) * (x[index] - mean_x);
    syy += (y[index] - mean_y) * (y[index] - mean_y);
  }
  return sxx > 0.0 && syy > 0.0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

// The drawn quantities of `robots` against whether each walked and how far.
std::vector<MonteCarloFactor> monte_carlo_factors(const std::vector<Quantity>& swept,
                                                  const std::vector<BuiltRobot>& robots,
                                                  const std::vector<EpisodeResult>& results) {
  std::vector<double> distances;
  for (const EpisodeResult& result : results) distances.push_back(result.distance_m);
  std::vector<MonteCarloFactor> factors;
  for (const Quantity& quantity : swept) {
    std::vector<double> values;
    std::vector<double> walking, failing;
    for (std::size_t index = 0; index < robots.size(); ++index) {
      values.push_back(quantity.read(robots[index]));
      (results[index].success ? walking : failing).push_back(values.back());
    }
    factors.push_back(
        {quantity.name, quantity.unit,
         walking.empty() ? std::numeric_limits<double>::quiet_NaN() : mean_of(walking),
         failing.empty() ? std::numeric_limits<double>::quiet_NaN() : mean_of(failing),
         correlation(values, distances)});
  }
  std::stable_sort(factors.begin(), factors.end(), [](const auto& a, const auto& b) {
    return std::abs(a.distance_correlation) > std::abs(b.distance_correlation);
  });
  return factors;
}

// `points` values from min to max, ends included (integers: each whole value), and the
// nominal value among them.
std::vector<double> sweep_values(const ValueSpan& span, double nominal, int points, bool integer) {
  std::vector<double> values;
  if (integer) {
    for (double value = span.min; value <= span.max; value += 1.0) values.push_back(value);
  } else {
    for (int point = 0; point < points; ++point) {
      values.push_back(span.min + (span.max - span.min) * double(point) / double(points - 1));
    }
  }
  if (nominal >= span.min && nominal <= span.max &&
      std::find(values.begin(), values.end(), nominal) == values.end()) {
    values.push_back(nominal);
  }
  std::sort(values.begin(), values.end());
  return values;
}

std::optional<ValueSpan> passing_range(const ParameterSweep& sweep) {
  const auto at = std::find(sweep.values.begin(), sweep.values.end(), sweep.nominal);
  if (at == sweep.values.end()) return std::nullopt;  // the nominal value is outside the range
  std::size_t low = std::size_t(at - sweep.values.begin());
  if (!sweep.passing[low]) return std::nullopt;
  std::size_t high = low;
  while (low > 0 && sweep.passing[low - 1]) --low;
  while (high + 1 < sweep.values.size() && sweep.passing[high + 1]) ++high;
  return ValueSpan{sweep.values[low], sweep.values[high]};
}

}  // namespace

RobustnessResult run_robustness(const Design& design, const RobotModel& robot,
                                const RunConfig& config, const RobotVariations& variations,
                                const RobustnessOptions& options,
                                const RobustnessProgress& progress) {
  if (options.points < 2 || options.postures < 1 || options.robots < 1) {
    throw InputError("a robustness study needs at least 2 points, 1 posture and 1 robot");
  }
  RobustnessResult result;
  result.success_distance_m = config.reward.success_distance_m;
  std::vector<std::uint64_t> postures;
  for (int index = 0; index < options.postures; ++index) {
    postures.push_back(options.first_posture_seed + std::uint64_t(index));
  }
  std::vector<Quantity> swept;
  for (const Quantity& quantity : quantities()) {
    if (!(variations.*(quantity.span)).fixed()) swept.push_back(quantity);
  }
  long total = long(options.robots);
  for (const Quantity& quantity : swept) {
    total += long(sweep_values(variations.*(quantity.span), quantity.nominal, options.points,
                               quantity.integer)
                      .size()) *
             options.postures;
  }
  train::PopulationEvaluator evaluator(robot, config, options.threads);
  long done = 0;
  const BuiltRobot nominal = nominal_robot(robot);
  for (const Quantity& quantity : swept) {
    ParameterSweep sweep;
    sweep.name = quantity.name;
    sweep.unit = quantity.unit;
    sweep.range = variations.*(quantity.span);
    sweep.nominal = quantity.nominal;
    sweep.values = sweep_values(sweep.range, quantity.nominal, options.points, quantity.integer);
    // Sensing as the file says in every robot of the sweep (quantized or not).
    std::vector<BuiltRobot> robots(sweep.values.size(), nominal);
    for (std::size_t index = 0; index < robots.size(); ++index) {
      robots[index].quantize_sensing = variations.quantize_sensing;
      robots[index].max_pulley_radius_mm = variations.max_pulley_radius_mm;
      quantity.apply(robots[index], sweep.values[index]);
    }
    const std::vector<EpisodeResult> results =
        evaluator.evaluate_on_robots(design, robots, postures);
    for (std::size_t index = 0; index < robots.size(); ++index) {
      const std::span<const EpisodeResult> episodes(results.data() + index * postures.size(),
                                                    postures.size());
      const EpisodeSummary summary = summarize_episodes(episodes, config.actuator);
      sweep.mean_distance_m.push_back(summary.mean_distance_m);
      sweep.min_distance_m.push_back(summary.min_distance_m);
      sweep.passing.push_back(summary.all_succeeded);
    }
    sweep.passing_range = passing_range(sweep);
    done += long(results.size());
    if (progress) progress(sweep.name, done, total);
    result.parameters.push_back(std::move(sweep));
  }
  std::vector<std::uint64_t> seeds;
  for (int index = 0; index < options.robots; ++index) {
    seeds.push_back(options.first_robot_seed + std::uint64_t(index));
  }
  train::PopulationEvaluator drawn(robot, config, options.threads, &variations);
  const std::vector<EpisodeResult> results = drawn.evaluate(std::span(&design, 1), seeds);
  const EpisodeSummary summary = summarize_episodes(results, config.actuator);
  // The robots the evaluator drew, drawn again from the same seeds.
  std::vector<BuiltRobot> drawn_robots;
  for (const std::uint64_t seed : seeds) {
    drawn_robots.push_back(draw_robot(variations, robot, robot_seed(seed)));
  }
  result.monte_carlo = {options.robots,         options.first_robot_seed,
                        summary.success_rate,   summary.mean_distance_m,
                        summary.min_distance_m, monte_carlo_factors(swept, drawn_robots, results)};
  done += long(results.size());
  if (progress) progress("monte carlo", done, total);
  return result;
}

nlohmann::json robustness_json(const RobustnessResult& result) {
  nlohmann::json parameters = nlohmann::json::array();
  for (const ParameterSweep& sweep : result.parameters) {
    std::vector<bool> passing(sweep.passing.begin(), sweep.passing.end());
    parameters.push_back(
        {{"name", sweep.name},
         {"unit", sweep.unit},
         {"range", {sweep.range.min, sweep.range.max}},
         {"nominal", sweep.nominal},
         {"values", sweep.values},
         {"mean_distance_m", sweep.mean_distance_m},
         {"min_distance_m", sweep.min_distance_m},
         {"passing", passing},
         {"passing_range", sweep.passing_range
                               ? nlohmann::json{sweep.passing_range->min, sweep.passing_range->max}
                               : nlohmann::json(nullptr)}});
  }
  const MonteCarloResult& monte_carlo = result.monte_carlo;
  // A mean over no robots is null, not NaN, which JSON cannot hold.
  const auto mean_json = [](double mean) {
    return std::isnan(mean) ? nlohmann::json(nullptr) : nlohmann::json(mean);
  };
  nlohmann::json factors = nlohmann::json::array();
  for (const MonteCarloFactor& factor : monte_carlo.factors) {
    factors.push_back({{"name", factor.name},
                       {"unit", factor.unit},
                       {"walking_mean", mean_json(factor.walking_mean)},
                       {"failing_mean", mean_json(factor.failing_mean)},
                       {"distance_correlation", factor.distance_correlation}});
  }
  return {{"success_distance_m", result.success_distance_m},
          {"monte_carlo",
           {{"robots", monte_carlo.robots},
            {"first_seed", monte_carlo.first_seed},
            {"success_rate", monte_carlo.success_rate},
            {"mean_distance_m", monte_carlo.mean_distance_m},
            {"min_distance_m", monte_carlo.min_distance_m},
            {"factors", factors}}},
          {"quantities", parameters}};
}

RobustnessResult robustness_from_json(const nlohmann::json& document) {
  try {
    RobustnessResult result;
    result.success_distance_m = document.at("success_distance_m").get<double>();
    const nlohmann::json& monte_carlo = document.at("monte_carlo");
    result.monte_carlo = {monte_carlo.at("robots").get<int>(),
                          monte_carlo.at("first_seed").get<std::uint64_t>(),
                          monte_carlo.at("success_rate").get<double>(),
                          monte_carlo.at("mean_distance_m").get<double>(),
                          monte_carlo.at("min_distance_m").get<double>(),
                          {}};
    // Studies written before the factors were kept have none.
    const auto mean_from = [](const nlohmann::json& value) {
      return value.is_null() ? std::numeric_limits<double>::quiet_NaN() : value.get<double>();
    };
    for (const nlohmann::json& item : monte_carlo.value("factors", nlohmann::json::array())) {
      result.monte_carlo.factors.push_back(
          {item.at("name").get<std::string>(), item.at("unit").get<std::string>(),
           mean_from(item.at("walking_mean")), mean_from(item.at("failing_mean")),
           item.at("distance_correlation").get<double>()});
    }
    // Studies written before the swept quantities had their name kept them as "parameters".
    const nlohmann::json& swept =
        document.contains("quantities") ? document.at("quantities") : document.at("parameters");
    for (const nlohmann::json& item : swept) {
      ParameterSweep sweep;
      sweep.name = item.at("name").get<std::string>();
      sweep.unit = item.at("unit").get<std::string>();
      sweep.range = {item.at("range").at(0).get<double>(), item.at("range").at(1).get<double>()};
      sweep.nominal = item.at("nominal").get<double>();
      sweep.values = item.at("values").get<std::vector<double>>();
      sweep.mean_distance_m = item.at("mean_distance_m").get<std::vector<double>>();
      sweep.min_distance_m = item.at("min_distance_m").get<std::vector<double>>();
      sweep.passing = item.at("passing").get<std::vector<bool>>();
      if (sweep.mean_distance_m.size() != sweep.values.size() ||
          sweep.min_distance_m.size() != sweep.values.size() ||
          sweep.passing.size() != sweep.values.size()) {
        throw InputError("robustness.json: parameter " + sweep.name +
                         " has lists of different lengths");
      }
      if (!item.at("passing_range").is_null()) {
        sweep.passing_range = ValueSpan{item["passing_range"].at(0).get<double>(),
                                        item["passing_range"].at(1).get<double>()};
      }
      result.parameters.push_back(std::move(sweep));
    }
    return result;
  } catch (const nlohmann::json::exception& error) {
    throw InputError(std::string("robustness.json is malformed: ") + error.what());
  }
}

}  // namespace ep::experiment
