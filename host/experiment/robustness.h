// How a design holds up on robots built differently from the model (`ep robustness`):
//   (a) each quantity of a variations file alone, swept across its range with the rest nominal,
//       on the same initial postures, giving the range over which the design still walks past
//       the success distance from every posture;
//   (b) a Monte Carlo of robots with everything drawn at once (host/sim/built_robot.h).
// Quantities of several parts (links, joints, motors, muscles) are swept all together, every
// part the same: "every spring 1 mm short".
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/config/run_config.h"
#include "host/config/variations_file.h"
#include "host/design/design.h"
#include "host/sim/robot_model.h"

namespace ep::experiment {

struct RobustnessOptions {
  // Evenly spaced values per swept quantity, ends included, and the nominal value besides when
  // it is not one of them (a quantity's sweep then has points + 1 values).
  int points = 7;
  int postures = 10;                        // initial postures per value
  std::uint64_t first_posture_seed = 1000;  // unseen in training
  int robots = 100;                         // Monte Carlo robots, one episode each
  std::uint64_t first_robot_seed = 2000;    // their episode seeds (robot and posture)
  int threads = 0;                          // 0: every core
};

struct ParameterSweep {
  std::string name;  // the variations file's key, e.g. "ground.friction"
  std::string unit;
  ValueSpan range;
  double nominal = 0;
  std::vector<double> values;
  std::vector<double> mean_distance_m;  // over the postures, per value
  std::vector<double> min_distance_m;
  std::vector<bool> passing;  // every posture succeeded
  // The run of passing values that holds the nominal one: [lowest, highest]; none when the
  // design fails at the nominal value itself.
  std::optional<ValueSpan> passing_range;
};

// One drawn quantity across the Monte Carlo robots: its mean over the robots that walked and
// over those that did not, and its correlation with the distance walked, to show which of the
// drawn differences defeat the design. A quantity of several parts (joints, links, muscles) is
// taken as its mean over the parts.
struct MonteCarloFactor {
  std::string name;  // the variations file's key
  std::string unit;
  double walking_mean = 0;  // NaN when no robot walked
  double failing_mean = 0;  // NaN when every robot walked
  double distance_correlation = 0;  // Pearson, over all robots; 0 when either side is constant
};

struct MonteCarloResult {
  int robots = 0;
  std::uint64_t first_seed = 0;
  double success_rate = 0;
  double mean_distance_m = 0;
  double min_distance_m = 0;
  // The drawn quantities, by the size of their correlation with the distance, largest first.
  std::vector<MonteCarloFactor> factors;
};

struct RobustnessResult {
  std::vector<ParameterSweep> parameters;  // the quantities whose range is not fixed
  MonteCarloResult monte_carlo;
  double success_distance_m = 0;
};

// Called after each swept quantity and after the Monte Carlo: what is done, of how many
// episodes in all.
using RobustnessProgress = std::function<void(const std::string& what, long done, long total)>;

RobustnessResult run_robustness(const Design& design, const RobotModel& robot,
                                const RunConfig& config, const RobotVariations& variations,
                                const RobustnessOptions& options,
                                const RobustnessProgress& progress = {});

// robustness.json: {"monte_carlo": {robots, first_seed, success_rate, mean_distance_m,
// min_distance_m, factors: [{name, unit, walking_mean, failing_mean, distance_correlation}]},
// "quantities": [{name, unit, range, nominal, values, mean_distance_m,
// min_distance_m, passing, passing_range}], "success_distance_m"}
nlohmann::json robustness_json(const RobustnessResult& result);

// Reads robustness.json back (InputError when malformed).
RobustnessResult robustness_from_json(const nlohmann::json& document);

}  // namespace ep::experiment
