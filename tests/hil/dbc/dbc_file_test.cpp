// The DBC file of the bus (hil/dbc/ep_mit_motors.dbc) describes the frames exactly as the
// shared codec packs them: its signals, decoded the way DBC tools decode big-endian (Motorola)
// signals, give the codec's values for random frames.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <string>

#include "shared/motor/mit_protocol.h"

namespace ep {
namespace {

struct Signal {
  int start_bit = 0;
  int length = 0;
  double factor = 1;
  double offset = 0;
};

// message id -> signal name -> signal
std::map<int, std::map<std::string, Signal>> read_dbc() {
  std::ifstream stream(std::string(EP_SOURCE_DIR) + "/hil/dbc/ep_mit_motors.dbc");
  std::map<int, std::map<std::string, Signal>> messages;
  const std::regex message(R"(^BO_ (\d+) \w+: \d+ \w+)");
  const std::regex signal(R"(^ SG_ (\w+) : (\d+)\|(\d+)@0\+ \(([-0-9.eE]+),([-0-9.eE]+)\))");
  std::string line;
  int current = -1;
  std::smatch match;
  while (std::getline(stream, line)) {
    if (std::regex_search(line, match, message)) {
      current = std::stoi(match[1]);
      messages[current];
    }
    if (std::regex_search(line, match, signal)) {
      messages[current][match[1]] = {std::stoi(match[2]), std::stoi(match[3]),
                                     std::stod(match[4]), std::stod(match[5])};
    }
  }
  return messages;
}

// DBC big-endian: the start bit is the most significant bit; bit k of byte n is 8n + k; the
// next less significant bit follows k - 1, wrapping to bit 7 of the next byte.
double decode(const Signal& signal, std::span<const std::uint8_t> data) {
  std::uint64_t raw = 0;
  int position = signal.start_bit;
  for (int bit = 0; bit < signal.length; ++bit) {
    raw = (raw << 1) | ((data[std::size_t(position / 8)] >> (position % 8)) & 1u);
    position = position % 8 == 0 ? position + 15 : position - 1;
  }
  return double(raw) * signal.factor + signal.offset;
}

TEST(DbcFile, DecodesCommandsAndRepliesAsTheSharedCodec) {
  const auto messages = read_dbc();
  ASSERT_EQ(messages.size(), 8u) << "SYNC, six commands and the reply";
  ASSERT_EQ(messages.count(0x080), 1u);
  const motor::ActuatorRanges ranges;
  std::mt19937_64 random(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  auto within = [&](const motor::ValueRange& range) {
    return range.min + unit(random) * (range.max - range.min);
  };
  for (int trial = 0; trial < 2000; ++trial) {
    motor::MotorCommand command{within(ranges.position_rad), within(ranges.velocity_rad_s),
                                within(ranges.kp), within(ranges.kd), within(ranges.torque_nm)};
    const motor::CommandFrame frame = motor::encode_command(command, ranges);
    motor::MotorCommand decoded;
    ASSERT_TRUE(motor::decode_command(frame, ranges, decoded));
    const auto& signals = messages.at(1 + trial % 6);
    EXPECT_NEAR(decode(signals.at("position"), frame), decoded.position_rad, 1e-4);
    EXPECT_NEAR(decode(signals.at("velocity"), frame), decoded.velocity_rad_s, 1e-4);
    EXPECT_NEAR(decode(signals.at("kp"), frame), decoded.kp, 1e-3);
    EXPECT_NEAR(decode(signals.at("kd"), frame), decoded.kd, 1e-5);
    EXPECT_NEAR(decode(signals.at("torque"), frame), decoded.torque_nm, 1e-4);

    motor::MotorReply reply;
    reply.motor_id = std::uint8_t(1 + trial % 6);
    reply.position_rad = within(ranges.position_rad);
    reply.velocity_rad_s = within(ranges.velocity_rad_s);
    reply.torque_nm = within(ranges.torque_nm);
    reply.has_status = true;
    reply.temperature_c = std::int16_t(trial % 100);
    reply.error_code = std::uint8_t(trial % 7);
    std::array<std::uint8_t, motor::kReplyWithStatusSize> data{};
    motor::encode_reply(reply, ranges, data);
    motor::MotorReply back;
    ASSERT_TRUE(motor::decode_reply(data, ranges, back));
    const auto& reply_signals = messages.at(0);
    EXPECT_EQ(decode(reply_signals.at("motor_id"), data), reply.motor_id);
    EXPECT_NEAR(decode(reply_signals.at("position"), data), back.position_rad, 1e-4);
    EXPECT_NEAR(decode(reply_signals.at("velocity"), data), back.velocity_rad_s, 1e-4);
    EXPECT_NEAR(decode(reply_signals.at("torque"), data), back.torque_nm, 1e-4);
    EXPECT_EQ(decode(reply_signals.at("temperature"), data), reply.temperature_c);
    EXPECT_EQ(decode(reply_signals.at("error_code"), data), reply.error_code);
  }
}

}  // namespace
}  // namespace ep
