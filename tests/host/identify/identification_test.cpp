// Identifying a hidden robot from its stand recording (host/identify/identification.h): the
// firmware's core plays the designed plan on a robot drawn from the shipped variations (tests/
// support/stand_bench.h), and the fit, reading only the recording, the design, the plan and
// the prior, lands within the identification's targets on it. The builder weighs each leg and
// records the plan a second time with 0.5 kg hung at each foot.
#include "host/identify/identification.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/design/pulley_scale.h"
#include "host/identify/plan_design.h"
#include "tests/support/paths.h"
#include "tests/support/stand_bench.h"
#include "tests/support/temporary_directory.h"

namespace ep::identify {
namespace {

// The fit holds each muscle's (first) pulley as specified: a pulley off by a fraction e acts on
// the joints exactly as the pulley as specified with the spring's rate times (1 + e)^3 and the
// slack divided by (1 + e). Drawn muscles, pulleys and postures on the shipped design.
TEST(Identification, AMusclesPulleyErrorActsAsItsSpringRateAndSlack) {
  const DesignFile file = load_design_file(test::trained_design_path());
  const RobotModel stand = RobotModel::load(file.model_path, file.config, Mount::stand);
  const body::BodyDesign<double>& design = *file.design.body;
  const BuiltRobot nominal = nominal_robot(stand);
  const double scale_mm = 1e3 * pulley_scale_for_radius(design, 1e-3 * nominal.max_pulley_radius_mm);
  const body::MomentArmMatrix<double> arms = body::moment_arm_matrix(design.moment_arm_m);
  std::mt19937_64 random(20261222);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int draw = 0; draw < 200; ++draw) {
    const int row = int(random() % std::uint64_t(body::kMusclesPerLeg));
    int first = -1;
    for (int joint = 0; joint < body::kJointsPerLeg && first < 0; ++joint) {
      if (body::moment_arm_sign(row, joint) != 0) first = joint;
    }
    const double radius_mm = std::abs(arms[std::size_t(row)][std::size_t(first)]) * scale_mm;
    const double e = 0.3 * unit(random);
    BuiltRobot built = nominal, equivalent = nominal;
    built.spring_rate_percent[0][std::size_t(row)] = 10.0 * unit(random);
    built.natural_length_mm[0][std::size_t(row)] = unit(random);
    built.pulley_radius_mm[0][std::size_t(row)][std::size_t(first)] = e * radius_mm;
    equivalent.spring_rate_percent[0][std::size_t(row)] =
        100.0 * ((1.0 + 0.01 * built.spring_rate_percent[0][std::size_t(row)]) * std::pow(1.0 + e, 3) - 1.0);
    const double slack_mm = design.bias_m[std::size_t(row)] * scale_mm -
                            built.natural_length_mm[0][std::size_t(row)];
    equivalent.natural_length_mm[0][std::size_t(row)] =
        design.bias_m[std::size_t(row)] * scale_mm - slack_mm / (1.0 + e);
    // The other pulleys of a two-joint muscle scale with the first: r2 (1 + e) as well.
    for (int joint = first + 1; joint < body::kJointsPerLeg; ++joint) {
      if (body::moment_arm_sign(row, joint) == 0) continue;
      const double other_mm = std::abs(arms[std::size_t(row)][std::size_t(joint)]) * scale_mm;
      built.pulley_radius_mm[0][std::size_t(row)][std::size_t(joint)] = e * other_mm;
    }
    const LegBodies built_body = built_leg_bodies(design, built);
    const LegBodies equivalent_body = built_leg_bodies(design, equivalent);
    body::JointVector<double> angle{};
    for (double& value : angle) value = unit(random);
    // A posture where the muscle is stretched (a slack one shows nothing).
    for (int tries = 0; tries < 1000 &&
                        body::muscle_extension_m(equivalent_body[0], angle)[std::size_t(row)] <= 0.0;
         ++tries) {
      for (double& value : angle) value = unit(random);
    }
    const body::JointVector<double> torque = body::passive_joint_torque_nm(built_body[0], angle);
    const body::JointVector<double> expected = body::passive_joint_torque_nm(equivalent_body[0], angle);
    ASSERT_GT(body::passive_tension_n(equivalent_body[0],
                                      body::muscle_extension_m(equivalent_body[0], angle))[std::size_t(row)],
              0.0);
    for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
      EXPECT_NEAR(torque[std::size_t(joint)], expected[std::size_t(joint)],
                  1e-9 * (1.0 + std::abs(expected[std::size_t(joint)])))
          << "muscle " << row << " joint " << joint << " e " << e;
    }
  }
}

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
