// The bench's drivers (hil/harness/bench_drivers.h): the actuators file the harness writes for
// the firmware reads back as the drivers it emulates, and the emulated motors take their
// ranges and mounting from it.
#include "hil/harness/bench_drivers.h"

#include <gtest/gtest.h>

#include "host/common/input_error.h"
#include "shared/motor/actuators_file.h"
#include "tests/support/constant_torque_weights.h"
#include "tests/support/temporary_directory.h"

namespace ep::hil {
namespace {

TEST(BenchDrivers, TheWrittenActuatorsFileReadsBackAsTheSameDrivers) {
  motor::ActuatorsConfig actuators;
  actuators.ranges.torque_nm = {-18.0f, 18.0f};
  actuators.reply_bytes = 8;
  actuators.reply_can_id = 0x10;
  actuators.zero_offset_rad = {0.5f, 0, 0, 0, 0, -0.25f};
  actuators.feedback_timeout_ticks = 40;
  actuators.encoder_stuck_velocity_rad_s = 0.75f;
  actuators.rejected_feedback_ticks = 40;
  actuators.early_sync_fraction = 0.0;
  motor::ActuatorsConfig read_back;
  const std::string text = actuators_file_text(actuators);
  ASSERT_TRUE(motor::parse_actuators_file(text, read_back).ok) << text;
  EXPECT_EQ(read_back.ranges.torque_nm.max, 18.0f);
  EXPECT_EQ(read_back.ranges.position_rad.min, actuators.ranges.position_rad.min);
  EXPECT_EQ(read_back.reply_bytes, 8u);
  EXPECT_EQ(read_back.reply_can_id, 0x10u);
  EXPECT_EQ(read_back.zero_offset_rad, actuators.zero_offset_rad);
  EXPECT_EQ(read_back.feedback_timeout_ticks, 40u);
  EXPECT_EQ(read_back.encoder_stuck_velocity_rad_s, 0.75f);
  EXPECT_EQ(read_back.arming_timeout_ticks, actuators.arming_timeout_ticks);
  EXPECT_EQ(read_back.rejected_feedback_ticks, 40u);
  EXPECT_EQ(read_back.early_sync_fraction, 0.0);
  EXPECT_EQ(read_back.bad_sync_frames, actuators.bad_sync_frames);
}

TEST(BenchDrivers, EmulatedMotorsTakeTheWiringOfTheWeightsAndTheDriversOfTheFile) {
  fixed::ControllerWeights weights = test::constant_torque_weights(1.0f);
  weights.actuators[2].can_id = 42;
  weights.actuators[2].direction = -1;
  motor::ActuatorsConfig actuators;
  actuators.zero_offset_rad[2] = 0.3f;
  actuators.ranges.kp = {0.0f, 100.0f};
  Scenario scenario;
  scenario.driver_timeout_ticks = 9;
  const auto motors = emulated_motors(weights, actuators, scenario);
  EXPECT_EQ(motors[2].can_id, 42);
  EXPECT_EQ(motors[2].direction, -1);
  EXPECT_EQ(motors[2].zero_offset_rad, 0.3f);
  EXPECT_EQ(motors[2].ranges.kp.max, 100.0f);
  EXPECT_EQ(motors[2].timeout_ticks, 9u);
}

TEST(BenchDrivers, AnActuatorsFileIsReadWithTheFirmwaresParser) {
  test::TemporaryDirectory directory;
  const auto good = directory.write("good.json", R"({"format": "ep-actuators", "version": 2,
      "ranges": {"torque_nm": [-18, 18]}})");
  EXPECT_EQ(read_actuators_file(good).ranges.torque_nm.max, 18.0f);
  const auto bad = directory.write("bad.json", R"({"format": "ep-actuators", "version": 2,
      "reply_bytes": 7})");
  try {
    read_actuators_file(bad);
    ADD_FAILURE() << "a reply size of 7 was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("reply_bytes"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("bad.json"), std::string::npos) << error.what();
  }
  EXPECT_THROW(read_actuators_file(directory.path() / "missing.json"), InputError);
}

}  // namespace
}  // namespace ep::hil
