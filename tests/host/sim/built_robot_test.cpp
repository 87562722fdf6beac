// Built robots (host/sim/built_robot.h): drawn deterministically within their ranges, the
// nominal one changing no episode by a bit, the built muscles mapped back through the pulley
// scale, and each variation reaching the simulation.
#include "host/sim/built_robot.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/design/design_file.h"
#include "host/design/pulley_scale.h"
#include "host/sim/design_model.h"
#include "host/sim/episode_runner.h"
#include "tests/support/paths.h"

namespace ep {
namespace {

const std::filesystem::path kVariations = test::source_dir() / "models" / "variations";

class BuiltRobotTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ = new DesignFile(load_design_file(test::trained_design_path()));
    file_->config.episode.control_steps = 400;
    robot_ = new RobotModel(load_design_model(*file_, file_->config));
  }
  static void TearDownTestSuite() {
    delete robot_;
    delete file_;
  }
  static DesignFile* file_;
  static RobotModel* robot_;
};

DesignFile* BuiltRobotTest::file_ = nullptr;
RobotModel* BuiltRobotTest::robot_ = nullptr;

TEST_F(BuiltRobotTest, ARobotDrawnFromTheNominalFileRunsTheNominalEpisodeBitForBit) {
  const RobotVariations nominal = read_variations_file(kVariations / "nominal.toml");
  for (const MuscleRealization muscles :
       {MuscleRealization::physical, MuscleRealization::emulated}) {
    SCOPED_TRACE(body::muscle_realization_name(muscles));
    RunConfig config = file_->config;
    config.episode.muscles = muscles;
    EpisodeRunner runner(*robot_, config);
    EpisodeRecording today, built;
    const EpisodeResult a = runner.run(file_->design, 1000, &today);
    const BuiltRobot robot = draw_robot(nominal, *robot_, 77);
    const EpisodeResult b = runner.run(file_->design, 1000, &built, nullptr, &robot);
    EXPECT_EQ(std::memcmp(&a.distance_m, &b.distance_m, sizeof(double)), 0);
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_TRUE(today.steps == built.steps);
    EXPECT_EQ(today.applied_torque_nm, built.applied_torque_nm);
  }
}

TEST_F(BuiltRobotTest, TheSameSeedDrawsTheSameRobotAndEveryValueLiesInItsRange) {
  const RobotVariations variations = read_variations_file(kVariations / "default.toml");
  EXPECT_EQ(built_robot_json(draw_robot(variations, *robot_, 5), *robot_),
            built_robot_json(draw_robot(variations, *robot_, 5), *robot_));
  EXPECT_NE(built_robot_json(draw_robot(variations, *robot_, 5), *robot_),
            built_robot_json(draw_robot(variations, *robot_, 6), *robot_));
  const auto within = [](double value, const ValueSpan& span) {
    return value >= span.min && value <= span.max;
  };
  std::array<int, kMaxLatencyPeriods + 1> latencies{};
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const BuiltRobot robot = draw_robot(variations, *robot_, seed);
    ASSERT_TRUE(within(robot.ground_friction, variations.ground_friction));
    for (std::size_t body = 1; body < robot.link_mass_scale.size(); ++body) {
      ASSERT_TRUE(within(robot.link_mass_scale[body], variations.link_mass_scale));
    }
    ASSERT_TRUE(within(robot.torso_payload_kg, variations.torso_payload_kg));
    for (std::size_t joint = 0; joint < 6; ++joint) {
      ASSERT_TRUE(within(robot.joint_damping_scale[joint], variations.joint_damping_scale));
      ASSERT_TRUE(within(robot.motor_torque_scale[joint], variations.motor_torque_scale));
      ASSERT_TRUE(within(robot.rotor_armature_scale[joint], variations.rotor_armature_scale));
      ASSERT_TRUE(
          within(robot.joint_coulomb_friction_nm[joint], variations.joint_coulomb_friction_nm));
    }
    ASSERT_TRUE(within(robot.latency_periods, variations.latency_periods));
    ++latencies[std::size_t(robot.latency_periods)];
    for (int leg = 0; leg < 2; ++leg) {
      for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
        ASSERT_TRUE(within(robot.spring_rate_percent[leg][muscle], variations.spring_rate_percent));
        ASSERT_TRUE(within(robot.natural_length_mm[leg][muscle], variations.natural_length_mm));
        for (int joint = 0; joint < 3; ++joint) {
          ASSERT_TRUE(
              within(robot.pulley_radius_mm[leg][muscle][joint], variations.pulley_radius_mm));
        }
      }
    }
  }
  // Every whole latency of [0, 2] is drawn, none beyond.
  EXPECT_GT(latencies[0], 50);
  EXPECT_GT(latencies[1], 50);
  EXPECT_GT(latencies[2], 50);
  EXPECT_EQ(latencies[3], 0);
}

TEST_F(BuiltRobotTest, BuiltMusclesMapBackThroughThePulleyScale) {
  const body::BodyDesign<double>& design_body = *file_->design.body;
  BuiltRobot robot = nominal_robot(*robot_);
  robot.natural_length_mm[1][4] = 1.0;     // the right leg's row 4 spring 1 mm longer
  robot.spring_rate_percent[0][2] = 10.0;  // the left leg's row 2 spring 10% stiffer
  const LegBodies design = {body::make_leg_body(design_body), body::make_leg_body(design_body)};
  // Each pulley of the left leg's row 0, 0.2 mm larger.
  for (int joint = 0; joint < 3; ++joint) robot.pulley_radius_mm[0][0][joint] = 0.2;
  const LegBodies built = built_leg_bodies(design_body, robot);
  const double scale = pulley_scale_for_radius(design_body, 0.03);
  EXPECT_DOUBLE_EQ(built[1].bias_m[4], design[1].bias_m[4] - 1e-3 / scale);
  EXPECT_EQ(built[0].bias_m[4], design[0].bias_m[4]);  // the other leg as designed
  EXPECT_DOUBLE_EQ(built[0].stiffness[2], design[0].stiffness[2] * std::sqrt(1.1));
  for (int joint = 0; joint < 3; ++joint) {
    const double arm = design[0].moment_arm_m[0][joint];
    const double built_arm = built[0].moment_arm_m[0][joint];
    if (arm == 0.0) {
      EXPECT_EQ(built_arm, 0.0);  // no pulley there: nothing to build larger
    } else {
      EXPECT_NEAR(std::abs(built_arm) - std::abs(arm), 0.2e-3 / scale, 1e-15);
      EXPECT_EQ(built_arm > 0.0, arm > 0.0);
    }
  }
}

TEST(BuiltMuscles, SettingARowChangesThatMuscleOnBothLegsAndNoOther) {
  BuiltRobot built;
  set_built_muscles(built, BuiltMuscleQuantity::natural_length_mm, 3, -0.5);
  set_built_muscles(built, BuiltMuscleQuantity::pulley_radius_mm, 7, 0.1);
  for (std::size_t leg = 0; leg < robot::kLegCount; ++leg) {
    for (std::size_t row = 0; row < body::kMusclesPerLeg; ++row) {
      EXPECT_EQ(built.natural_length_mm[leg][row], row == 3 ? -0.5 : 0.0);
      EXPECT_EQ(built.spring_rate_percent[leg][row], 0.0);
      for (std::size_t joint = 0; joint < std::size_t(body::kJointsPerLeg); ++joint) {
        EXPECT_EQ(built.pulley_radius_mm[leg][row][joint], row == 7 ? 0.1 : 0.0);
      }
    }
  }
  set_built_muscles(built, BuiltMuscleQuantity::spring_rate_percent, kAllMuscleRows, 4.0);
  for (const auto& leg : built.spring_rate_percent) {
    for (double rate : leg) EXPECT_EQ(rate, 4.0);
  }
}

TEST_F(BuiltRobotTest, EachVariationReachesTheEpisodeAndLeavesNoTraceInTheNext) {
  EpisodeRunner runner(*robot_, file_->config);
  const EpisodeResult nominal = runner.run(file_->design, 1000);
  const BuiltRobot base = nominal_robot(*robot_);
  std::vector<std::pair<const char*, BuiltRobot>> robots;
  const auto add = [&](const char* name, auto change) {
    BuiltRobot robot = base;
    change(robot);
    robots.emplace_back(name, robot);
  };
  add("friction", [](BuiltRobot& r) { r.ground_friction = 0.4; });
  add("masses", [](BuiltRobot& r) { r.link_mass_scale.assign(r.link_mass_scale.size(), 1.2); });
  add("payload", [](BuiltRobot& r) { r.torso_payload_kg = 1.0; });
  add("damping", [](BuiltRobot& r) { r.joint_damping_scale.fill(2.0); });
  add("coulomb", [](BuiltRobot& r) { r.joint_coulomb_friction_nm.fill(0.1); });
  add("armature", [](BuiltRobot& r) { r.rotor_armature_scale.fill(1.25); });
  add("torque", [](BuiltRobot& r) { r.motor_torque_scale.fill(0.8); });
  add("latency", [](BuiltRobot& r) { r.latency_periods = 2; });
  add("sensing", [](BuiltRobot& r) { r.quantize_sensing = true; });
  add("noise", [](BuiltRobot& r) { r.velocity_noise_rad_s = 0.05; });
  add("springs", [](BuiltRobot& r) { r.natural_length_mm[0].fill(-1.0); });
  for (const auto& [name, robot] : robots) {
    SCOPED_TRACE(name);
    EpisodeRecording recording;
    const EpisodeResult varied = runner.run(file_->design, 1000, &recording, nullptr, &robot);
    EXPECT_NE(varied.distance_m, nominal.distance_m);
    if (robot.latency_periods > 0) {
      // Nothing has arrived in the first periods: the motors deliver nothing.
      for (int step = 0; step < robot.latency_periods; ++step) {
        EXPECT_EQ(recording.steps[std::size_t(step)].commanded_torque_nm, JointArray{});
      }
    }
    // The runner's model copy is made afresh: the nominal robot after it is the nominal one.
    const EpisodeResult again = runner.run(file_->design, 1000, nullptr, nullptr, &base);
    EXPECT_EQ(again.distance_m, nominal.distance_m);
  }
}

TEST_F(BuiltRobotTest, OwnRangesChangeOnlyTheirJointOrLinkAndNothingElseOfTheRobot) {
  const RobotVariations common = read_variations_file(kVariations / "default.toml");
  RobotVariations own = common;
  own.joint_ranges[4].damping_scale = ValueSpan{1.5, 1.5};
  own.joint_ranges[0].torque_scale = ValueSpan{0.9, 0.95};
  own.link_mass_scale_of_body["shank_l"] = ValueSpan{1.1, 1.1};
  const int shank = mj_name2id(&robot_->model(), mjOBJ_BODY, "shank_l");
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const BuiltRobot a = draw_robot(common, *robot_, seed);
    const BuiltRobot b = draw_robot(own, *robot_, seed);
    EXPECT_EQ(b.joint_damping_scale[4], 1.5);
    EXPECT_GE(b.motor_torque_scale[0], 0.9);
    EXPECT_LE(b.motor_torque_scale[0], 0.95);
    EXPECT_EQ(b.link_mass_scale[std::size_t(shank)], 1.1);
    for (std::size_t joint = 0; joint < 6; ++joint) {
      if (joint != 4) {
        EXPECT_EQ(b.joint_damping_scale[joint], a.joint_damping_scale[joint]);
      }
      if (joint != 0) {
        EXPECT_EQ(b.motor_torque_scale[joint], a.motor_torque_scale[joint]);
      }
      EXPECT_EQ(b.joint_coulomb_friction_nm[joint], a.joint_coulomb_friction_nm[joint]);
    }
    for (std::size_t body = 1; body < a.link_mass_scale.size(); ++body) {
      if (int(body) != shank) {
        EXPECT_EQ(b.link_mass_scale[body], a.link_mass_scale[body]);
      }
    }
    EXPECT_EQ(b.latency_periods, a.latency_periods);
    EXPECT_EQ(b.spring_rate_percent, a.spring_rate_percent);
    EXPECT_EQ(b.noise_seed, a.noise_seed);
  }
  RobotVariations unknown = common;
  unknown.link_mass_scale_of_body["tail"] = ValueSpan{1.0, 1.0};
  EXPECT_THROW(draw_robot(unknown, *robot_, 1), InputError);
}

TEST_F(BuiltRobotTest, AMeasuredMuscleWithASpreadIsDrawnWithinIt) {
  RobotVariations variations;
  MeasuredMuscles measured{};
  measured[0][2] = {3.0, -0.5, {0.05, 0.0, 0.0}, 1.0, 0.25};
  variations.measured_muscles = measured;
  double lowest = 1e9, highest = -1e9;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const BuiltRobot robot = draw_robot(variations, *robot_, seed);
    const double rate = robot.spring_rate_percent[0][2];
    EXPECT_GE(rate, 2.0);
    EXPECT_LE(rate, 4.0);
    EXPECT_GE(robot.natural_length_mm[0][2], -0.75);
    EXPECT_LE(robot.natural_length_mm[0][2], -0.25);
    EXPECT_EQ(robot.pulley_radius_mm[0][2][0], 0.05);
    EXPECT_EQ(robot.spring_rate_percent[0][3], 0.0);  // measured exactly
    lowest = std::min(lowest, rate);
    highest = std::max(highest, rate);
  }
  EXPECT_LT(lowest, 2.2);
  EXPECT_GT(highest, 3.8);
}

}  // namespace
}  // namespace ep
