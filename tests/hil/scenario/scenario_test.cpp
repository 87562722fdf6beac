// Scenario files (hil/scenario/scenario.h): every shipped scenario reads, and malformed ones are
// refused with the key named.
#include "hil/scenario/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "host/common/input_error.h"
#include "tests/support/temporary_directory.h"

namespace ep::hil {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(EP_SOURCE_DIR) / "hil/scenarios";

TEST(Scenario, EveryShippedScenarioReadsAndNamesItsExpectation) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kScenarios)) {
    SCOPED_TRACE(entry.path().string());
    const Scenario scenario = read_scenario_file(entry.path());
    EXPECT_EQ(scenario.name, entry.path().stem().string());
    EXPECT_FALSE(scenario.description.empty());
    EXPECT_FALSE(scenario.seeds.empty());
    // Loss, delay and traffic the firmware must ignore keep it in RUN; every other fault must
    // end in SAFE.
    const bool detectable_fault = !scenario.faults.empty() &&
                                  scenario.faults[0].type != FaultType::frame_loss &&
                                  scenario.faults[0].type != FaultType::delay &&
                                  scenario.faults[0].type != FaultType::flood &&
                                  scenario.faults[0].type != FaultType::bus_noise;
    // A plan on the stand ends in SAFE plan_complete.
    EXPECT_EQ(scenario.expect.safe_cause.has_value(),
              detectable_fault || scenario.calibration_plan.has_value());
    ++count;
  }
  EXPECT_EQ(count, 18);
}

TEST(Scenario, AStandScenarioNamesItsPlanBesideTheScenarioAndItsFootLoad) {
  const Scenario stand = read_scenario_file(kScenarios / "stand.json");
  ASSERT_TRUE(stand.calibration_plan.has_value());
  EXPECT_TRUE(std::filesystem::is_regular_file(*stand.calibration_plan));
  EXPECT_EQ(stand.foot_load_kg, 0.0);
  EXPECT_EQ(stand.expect.safe_cause, "plan_complete");
  const Scenario loaded = read_scenario_file(kScenarios / "stand_loaded.json");
  EXPECT_EQ(loaded.foot_load_kg, 0.5);
  EXPECT_EQ(loaded.robot_seed, stand.robot_seed);
}

TEST(Scenario, ABuiltRobotIsNamedByAVariationsFileBesideTheScenarioAndARobotSeed) {
  const Scenario scenario = read_scenario_file(kScenarios / "built_robot.json");
  ASSERT_TRUE(scenario.variations.has_value());
  EXPECT_TRUE(std::filesystem::is_regular_file(*scenario.variations)) << scenario.variations->string();
  EXPECT_EQ(scenario.variations->filename(), "default.toml");
  EXPECT_EQ(scenario.robot_seed, 115u);
}

TEST(Scenario, ReadsTheSecondNodesFaults) {
  test::TemporaryDirectory directory;
  const auto path = directory.write("s.json", R"({
    "format": "ep-hil-scenario", "version": 1,
    "faults": [{"type": "spoofed_feedback", "start_step": 5, "joint": "hip_l"},
               {"type": "duplicate_feedback", "joint": "ankle_r"},
               {"type": "flood", "frames": 40}, {"type": "bad_sync"}, {"type": "second_sync"},
               {"type": "foreign_master"}, {"type": "bus_noise"}]})");
  const Scenario scenario = read_scenario_file(path);
  ASSERT_EQ(scenario.faults.size(), 7u);
  EXPECT_EQ(scenario.faults[0].type, FaultType::spoofed_feedback);
  EXPECT_EQ(scenario.faults[0].joint, 0);
  EXPECT_EQ(scenario.faults[0].start_step, 5);
  EXPECT_EQ(scenario.faults[1].joint, 5);
  EXPECT_EQ(scenario.faults[2].frames, 40);
  for (const Fault& fault : scenario.faults) EXPECT_TRUE(is_rogue_fault(fault.type));
  EXPECT_FALSE(is_rogue_fault(FaultType::frame_loss));
}

TEST(Scenario, ReadsEveryField) {
  test::TemporaryDirectory directory;
  const auto path = directory.write("s.json", R"({
    "format": "ep-hil-scenario", "version": 1, "name": "x", "control_steps": 12,
    "seeds": [3, 4], "reply_bytes": 8, "driver_timeout_ticks": 7, "after_safe_ticks": 9,
    "faults": [{"type": "motor_error", "start_step": 5, "joint": "knee_r", "code": 9},
               {"type": "frame_loss", "rate": 0.25}, {"type": "delay", "ticks": 2}],
    "expect": {"safe_cause": "motor_error", "safe_within_ticks": 1, "min_distance_m": 2.5}})");
  const Scenario scenario = read_scenario_file(path);
  EXPECT_EQ(scenario.control_steps, 12);
  EXPECT_EQ(scenario.seeds, (std::vector<std::uint64_t>{3, 4}));
  EXPECT_EQ(scenario.reply_bytes, 8);
  EXPECT_EQ(scenario.driver_timeout_ticks, 7u);
  EXPECT_EQ(scenario.after_safe_ticks, 9u);
  ASSERT_EQ(scenario.faults.size(), 3u);
  EXPECT_EQ(scenario.faults[0].type, FaultType::motor_error);
  EXPECT_EQ(scenario.faults[0].start_step, 5);
  EXPECT_EQ(scenario.faults[0].joint, 4);
  EXPECT_EQ(scenario.faults[0].error_code, 9);
  EXPECT_EQ(scenario.faults[1].rate, 0.25);
  EXPECT_EQ(scenario.faults[2].delay_ticks, 2);
  EXPECT_EQ(scenario.expect.safe_cause, "motor_error");
  EXPECT_EQ(scenario.expect.safe_within_ticks, 1);
  EXPECT_EQ(scenario.expect.min_distance_m, 2.5);
  EXPECT_FALSE(scenario.expect.min_distance_ratio.has_value());
}

void expect_refused(const std::string& content, const std::string& named) {
  test::TemporaryDirectory directory;
  const auto path = directory.write("bad.json", content);
  try {
    read_scenario_file(path);
    FAIL() << "accepted: " << content;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(named), std::string::npos) << error.what();
  }
}

TEST(Scenario, RefusesMalformedFilesNamingTheProblem) {
  const std::string head = R"("format": "ep-hil-scenario", "version": 1)";
  expect_refused("{" + head + R"(, "speed": 3})", "speed");
  expect_refused(R"({"format": "other", "version": 1})", "format");
  expect_refused("{" + head + R"(, "seeds": []})", "seeds");
  expect_refused("{" + head + R"(, "control_steps": -1})", "control_steps");
  expect_refused("{" + head + R"(, "faults": [{"type": "gremlin"}]})", "faults[0].type");
  expect_refused("{" + head + R"(, "faults": [{"type": "silent_motor"}]})", "joint");
  expect_refused("{" + head + R"(, "faults": [{"type": "silent_motor", "joint": "tail"}]})", "joint");
  expect_refused("{" + head + R"(, "faults": [{"type": "frame_loss", "rate": 2}]})", "rate");
  expect_refused("{" + head + R"(, "faults": [{"type": "motor_error", "joint": "hip_l"}]})",
                 "reply_bytes");
  expect_refused("{" + head + R"(, "faults": [{"type": "spoofed_feedback"}]})", "joint");
  expect_refused("{" + head + R"(, "faults": [{"type": "bad_sync", "frames": 3}]})",
                 "frames applies only to flood");
  expect_refused("{" + head + R"(, "faults": [{"type": "flood", "frames": 0}]})", "frames");
  expect_refused("{" + head + R"(, "robot_seed": 3})", "robot_seed needs a variations file");
  expect_refused("{" + head + R"(, "variations": "v.toml"})", "variations needs a robot_seed");
  expect_refused("{" + head + R"(, "expect": {"safe_cause": 3}})", "safe_cause");
  expect_refused("{" + head, "JSON");
}

}  // namespace
}  // namespace ep::hil
