// The shipped trained design on a short walk, for studies that run many episodes: 150 control
// steps (0.75 s) with success at 0.15 m, so that some built robots pass and some fail (the
// shipped design walks 0.17-0.20 m so far on the model, a robot on a floor of friction 0.3 or
// less under 0.13 m).
#pragma once

#include <memory>

#include <gtest/gtest.h>

#include "host/design/design_file.h"
#include "host/sim/design_model.h"
#include "tests/support/paths.h"

namespace ep::test {

struct ShortWalk {
  DesignFile file;
  RobotModel robot;
};

inline std::unique_ptr<ShortWalk> short_walk_of_trained_design() {
  DesignFile file = load_design_file(trained_design_path());
  file.config.episode.control_steps = 150;
  file.config.reward.success_distance_m = 0.15;
  RobotModel robot = load_design_model(file, file.config);
  return std::make_unique<ShortWalk>(ShortWalk{std::move(file), std::move(robot)});
}

// A suite whose tests share one short walk: the model is loaded once for the suite, not once a
// test. Suites derive from it and add their own small options.
class ShortWalkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { walk_ = short_walk_of_trained_design(); }
  static void TearDownTestSuite() { walk_.reset(); }
  static const DesignFile& file() { return walk_->file; }
  static const RobotModel& robot() { return walk_->robot; }

 private:
  static inline std::unique_ptr<ShortWalk> walk_;
};

}  // namespace ep::test
