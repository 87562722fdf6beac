// The actuators file (shared/motor/actuators_file.h): the shipped one gives the declared
// defaults, every key is read, and every bad key or value is refused with its name.
#include "shared/motor/actuators_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

namespace ep::motor {
namespace {

// The message of a refused file; "" when it was accepted.
std::string error_of(const std::string& text) {
  ActuatorsConfig config;
  const ActuatorsFileResult result = parse_actuators_file(text, config);
  return result.ok ? "" : result.message.data();
}

constexpr const char* kHeader = R"({"format": "ep-actuators", "version": 2)";

TEST(ActuatorsFile, TheShippedFileGivesTheDeclaredDefaults) {
  std::ifstream stream(std::string(EP_SOURCE_DIR) + "/firmware/linux/deploy/actuators.json");
  const std::string text{std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
  ActuatorsConfig config;
  config.reply_bytes = 0;  // must be overwritten by the parse
  ASSERT_TRUE(parse_actuators_file(text, config).ok) << error_of(text);
  const ActuatorsConfig defaults{};
  EXPECT_EQ(config.reply_bytes, std::size_t(kReplyBytes.default_value));
  EXPECT_EQ(config.reply_can_id, defaults.reply_can_id);
  EXPECT_EQ(config.ranges.torque_nm.max, defaults.ranges.torque_nm.max);
  EXPECT_EQ(config.ranges.velocity_rad_s.min, defaults.ranges.velocity_rad_s.min);
  EXPECT_EQ(config.ranges.position_rad.max, defaults.ranges.position_rad.max);
  EXPECT_EQ(config.feedback_timeout_ticks, std::uint32_t(kFeedbackTimeout.default_value));
  EXPECT_EQ(config.encoder_stuck_replies, std::uint32_t(kEncoderStuckReplies.default_value));
  EXPECT_EQ(config.bus_of_joint, defaults.bus_of_joint);
}

TEST(ActuatorsFile, ReadsEveryKey) {
  const std::string text = std::string(kHeader) + R"(, "reply_bytes": 8,
      "bus_of_joint": [0,0,0,1,1,1], "zero_offset_rad": [0.1,0,0,0,0,-0.1],
      "ranges": {"torque_nm": [-18, 18], "kp": [0, 100]}, "feedback_timeout_ticks": 3,
      "max_bus_load": 0.5, "reply_can_id": 16, "arming_timeout_ticks": 50,
      "joint_range_margin_rad": 0.2, "bitrate_bps": 500000, "encoder_stuck_replies": 7,
      "encoder_stuck_velocity_rad_s": 1.5, "rejected_feedback_ticks": 4, "bad_sync_frames": 3,
      "early_sync_fraction": 0.1})";
  ActuatorsConfig config;
  ASSERT_TRUE(parse_actuators_file(text, config).ok) << error_of(text);
  EXPECT_EQ(config.reply_bytes, 8u);
  EXPECT_EQ(config.reply_can_id, 16u);
  EXPECT_EQ(config.encoder_stuck_replies, 7u);
  EXPECT_FLOAT_EQ(config.encoder_stuck_velocity_rad_s, 1.5f);
  EXPECT_EQ(config.bus_of_joint[4], 1);
  EXPECT_FLOAT_EQ(config.zero_offset_rad[5], -0.1f);
  EXPECT_FLOAT_EQ(config.ranges.torque_nm.max, 18.0f);
  EXPECT_FLOAT_EQ(config.ranges.kp.max, 100.0f);
  EXPECT_FLOAT_EQ(config.ranges.velocity_rad_s.max, 50.0f);  // not given: the default
  EXPECT_EQ(config.feedback_timeout_ticks, 3u);
  EXPECT_EQ(config.arming_timeout_ticks, 50u);
  EXPECT_FLOAT_EQ(config.joint_range_margin_rad, 0.2f);
  EXPECT_DOUBLE_EQ(config.bitrate_bps, 500000.0);
  EXPECT_DOUBLE_EQ(config.max_bus_load, 0.5);
  EXPECT_EQ(config.rejected_feedback_ticks, 4u);
  EXPECT_EQ(config.bad_sync_frames, 3u);
  EXPECT_DOUBLE_EQ(config.early_sync_fraction, 0.1);
}

TEST(ActuatorsFile, RefusesBadKeysAndValuesByName) {
  const std::string header = kHeader;
  EXPECT_NE(error_of("not json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_of("{}").find("ep-actuators"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "colour": 1})").find("colour: unknown key"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "reply_bytes": 7})").find("reply_bytes"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "reply_bytes": 6.5})").find("reply_bytes"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "ranges": {"kp": [5, 1]}})").find("ranges.kp"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "ranges": {"spin": [0, 1]}})").find("ranges.spin"),
            std::string::npos);
  EXPECT_NE(error_of(header + R"(, "ranges": {"kd": [0, 1, 2]}})").find("ranges.kd"),
            std::string::npos);
  EXPECT_NE(error_of(header + R"(, "zero_offset_rad": [0, 0]})").find("6 values"), std::string::npos);
  EXPECT_NE(error_of(header + R"(, "bus_of_joint": [0, 0, 0, 0, 0, 9]})").find("bus indices"),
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
  EXPECT_NE(error_of(header + R"(, "feedback_timeout_ticks": "5"})").find("must be a number"),
            std::string::npos);
  EXPECT_NE(error_of(header + R"(, "reply_bytes": 6,})").find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_of(header + "} trailing").find("not valid JSON"), std::string::npos);
}

TEST(ActuatorsFile, RefusesVersionOneAndSaysTheNoLoadSpeedMoved) {
  const std::string message = error_of(R"({"format": "ep-actuators", "version": 1,
      "no_load_speed_rad_s": [38, 38, 38, 38, 38, 38]})");
  EXPECT_NE(message.find("version"), std::string::npos) << message;
  EXPECT_NE(message.find("weights file"), std::string::npos) << message;
  EXPECT_NE(error_of(std::string(kHeader) + R"(, "no_load_speed_rad_s": [38, 38, 38, 38, 38, 38]})")
                .find("weights file"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"format": "ep-actuators", "version": 3})").find("version"),
            std::string::npos);
}

}  // namespace
}  // namespace ep::motor
