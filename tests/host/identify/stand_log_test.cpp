// Reading a stand recording (host/identify/stand_log.h): a run of the firmware's core playing a
// plan on the stand (tests/support/stand_bench.h) reads back into exactly the plan's ticks, the
// plan replayed from the logged states gives the logged commands, and a recording that is not
// candump format, holds no replies, is truncated, or was made with another plan is refused.
#include "host/identify/stand_log.h"

#include <fstream>

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/identify/plan_design.h"
#include "tests/support/paths.h"
#include "tests/support/stand_bench.h"
#include "tests/support/temporary_directory.h"

namespace ep::identify {
namespace {

class StandLogTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ = new DesignFile(load_design_file(test::trained_design_path()));
    stand_ = new RobotModel(RobotModel::load(file_->model_path, file_->config, Mount::stand));
    PlanDesignOptions options;
    options.check_robots = 0;
    options.chirp_s = 2.0;
    options.together_s = 2.0;
    options.check_s = 1.0;
    plan_ = new calibration::CalibrationPlan(
        design_calibration_plan(file_->design, *stand_, file_->config,
                                read_variations_file(test::default_variations_path()), options)
            .plan);
    directory_ = new test::TemporaryDirectory;
    log_path_ = new std::filesystem::path(directory_->path() / "stand.log");
    const RobotVariations variations = read_variations_file(test::default_variations_path());
    ticks_ = test::record_stand_run(file_->design, file_->config, *stand_,
                                    draw_robot(variations, *stand_, 11), *plan_, *log_path_);
  }
  static void TearDownTestSuite() {
    delete log_path_;
    delete directory_;
    delete plan_;
    delete stand_;
    delete file_;
  }
  // The recording's lines, for edited copies.
  static std::vector<std::string> lines() {
    std::ifstream stream(*log_path_);
    std::vector<std::string> result;
    for (std::string line; std::getline(stream, line);) result.push_back(line);
    return result;
  }
  static std::filesystem::path write(const std::string& name, const std::vector<std::string>& text) {
    std::string joined;
    for (const std::string& line : text) joined += line + "\n";
    return directory_->write(name, joined);
  }
  static std::string refusal(const std::filesystem::path& path,
                             const calibration::CalibrationPlan& plan) {
    try {
      read_stand_log(path, BusMap{}, plan);
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  }

  static DesignFile* file_;
  static RobotModel* stand_;
  static calibration::CalibrationPlan* plan_;
  static test::TemporaryDirectory* directory_;
  static std::filesystem::path* log_path_;
  static std::uint64_t ticks_;
};
DesignFile* StandLogTest::file_ = nullptr;
RobotModel* StandLogTest::stand_ = nullptr;
calibration::CalibrationPlan* StandLogTest::plan_ = nullptr;
test::TemporaryDirectory* StandLogTest::directory_ = nullptr;
std::filesystem::path* StandLogTest::log_path_ = nullptr;
std::uint64_t StandLogTest::ticks_ = 0;

TEST_F(StandLogTest, ARecordingReadsBackIntoThePlansTicks) {
  EXPECT_EQ(ticks_, plan_->total_ticks());
  const StandLog log = read_stand_log(*log_path_, BusMap{}, *plan_);
  EXPECT_EQ(log.ticks.size(), plan_->total_ticks());
  EXPECT_TRUE(log.released);
  EXPECT_GE(log.arming_bursts, 1u);
  // The joints moved, and the commands pushed them.
  double largest_angle = 0, largest_command = 0;
  for (const StandTick& tick : log.ticks) {
    for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
      largest_angle = std::max(largest_angle, std::abs(tick.angle_rad[std::size_t(joint)] -
                                                       log.ticks.front().angle_rad[std::size_t(joint)]));
      largest_command = std::max(largest_command, std::abs(tick.command_nm[std::size_t(joint)]));
    }
  }
  EXPECT_GT(largest_angle, 0.05);
  EXPECT_GT(largest_command, 0.5);
}

TEST_F(StandLogTest, ThePlanReplayedFromTheLoggedStatesGivesTheLoggedCommands) {
  const StandLog log = read_stand_log(*log_path_, BusMap{}, *plan_);
  const PlanReplay replay = replay_plan(log, *plan_, file_->config.actuator, motor::ActuatorRanges{});
  EXPECT_EQ(replay.first_mismatch_tick, -1)
      << "tick " << replay.first_mismatch_tick << " joint " << replay.joint << ": logged "
      << replay.logged_nm << ", replayed " << replay.replayed_nm;
  // Another plan of the same length (other gains) does not replay to the same commands.
  calibration::CalibrationPlan other = *plan_;
  for (float& gain : other.stiffness_nm_per_rad) gain *= 1.5f;
  EXPECT_GE(replay_plan(log, other, file_->config.actuator, motor::ActuatorRanges{})
                .first_mismatch_tick,
            0);
}

TEST_F(StandLogTest, RefusesARecordingOfAnotherLengthOfPlan) {
  calibration::CalibrationPlan longer = *plan_;
  longer.segments[0].ticks += 10;
  EXPECT_NE(refusal(*log_path_, longer).find("stopped after"), std::string::npos)
      << refusal(*log_path_, longer);
  calibration::CalibrationPlan shorter = *plan_;
  shorter.segments[0].ticks -= 10;
  EXPECT_NE(refusal(*log_path_, shorter).find("recorded with another plan"), std::string::npos)
      << refusal(*log_path_, shorter);
}

TEST_F(StandLogTest, RefusesATruncatedRecording) {
  std::vector<std::string> text = lines();
  text.resize(text.size() / 2);
  const std::string message = refusal(write("half.log", text), *plan_);
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  EXPECT_NE(message.find("half.log"), std::string::npos) << message;
}

TEST_F(StandLogTest, RefusesARecordingWithoutTheMotorsReplies) {
  std::vector<std::string> commands;
  for (const std::string& line : lines()) {
    if (line.find(" 000#") == std::string::npos) commands.push_back(line);
  }
  const std::string message = refusal(write("mute.log", commands), *plan_);
  EXPECT_NE(message.find("holds no replies"), std::string::npos) << message;
}

TEST_F(StandLogTest, RefusesAFileThatIsNotACandumpRecording) {
  const std::string message = refusal(write("notes.log", {"the robot moved nicely"}), *plan_);
  EXPECT_NE(message.find("line 1"), std::string::npos) << message;
  EXPECT_NE(refusal(directory_->path() / "missing.log", *plan_).find("cannot read"),
            std::string::npos);
}

}  // namespace
}  // namespace ep::identify
