// The robot on its calibration stand (host/sim/robot_model.h Mount::stand) and the plan played
// on it (host/identify): the torso is clamped with the feet in the air, a stand episode runs its
// full length with no distance and no fall, the designed plan keeps its margins on every
// checked robot, and a plan file reads back to the plan that was written.
#include <cmath>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/config/settings.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/identify/plan_command_source.h"
#include "host/identify/plan_design.h"
#include "host/identify/plan_file.h"
#include "host/sim/episode_runner.h"
#include "shared/calibration/calibration_plan_file.h"
#include "tests/support/paths.h"
#include "tests/support/temporary_directory.h"

namespace ep::identify {
namespace {

class StandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ = new DesignFile(load_design_file(test::trained_design_path()));
    stand_ = new RobotModel(RobotModel::load(file_->model_path, file_->config, Mount::stand));
  }
  static void TearDownTestSuite() {
    delete stand_;
    delete file_;
  }
  static DesignFile* file_;
  static RobotModel* stand_;
};
DesignFile* StandTest::file_ = nullptr;
RobotModel* StandTest::stand_ = nullptr;

TEST_F(StandTest, TheStandClampsTheTorsoAndKeepsEveryOtherPartOfTheModel) {
  const RobotModel floor = RobotModel::load(file_->model_path, file_->config);
  EXPECT_TRUE(stand_->on_stand());
  EXPECT_EQ(stand_->root_qpos_address(), -1);
  EXPECT_EQ(stand_->model().nq, floor.model().nq - 7);  // no free joint
  EXPECT_EQ(stand_->model().nbody, floor.model().nbody);
  EXPECT_EQ(stand_->model().ngeom, floor.model().ngeom);
  EXPECT_EQ(stand_->model().ntendon, floor.model().ntendon);
  EXPECT_TRUE(stand_->physics_model_has_no_tendons());
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    EXPECT_EQ(stand_->joints()[std::size_t(joint)].range_min_rad,
              floor.joints()[std::size_t(joint)].range_min_rad);
  }
  const int torso = stand_->torso_body();
  EXPECT_NEAR(stand_->model().body_pos[3 * torso + 2],
              floor.model().body_pos[3 * torso + 2] + kStandLiftM, 1e-12);
}

TEST_F(StandTest, AStandEpisodeRunsItsWholeLengthWithTheFeetInTheAir) {
  RunConfig config = file_->config;
  config.episode.control_steps = 400;
  EpisodeRunner runner(*stand_, config);
  EpisodeRecording recording;
  const EpisodeResult result = runner.run(file_->design, 1000, &recording);
  EXPECT_EQ(result.steps, 400);
  EXPECT_FALSE(result.fell);
  EXPECT_EQ(result.distance_m, 0.0);
  const std::array<double, 3> start = recording.steps.front().torso_position_m;
  const mjModel& model = stand_->model();
  DataHandle data(mj_makeData(&model));
  double lowest_m = 1e9;
  for (const StepRecord& step : recording.steps) {
    EXPECT_EQ(step.torso_position_m, start);  // clamped: not a micrometre of motion
    std::copy(step.qpos.begin(), step.qpos.end(), data->qpos);
    mj_kinematics(&model, data.get());
    for (const char* foot : {"foot_l", "foot_r"}) {
      const int geom = mj_name2id(&model, mjOBJ_GEOM, foot);
      lowest_m = std::min(lowest_m, data->geom_xpos[3 * geom + 2] - model.geom_size[3 * geom]);
    }
  }
  EXPECT_GT(lowest_m, 0.1);  // the feet, the lowest parts, hang well above the floor
}

TEST_F(StandTest, TheDesignedPlanKeepsItsMarginOnEveryCheckedRobot) {
  const RobotVariations variations = read_variations_file(test::default_variations_path());
  PlanDesignOptions options;
  options.check_robots = 3;
  const DesignedPlan designed =
      design_calibration_plan(file_->design, *stand_, file_->config, variations, options);
  EXPECT_TRUE(designed.check.passed);
  ASSERT_EQ(designed.check.robots.size(), 4u);
  for (const PlanRobotCheck& robot : designed.check.robots) {
    EXPECT_GE(robot.least_margin_rad, options.margin_rad) << robot.robot;
    EXPECT_LE(robot.largest_torque_fraction, 1.0) << robot.robot;
    EXPECT_GT(robot.largest_motor_torque_nm, 0.5) << robot.robot << ": the plan moved nothing";
  }
  const calibration::CalibrationPlan& plan = designed.plan;
  EXPECT_GT(plan.duration_s(), 30.0);
  int check_segments = 0;
  for (int index = 0; index < plan.segment_count; ++index) {
    check_segments += plan.segments[std::size_t(index)].use == calibration::SegmentUse::check;
  }
  EXPECT_EQ(check_segments, 1);
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    EXPECT_LE(plan.torque_limit_nm[std::size_t(joint)],
              file_->config.actuator.rated_torque_nm[std::size_t(joint)] + 1e-6);
  }
}

TEST_F(StandTest, APlanFileReadsBackToThePlanThatWasWritten) {
  const RobotVariations variations = read_variations_file(test::default_variations_path());
  PlanDesignOptions options;
  options.check_robots = 0;
  const calibration::CalibrationPlan plan =
      design_calibration_plan(file_->design, *stand_, file_->config, variations, options).plan;
  test::TemporaryDirectory directory;
  const auto path = directory.write("plan.json", plan_file_text(plan));
  const calibration::CalibrationPlan read = read_plan_file(path);
  EXPECT_EQ(read.control_period_us, plan.control_period_us);
  EXPECT_EQ(read.ramp_s, plan.ramp_s);
  EXPECT_EQ(read.centre_rad, plan.centre_rad);
  EXPECT_EQ(read.stiffness_nm_per_rad, plan.stiffness_nm_per_rad);
  EXPECT_EQ(read.damping_nm_s_per_rad, plan.damping_nm_s_per_rad);
  EXPECT_EQ(read.torque_limit_nm, plan.torque_limit_nm);
  ASSERT_EQ(read.segment_count, plan.segment_count);
  for (int index = 0; index < plan.segment_count; ++index) {
    const calibration::Segment& expected = plan.segments[std::size_t(index)];
    const calibration::Segment& got = read.segments[std::size_t(index)];
    EXPECT_EQ(got.name, expected.name);
    EXPECT_EQ(got.use, expected.use);
    EXPECT_EQ(got.ticks, expected.ticks);
    for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
      const calibration::JointSignal& a = expected.joints[std::size_t(joint)];
      const calibration::JointSignal& b = got.joints[std::size_t(joint)];
      EXPECT_EQ(b.kind, a.kind);
      EXPECT_EQ(b.amplitude_rad, a.amplitude_rad);
      EXPECT_EQ(b.start_frequency_hz, a.start_frequency_hz);
      EXPECT_EQ(b.end_frequency_hz, a.end_frequency_hz);
      ASSERT_EQ(b.sine_count, a.sine_count);
      for (int sine = 0; sine < a.sine_count; ++sine) {
        EXPECT_EQ(b.sines[std::size_t(sine)].amplitude_rad, a.sines[std::size_t(sine)].amplitude_rad);
        EXPECT_EQ(b.sines[std::size_t(sine)].frequency_hz, a.sines[std::size_t(sine)].frequency_hz);
        EXPECT_EQ(b.sines[std::size_t(sine)].phase_rad, a.sines[std::size_t(sine)].phase_rad);
      }
    }
  }
}

TEST_F(StandTest, AMissingOrMalformedPlanFileIsRefusedNamingIt) {
  test::TemporaryDirectory directory;
  EXPECT_THROW(read_plan_file(directory.path() / "none.json"), InputError);
  const auto bad = directory.write("bad.json", R"({"format": "ep-calibration-plan"})");
  try {
    read_plan_file(bad);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("bad.json"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("version: is missing"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace ep::identify
