// Robustness studies (host/experiment/robustness.h): which quantities are swept and at which
// values, the passing range around the nominal value, the Monte Carlo's determinism, and the
// JSON that ep report reads back.
#include "host/experiment/robustness.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/design/design_file.h"
#include "host/report/robustness_figures.h"
#include "host/sim/design_model.h"
#include "tests/support/paths.h"
#include "tests/support/short_walk.h"
#include "tests/support/temporary_directory.h"

namespace ep::experiment {
namespace {

class RobustnessTest : public test::ShortWalkTest {
 protected:
  static RobustnessOptions small() {
    RobustnessOptions options;
    options.points = 5;
    options.postures = 2;
    options.robots = 3;
    options.threads = 2;
    return options;
  }
};

TEST_F(RobustnessTest, SweepsEachFreeQuantityOverItsRangeWithTheNominalValueAmongThePoints) {
  test::TemporaryDirectory directory;
  const RobotVariations variations = read_variations_file(
      directory.write("v.toml",
                      "format = \"ep-variations\"\nversion = 1\n[ground]\nfriction = [0.05, 1.2]\n"
                      "[motors]\nlatency_periods = [0, 2]\n"));
  const RobustnessResult result =
      run_robustness(file().design, robot(), file().config, variations, small());
  ASSERT_EQ(result.parameters.size(), 2u);  // the fixed ones are not swept
  const ParameterSweep& friction = result.parameters[0];
  EXPECT_EQ(friction.name, "ground.friction");
  EXPECT_EQ(friction.values.front(), 0.05);
  EXPECT_EQ(friction.values.back(), 1.2);
  EXPECT_NE(std::find(friction.values.begin(), friction.values.end(), 1.0), friction.values.end());
  EXPECT_EQ(friction.values.size(), 6u);  // 5 points and the nominal 1.0
  EXPECT_TRUE(std::is_sorted(friction.values.begin(), friction.values.end()));
  const ParameterSweep& latency = result.parameters[1];
  EXPECT_EQ(latency.values, (std::vector<double>{0, 1, 2}));  // whole periods only
  for (const ParameterSweep& sweep : result.parameters) {
    ASSERT_EQ(sweep.mean_distance_m.size(), sweep.values.size());
    for (std::size_t index = 0; index < sweep.values.size(); ++index) {
      EXPECT_LE(sweep.min_distance_m[index], sweep.mean_distance_m[index]);
      EXPECT_EQ(sweep.passing[index],
                sweep.min_distance_m[index] > file().config.reward.success_distance_m);
    }
    // The passing range is the run of passing values that holds the nominal one.
    if (sweep.passing_range) {
      for (std::size_t index = 0; index < sweep.values.size(); ++index) {
        const double value = sweep.values[index];
        if (value >= sweep.passing_range->min && value <= sweep.passing_range->max) {
          EXPECT_TRUE(sweep.passing[index]) << sweep.name << " at " << value;
        }
      }
      EXPECT_LE(sweep.passing_range->min, sweep.nominal);
      EXPECT_GE(sweep.passing_range->max, sweep.nominal);
    }
  }
  // At 0.05 the wheels and feet slide: the design does not walk there.
  EXPECT_FALSE(friction.passing.front());
  EXPECT_EQ(result.monte_carlo.robots, 3);
}

TEST_F(RobustnessTest, TheMonteCarloNamesWhatTheFailingRobotsDrew) {
  test::TemporaryDirectory directory;
  const RobotVariations variations = read_variations_file(directory.write(
      "v.toml", "format = \"ep-variations\"\nversion = 1\n[ground]\nfriction = [0.05, 1.2]\n"));
  RobustnessOptions options = small();
  options.points = 2;
  options.robots = 12;
  const RobustnessResult result =
      run_robustness(file().design, robot(), file().config, variations, options);
  ASSERT_EQ(result.monte_carlo.factors.size(), 1u);  // only the quantity that is drawn
  const MonteCarloFactor& friction = result.monte_carlo.factors[0];
  EXPECT_EQ(friction.name, "ground.friction");
  // Some robots slide and some walk; those that slide drew the lower friction.
  ASSERT_GT(result.monte_carlo.success_rate, 0.0);
  ASSERT_LT(result.monte_carlo.success_rate, 1.0);
  EXPECT_LT(friction.failing_mean, friction.walking_mean);
  EXPECT_GT(friction.distance_correlation, 0.0);
  EXPECT_LE(friction.distance_correlation, 1.0);
  // The means are the drawn values' own: between the range's ends.
  EXPECT_GE(friction.failing_mean, 0.05);
  EXPECT_LE(friction.walking_mean, 1.2);
  // Read back from the JSON, and on the page.
  const RobustnessResult again = robustness_from_json(robustness_json(result));
  ASSERT_EQ(again.monte_carlo.factors.size(), 1u);
  EXPECT_EQ(again.monte_carlo.factors[0].walking_mean, friction.walking_mean);
  EXPECT_EQ(again.monte_carlo.factors[0].distance_correlation, friction.distance_correlation);
  const std::string page = report::robustness_markdown(result, "the design", "ep robustness x", 1);
  EXPECT_NE(page.find("correlation with distance"), std::string::npos);
}

TEST_F(RobustnessTest, TheSameStudyGivesTheSameFiguresAndReadsBackFromItsJson) {
  const RobotVariations variations =
      read_variations_file(test::source_dir() / "models" / "variations" / "default.toml");
  RobustnessOptions options = small();
  options.points = 2;
  const RobustnessResult first =
      run_robustness(file().design, robot(), file().config, variations, options);
  options.threads = 1;
  const RobustnessResult second =
      run_robustness(file().design, robot(), file().config, variations, options);
  EXPECT_EQ(robustness_json(first), robustness_json(second));  // any thread count
  EXPECT_EQ(first.parameters.size(), 12u);
  EXPECT_EQ(robustness_json(robustness_from_json(robustness_json(first))), robustness_json(first));
  nlohmann::json broken = robustness_json(first);
  broken["quantities"][0]["values"].push_back(3.0);
  EXPECT_THROW(robustness_from_json(broken), InputError);
  // Its page and figures name every quantity.
  const std::string page = report::robustness_markdown(first, "the design", "ep robustness x", 1);
  for (const ParameterSweep& sweep : first.parameters) {
    EXPECT_NE(page.find(sweep.name), std::string::npos) << sweep.name;
    EXPECT_NE(
        report::parameter_sweep_svg(sweep, file().config.reward.success_distance_m).find("<svg"),
        std::string::npos);
  }
}

}  // namespace
}  // namespace ep::experiment
