// The robot model is stable at its physics step (models/wheel_leg.xml, docs/design.md 7.1):
// passive settling is clean, agrees with a 5x finer step, and random bounded torques never
// make the simulation diverge or overflow its fixed-size buffers.
#include <cmath>

#include <gtest/gtest.h>

#include "host/config/settings.h"
#include "host/sim/episode_runner.h"
#include "host/sim/robot_model.h"
#include "tests/support/designs.h"
#include "tests/support/paths.h"

namespace ep {
namespace {

struct SettledState {
  double torso_height_m;
  double torso_pitch_z;  // world z of the torso's x axis: sin of the nose-down pitch
  JointArray angle_rad;
  double speed;  // largest |qvel| at the end
  int warnings;
  int most_contacts;
  int most_constraints;
};

// Drops the robot from its drawn posture with zero torque and lets it settle for `duration_s`.
SettledState settle(double physics_step_s, double duration_s) {
  RunConfig config = default_run_config();
  config.episode.physics_step_s = physics_step_s;
  const RobotModel robot = RobotModel::load(test::model_path(), config);
  const mjModel& model = robot.model();
  DataHandle data(mj_makeData(&model));
  const int steps = int(std::lround(duration_s / physics_step_s));
  for (int step = 0; step < steps; ++step) mj_step(&model, data.get());
  SettledState state{};
  state.torso_height_m = data->xpos[3 * robot.torso_body() + 2];
  state.torso_pitch_z = data->xmat[9 * robot.torso_body() + 6];
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    state.angle_rad[std::size_t(joint)] =
        data->qpos[robot.joints()[std::size_t(joint)].qpos_address];
  }
  for (int dof = 0; dof < model.nv; ++dof)
    state.speed = std::max(state.speed, std::abs(data->qvel[dof]));
  for (int index = 0; index < mjNWARNING; ++index) state.warnings += data->warning[index].number;
  state.most_contacts = data->maxuse_con;
  state.most_constraints = data->maxuse_efc;
  return state;
}

TEST(ModelStability, PassiveRobotComesToRestWithoutWarnings) {
  const SettledState state = settle(0.0025, 10.0);
  EXPECT_EQ(state.warnings, 0);
  EXPECT_LT(state.speed, 1e-3) << "still moving after 10 s";
  EXPECT_GT(state.torso_height_m, 0.15) << "the folded robot rests on its wheels and feet";
  const RobotModel robot = RobotModel::load(test::model_path(), default_run_config());
  EXPECT_LT(state.most_contacts, robot.model().nconmax / 2);
  EXPECT_LT(state.most_constraints, robot.model().njmax / 2);
}

TEST(ModelStability, RestingPostureAgreesWithAFiveTimesFinerStep) {
  const SettledState coarse = settle(0.0025, 10.0);
  const SettledState fine = settle(0.0005, 10.0);
  EXPECT_NEAR(coarse.torso_height_m, fine.torso_height_m, 0.005);
  EXPECT_NEAR(coarse.torso_pitch_z, fine.torso_pitch_z, 0.01);
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    EXPECT_NEAR(coarse.angle_rad[std::size_t(joint)], fine.angle_rad[std::size_t(joint)], 0.02)
        << robot::kActuatedJointNames[std::size_t(joint)];
  }
}

TEST(ModelStability, RandomBoundedTorquesNeverDivergeOrOverflow) {
  RunConfig config = default_run_config();
  config.episode.control_steps = 2000;
  config.episode.fall_torso_height_m = 0.0;  // keep going after falls: tumbling is the stress
  config.episode.fall_tilt_rad = 3.15;
  const RobotModel robot = RobotModel::load(test::model_path(), config);
  EpisodeRunner runner(robot, config);
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const EpisodeResult result = runner.run(test::random_conventional_design(seed, 8, 12.0), seed);
    EXPECT_FALSE(result.diverged) << "seed " << seed;
    EXPECT_EQ(result.simulation_warnings, 0) << "seed " << seed;
    EXPECT_EQ(result.steps, config.episode.control_steps) << "seed " << seed;
  }
}

}  // namespace
}  // namespace ep
