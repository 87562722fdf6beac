// The actuators file (firmware/linux/actuators_file.h): the shipped one gives the defaults, and
// every bad key or value is refused with its name.
#include "firmware/linux/actuators_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "firmware/linux/firmware_error.h"
#include "tests/support/temporary_directory.h"

namespace ep::firmware {
namespace {

std::string error_of(const std::string& json) {
  test::TemporaryDirectory directory;
  const auto path = directory.path() / "actuators.json";
  std::ofstream(path) << json;
  try {
    read_actuators_file(path);
  } catch (const FirmwareError& error) {
    return error.what();
  }
  return "";
}

constexpr const char* kHeader = R"("format": "ep-actuators", "version": 1)";

TEST(ActuatorsFile, TheShippedFileGivesTheDefaults) {
  const FirmwareConfig config =
      read_actuators_file(std::filesystem::path(EP_SOURCE_DIR) / "firmware/linux/deploy/actuators.json");
  const FirmwareConfig defaults{};
  EXPECT_EQ(config.reply_bytes, defaults.reply_bytes);
  EXPECT_EQ(config.ranges.torque_nm.max, defaults.ranges.torque_nm.max);
  EXPECT_EQ(config.ranges.velocity_rad_s.min, defaults.ranges.velocity_rad_s.min);
  EXPECT_EQ(config.no_load_speed_rad_s, defaults.no_load_speed_rad_s);
  EXPECT_EQ(config.feedback_timeout_ticks, defaults.feedback_timeout_ticks);
  EXPECT_EQ(config.bus_of_joint, defaults.bus_of_joint);
}

TEST(ActuatorsFile, ReadsEveryKey) {
  test::TemporaryDirectory directory;
  const auto path = directory.path() / "actuators.json";
  std::ofstream(path) << "{" << kHeader << R"(, "reply_bytes": 8, "bus_of_joint": [0,0,0,1,1,1],
      "zero_offset_rad": [0.1,0,0,0,0,-0.1], "ranges": {"torque_nm": [-18, 18]},
      "feedback_timeout_ticks": 3, "max_bus_load": 0.5, "reply_can_id": 16,
      "encoder_stuck_replies": 7, "encoder_stuck_velocity_rad_s": 1.5})";
  const FirmwareConfig config = read_actuators_file(path);
  EXPECT_EQ(config.reply_bytes, 8u);
  EXPECT_EQ(config.reply_can_id, 16u);
  EXPECT_EQ(config.encoder_stuck_replies, 7u);
  EXPECT_FLOAT_EQ(config.encoder_stuck_velocity_rad_s, 1.5f);
  EXPECT_EQ(config.bus_of_joint[4], 1);
  EXPECT_FLOAT_EQ(config.zero_offset_rad[5], -0.1f);
  EXPECT_FLOAT_EQ(config.ranges.torque_nm.max, 18.0f);
  EXPECT_EQ(config.feedback_timeout_ticks, 3u);
  EXPECT_DOUBLE_EQ(config.max_bus_load, 0.5);
}

TEST(ActuatorsFile, RefusesBadKeysAndValuesByName) {
  const std::string header = std::string("{") + kHeader;
  EXPECT_NE(error_of("not json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_of("{}").find("ep-actuators"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "colour": 1})").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "reply_bytes": 7})").find("reply_bytes"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "ranges": {"kp": [5, 1]}})").find("ranges.kp"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "ranges": {"spin": [0, 1]}})").find("ranges.spin"),
            std::string::npos);
  EXPECT_NE(error_of(header + R"(, "zero_offset_rad": [0, 0]})").find("6 values"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "bus_of_joint": [0, 0, 0, 0, 0, 9]})").find("bus indices"),
            std::string::npos);
  EXPECT_NE(error_of(header + R"(, "no_load_speed_rad_s": [38, 38, 38, 38, 38, 0]})").find("positive"),
            std::string::npos);
  EXPECT_NE(error_of(header + R"(, "max_bus_load": 1.5})").find("max_bus_load"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "feedback_timeout_ticks": 0})").find("feedback_timeout_ticks"),
            std::string::npos);
  EXPECT_NE(error_of(header + R"(, "bitrate_bps": 5e6})").find("bitrate_bps"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "reply_can_id": 128})").find("reply_can_id"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "reply_can_id": 4096})").find("reply_can_id"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "encoder_stuck_replies": 0})").find("encoder_stuck_replies"),
            std::string::npos);
  EXPECT_NE(error_of(header + R"(, "encoder_stuck_velocity_rad_s": -1})")
                .find("encoder_stuck_velocity_rad_s"),
            std::string::npos);
}

}  // namespace
}  // namespace ep::firmware
