// The MIT motor protocol codec (shared/motor/mit_protocol.h) and the bus budget
// (shared/motor/bus_load.h): bit layout, round trips at the range edges, clamping, frame sizes.
#include "shared/motor/mit_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shared/motor/bus_load.h"

namespace ep::motor {
namespace {

const ActuatorRanges kRanges{};

TEST(MitProtocol, PacksCommandFieldsBigEndianInTheirBitPositions) {
  const MotorCommand command{kRanges.position_rad.max, kRanges.velocity_rad_s.min, kRanges.kp.max,
                             kRanges.kd.min, kRanges.torque_nm.max};
  const CommandFrame frame = encode_command(command, kRanges);
  const CommandFrame expected{0xFF, 0xFF, 0x00, 0x0F, 0xFF, 0x00, 0x0F, 0xFF};
  EXPECT_EQ(frame, expected);
  const MotorCommand zero_torque{0, 0, 0, 0, 0};
  const CommandFrame middle = encode_command(zero_torque, kRanges);
  // p = 0 is the middle of +-12.5: round(65535 / 2) = 32768 = 0x8000; t = 0: 2048 = 0x800.
  EXPECT_EQ(middle[0], 0x80);
  EXPECT_EQ(middle[1], 0x00);
  EXPECT_EQ(middle[6] & 0x0F, 0x08);
  EXPECT_EQ(middle[7], 0x00);
}

TEST(MitProtocol, RangeEdgesRoundTripExactly) {
  for (const bool at_max : {false, true}) {
    auto edge = [&](const ValueRange& range) { return at_max ? range.max : range.min; };
    const MotorCommand command{edge(kRanges.position_rad), edge(kRanges.velocity_rad_s),
                               edge(kRanges.kp), edge(kRanges.kd), edge(kRanges.torque_nm)};
    MotorCommand decoded;
    ASSERT_TRUE(decode_command(encode_command(command, kRanges), kRanges, decoded));
    EXPECT_FLOAT_EQ(decoded.position_rad, command.position_rad);
    EXPECT_FLOAT_EQ(decoded.velocity_rad_s, command.velocity_rad_s);
    EXPECT_FLOAT_EQ(decoded.kp, command.kp);
    EXPECT_FLOAT_EQ(decoded.kd, command.kd);
    EXPECT_FLOAT_EQ(decoded.torque_nm, command.torque_nm);
  }
}

TEST(MitProtocol, OutOfRangeValuesAreClampedToTheRange) {
  const MotorCommand wild{100.0f, -1000.0f, 1e6f, -3.0f, std::nanf("")};
  MotorCommand decoded;
  ASSERT_TRUE(decode_command(encode_command(wild, kRanges), kRanges, decoded));
  EXPECT_FLOAT_EQ(decoded.position_rad, kRanges.position_rad.max);
  EXPECT_FLOAT_EQ(decoded.velocity_rad_s, kRanges.velocity_rad_s.min);
  EXPECT_FLOAT_EQ(decoded.kp, kRanges.kp.max);
  EXPECT_FLOAT_EQ(decoded.kd, kRanges.kd.min);
  EXPECT_FLOAT_EQ(decoded.torque_nm, kRanges.torque_nm.min);  // NaN never commands torque
}

TEST(MitProtocol, RandomCommandsAndRepliesRoundTripWithinHalfAStep) {
  std::mt19937_64 random(606);
  auto draw = [&](const ValueRange& range) {
    return std::uniform_real_distribution<float>(range.min, range.max)(random);
  };
  for (int trial = 0; trial < 20000; ++trial) {
    const MotorCommand command{draw(kRanges.position_rad), draw(kRanges.velocity_rad_s),
                               draw(kRanges.kp), draw(kRanges.kd), draw(kRanges.torque_nm)};
    MotorCommand decoded;
    ASSERT_TRUE(decode_command(encode_command(command, kRanges), kRanges, decoded));
    // Half a step, plus float rounding of the scaling.
    auto tolerance = [](const ValueRange& range, int bits) {
      return 0.5f * value_step(range, bits) * 1.001f + 1e-5f;
    };
    ASSERT_NEAR(decoded.position_rad, command.position_rad, tolerance(kRanges.position_rad, 16));
    ASSERT_NEAR(decoded.velocity_rad_s, command.velocity_rad_s, tolerance(kRanges.velocity_rad_s, 12));
    ASSERT_NEAR(decoded.kp, command.kp, tolerance(kRanges.kp, 12));
    ASSERT_NEAR(decoded.kd, command.kd, tolerance(kRanges.kd, 12));
    ASSERT_NEAR(decoded.torque_nm, command.torque_nm, tolerance(kRanges.torque_nm, 12));

    MotorReply reply;
    reply.motor_id = std::uint8_t(1 + trial % 127);
    reply.position_rad = draw(kRanges.position_rad);
    reply.velocity_rad_s = draw(kRanges.velocity_rad_s);
    reply.torque_nm = draw(kRanges.torque_nm);
    reply.has_status = trial % 2 == 0;
    reply.temperature_c = std::int16_t(trial % 120 - 20);
    reply.error_code = std::uint8_t(trial % 7);
    std::array<std::uint8_t, kReplyWithStatusSize> bytes{};
    const std::size_t size = encode_reply(reply, kRanges, bytes);
    MotorReply back;
    ASSERT_TRUE(decode_reply(std::span(bytes).first(size), kRanges, back));
    ASSERT_EQ(back.motor_id, reply.motor_id);
    ASSERT_NEAR(back.position_rad, reply.position_rad, tolerance(kRanges.position_rad, 16));
    ASSERT_NEAR(back.velocity_rad_s, reply.velocity_rad_s, tolerance(kRanges.velocity_rad_s, 12));
    ASSERT_NEAR(back.torque_nm, reply.torque_nm, tolerance(kRanges.torque_nm, 12));
    ASSERT_EQ(back.has_status, reply.has_status);
    ASSERT_EQ(back.temperature_c, reply.has_status ? reply.temperature_c : 0);
    ASSERT_EQ(back.error_code, reply.has_status ? reply.error_code : 0);
  }
}

TEST(MitProtocol, MarksRepliesWhosePositionOrVelocitySitsAtAnEndOfTheEncoding) {
  const auto decoded = [](float position_rad, float velocity_rad_s) {
    MotorReply reply;
    reply.position_rad = position_rad;
    reply.velocity_rad_s = velocity_rad_s;
    std::array<std::uint8_t, kReplyWithStatusSize> bytes{};
    const std::size_t size = encode_reply(reply, kRanges, bytes);
    MotorReply read;
    EXPECT_TRUE(decode_reply(std::span(bytes).first(size), kRanges, read));
    return read;
  };
  EXPECT_FALSE(decoded(0.0f, 0.0f).at_encoding_end);
  const float position_step = value_step(kRanges.position_rad, 16);
  const float velocity_step = value_step(kRanges.velocity_rad_s, 12);
  EXPECT_FALSE(decoded(kRanges.position_rad.max - position_step, 0.0f).at_encoding_end);
  EXPECT_FALSE(decoded(0.0f, kRanges.velocity_rad_s.min + velocity_step).at_encoding_end);
  EXPECT_TRUE(decoded(kRanges.position_rad.max, 0.0f).at_encoding_end);
  EXPECT_TRUE(decoded(kRanges.position_rad.min - 1.0f, 0.0f).at_encoding_end);  // clamped
  EXPECT_TRUE(decoded(0.0f, kRanges.velocity_rad_s.max).at_encoding_end);
  EXPECT_TRUE(decoded(0.0f, kRanges.velocity_rad_s.min).at_encoding_end);
}

TEST(MitProtocol, RefusesFramesOfTheWrongSize) {
  const std::array<std::uint8_t, 9> bytes{};
  MotorCommand command;
  MotorReply reply;
  for (std::size_t size = 0; size <= bytes.size(); ++size) {
    const auto frame = std::span(bytes).first(size);
    EXPECT_EQ(decode_command(frame, kRanges, command), size == 8) << size;
    EXPECT_EQ(decode_reply(frame, kRanges, reply), size == 6 || size == 8) << size;
    if (size != 8) {
      EXPECT_EQ(classify_command(frame), CommandKind::invalid);
    }
  }
}

TEST(MitProtocol, ClassifiesTheSpecialFrames) {
  EXPECT_EQ(classify_command(kEnterMotorMode), CommandKind::enter_motor_mode);
  EXPECT_EQ(classify_command(kExitMotorMode), CommandKind::exit_motor_mode);
  EXPECT_EQ(classify_command(kSetZero), CommandKind::set_zero);
  // All fields at their maxima is a motion command, not a special frame.
  EXPECT_EQ(classify_command(special_frame(0xFF)), CommandKind::motion);
  EXPECT_EQ(classify_command(encode_command(MotorCommand{}, kRanges)), CommandKind::motion);
}

TEST(BusLoad, MatchesTheDesignBudget) {
  EXPECT_EQ(worst_case_frame_bits(8), 135u);
  EXPECT_EQ(worst_case_frame_bits(6), 115u);
  EXPECT_EQ(worst_case_frame_bits(0), 55u);
  // Six motors at 200 Hz, command plus 6-byte reply: about a third of 1 Mbit/s.
  EXPECT_NEAR(bus_load(6, 200.0, 6, 1e6), 0.30, 1e-12);
  // At 1 kHz one bus is over capacity.
  EXPECT_GT(bus_load(6, 1000.0, 8, 1e6), 1.0);
}

}  // namespace
}  // namespace ep::motor
