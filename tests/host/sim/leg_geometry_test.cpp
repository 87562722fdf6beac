// The leg as drawings see it: read from the model at the zero posture.
#include "host/sim/leg_geometry.h"

#include <gtest/gtest.h>

#include "host/config/settings.h"
#include "tests/support/paths.h"

namespace ep {
namespace {

TEST(LegGeometry, StartsAtTheHipAndFollowsEveryMuscleThroughItsSites) {
  const RobotModel robot = RobotModel::load(test::model_path(), default_run_config());
  for (int leg = 0; leg < robot::kLegCount; ++leg) {
    const LegGeometry geometry = leg_geometry(robot, leg);
    EXPECT_DOUBLE_EQ(geometry.chain[0].x_m, 0.0);
    EXPECT_DOUBLE_EQ(geometry.chain[0].z_m, 0.0);
    // Hip above knee above ankle above the foot's contact point.
    for (int joint = 1; joint < 4; ++joint) {
      EXPECT_LT(geometry.chain[std::size_t(joint)].z_m, geometry.chain[std::size_t(joint - 1)].z_m);
    }
    // The knee sits 0.0513 m ahead of and 0.141 m below the hip (models/wheel_leg.xml).
    EXPECT_NEAR(geometry.chain[1].x_m, 0.0513, 1e-9);
    EXPECT_NEAR(geometry.chain[1].z_m, -0.141, 1e-9);
    for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
      const std::size_t sites = geometry.muscle_route[std::size_t(muscle)].size();
      EXPECT_GE(sites, body::spanned_joint_count(muscle) == 2 ? 3u : 2u) << muscle;
    }
  }
  const LegGeometry left = leg_geometry(robot, 0);
  const LegGeometry right = leg_geometry(robot, 1);
  EXPECT_NEAR(left.chain[3].z_m, right.chain[3].z_m, 1e-12);
}

}  // namespace
}  // namespace ep
