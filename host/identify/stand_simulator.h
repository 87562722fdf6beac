// Rollouts of a built robot on the stand from a given joint state under given commands: what
// the identification compares with a recording. Each physics step computes what the episode
// runner computes for a stand episode (host/sim/episode_runner.h): the built springs' torque at
// the joints' angles, each motor's command within the torque-speed envelope at the joint's
// velocity times its torque per command, into qfrc_applied, then mj_step. The same robot, state
// and commands give the same angles bit for bit (tests/host/identify/stand_simulator_test.cpp).
#pragma once

#include <span>

#include "host/config/run_config.h"
#include "host/sim/built_robot.h"
#include "host/sim/mujoco_handles.h"
#include "host/sim/robot_model.h"
#include "shared/body/body_network.h"

namespace ep::identify {

class StandSimulator {
 public:
  // `stand` must outlive this; `config` gives the control period, physics step and envelope;
  // `design_body` the springs as designed (built_robot.h maps the built ones from it).
  StandSimulator(const RobotModel& stand, const RunConfig& config,
                 const body::BodyDesign<double>& design_body);

  // The robot the next rollouts run on (its latency is the caller's: see rollout()).
  void set_robot(const BuiltRobot& built);

  // From joint angles and velocities `angle`, `velocity` (the wheels at rest), one control
  // period per entry of `commands` (the commands acting in that period, joint frame [N m]);
  // `angles[k]` gets the joint angles at the end of period k. Sizes must match.
  void rollout(const JointArray& angle, const JointArray& velocity,
               std::span<const JointArray> commands, std::span<JointArray> angles);

 private:
  const RobotModel& stand_;
  RunConfig config_;
  body::BodyDesign<double> design_body_;
  ModelHandle model_;
  DataHandle data_;
  LegBodies legs_{};
  JointArray torque_scale_{1, 1, 1, 1, 1, 1};
  int substeps_ = 1;
};

}  // namespace ep::identify
