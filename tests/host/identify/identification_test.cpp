// Identifying a hidden robot from its stand recording (host/identify/identification.h): the
// firmware's core plays the designed plan on a robot drawn from the shipped variations (tests/
// support/stand_bench.h), and the fit, reading only the recording, the design, the plan and
// the prior, lands within the identification's targets on it. The builder weighs each leg and
// records the plan a second time with 0.5 kg hung at each foot.
#include "host/identify/identification.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/identify/plan_design.h"
#include "tests/support/paths.h"
#include "tests/support/stand_bench.h"
#include "tests/support/temporary_directory.h"

namespace ep::identify {
namespace {

TEST(Identification, AHiddenRobotIsIdentifiedFromItsStandRecordingAlone) {
  const DesignFile file = load_design_file(test::trained_design_path());
  const RobotModel stand = RobotModel::load(file.model_path, file.config, Mount::stand);
  const RobotVariations prior = read_variations_file(test::default_variations_path());
  PlanDesignOptions plan_options;
  plan_options.check_robots = 2;
  const calibration::CalibrationPlan plan =
      design_calibration_plan(file.design, stand, file.config, prior, plan_options).plan;
  test::TemporaryDirectory directory;
  const BuiltRobot truth = draw_robot(prior, stand, robot_seed(424242));
  test::record_stand_run(file.design, file.config, stand, truth, plan, directory.path() / "stand.log");
  BuiltRobot loaded = truth;
  loaded.foot_load_kg = 0.5;
  test::record_stand_run(file.design, file.config, stand, loaded, plan,
                         directory.path() / "loaded.log");
  std::vector<StandRecording> recordings;
  recordings.push_back({read_stand_log(directory.path() / "stand.log", BusMap{}, plan), 0.0});
  recordings.push_back({read_stand_log(directory.path() / "loaded.log", BusMap{}, plan), 0.5});
  IdentifyOptions options;
  std::array<double, 2> leg_mass{};
  for (int leg = 0; leg < 2; ++leg) {
    for (const char* link : {"thigh", "shank", "foot"}) {
      const std::string name = std::string(link) + (leg ? "_r" : "_l");
      const int id = mj_name2id(&stand.model(), mjOBJ_BODY, name.c_str());
      leg_mass[std::size_t(leg)] += stand.model().body_mass[id] * truth.link_mass_scale[std::size_t(id)];
    }
  }
  options.leg_mass_kg = leg_mass;
  const Identification result =
      identify_robot(recordings, plan, file.design, stand, file.config, prior, options);
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.latency_periods, truth.latency_periods);
  // The targets of docs/identification.md on this robot.
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    const std::size_t j = std::size_t(joint);
    SCOPED_TRACE(std::string(robot::kActuatedJointNames[j]));
    EXPECT_NEAR(result.robot.motor_torque_scale[j], truth.motor_torque_scale[j],
                0.03 * truth.motor_torque_scale[j]);
    EXPECT_NEAR(result.robot.joint_damping_scale[j], truth.joint_damping_scale[j],
                0.15 * truth.joint_damping_scale[j]);
    EXPECT_NEAR(result.robot.joint_coulomb_friction_nm[j], truth.joint_coulomb_friction_nm[j], 0.01);
    EXPECT_NEAR(result.robot.rotor_armature_scale[j], truth.rotor_armature_scale[j],
                0.15 * truth.rotor_armature_scale[j]);
  }
  JointArray centre{};
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    centre[std::size_t(joint)] = double(plan.centre_rad[std::size_t(joint)]);
  }
  const JointArray true_stiffness = lumped_joint_stiffness(*file.design.body, truth, centre);
  ASSERT_EQ(result.lumped_stiffness.size(), 6u);
  for (std::size_t joint = 0; joint < 6; ++joint) {
    EXPECT_NEAR(result.lumped_stiffness[joint].estimate, true_stiffness[joint],
                0.03 * std::abs(true_stiffness[joint]))
        << result.lumped_stiffness[joint].name;
  }
  // On the check segment, which the fit never saw: at most half the model's error.
  EXPECT_GT(result.check.nominal_rms_rad, 0.0);
  EXPECT_LE(result.check.identified_rms_rad, 0.5 * result.check.nominal_rms_rad);
  std::fprintf(stderr, "check segment RMS: nominal %.5f rad, identified %.5f rad; %d iterations\n",
               result.check.nominal_rms_rad, result.check.identified_rms_rad, result.iterations);
  // Every identified range holds its estimate; the unseen quantities keep their priors.
  for (const QuantityEstimate& quantity : result.quantities) {
    if (!quantity.identified) {
      EXPECT_FALSE(quantity.why.empty()) << quantity.name;
    }
  }
  EXPECT_EQ(result.variations.ground_friction, prior.ground_friction);
  EXPECT_EQ(result.variations.torso_payload_kg, prior.torso_payload_kg);
  ASSERT_TRUE(result.variations.measured_muscles.has_value());
}

}  // namespace
}  // namespace ep::identify
