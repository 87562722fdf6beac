// The MIT Mini Cheetah CAN protocol of T-Motor AK and CubeMars actuators (bgkatz motorcontrol,
// "MIT mode"), docs/design.md 8.6. Classic CAN frames, standard 11-bit ids; values are
// unsigned fixed-point over configured ranges, packed big-endian:
//
//   command, host -> motor id (8 bytes):  [p 16 | v 12 | kp 12 | kd 12 | t 12]
//   reply, motor -> host (6 bytes):       [motor id 8 | p 16 | v 12 | t 12]
//   reply with status (8 bytes, newer CubeMars firmware): the 6 above, temperature [degC + 40]
//                                         and an error code (0: none)
//   special commands (8 bytes):           FF FF FF FF FF FF FF FC enter motor mode,
//                                         ... FD exit motor mode, ... FE set position zero
//
// The ranges differ between actuator models and firmware versions, so they are configuration
// (ActuatorRanges, declared with their AK80-6-class defaults in shared/motor/actuator_description.h),
// never constants. Encoding clamps out-of-range values to the range; decoding checks the frame
// size. No heap, no exceptions: usable on the firmware core.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "shared/motor/actuator_description.h"

namespace ep::motor {

inline constexpr std::size_t kCommandSize = 8;
inline constexpr std::size_t kReplySize = 6;
inline constexpr std::size_t kReplyWithStatusSize = 8;

struct MotorCommand {
  float position_rad = 0;
  float velocity_rad_s = 0;
  float kp = 0;
  float kd = 0;
  float torque_nm = 0;  // feed-forward torque; with kp = kd = 0 the motor is a torque source
};

struct MotorReply {
  std::uint8_t motor_id = 0;
  float position_rad = 0;
  float velocity_rad_s = 0;
  float torque_nm = 0;
  bool has_status = false;          // an 8-byte reply
  std::int16_t temperature_c = 0;   // with status
  std::uint8_t error_code = 0;      // with status; 0: none
  // The position or velocity sits at an end of its encoding. A driver packs any value beyond
  // the range as that end, so such a reading says only "somewhere beyond": no measurement.
  bool at_encoding_end = false;
};

enum class CommandKind { motion, enter_motor_mode, exit_motor_mode, set_zero, invalid };

using CommandFrame = std::array<std::uint8_t, kCommandSize>;

constexpr CommandFrame special_frame(std::uint8_t last) {
  return {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, last};
}
inline constexpr CommandFrame kEnterMotorMode = special_frame(0xFC);
inline constexpr CommandFrame kExitMotorMode = special_frame(0xFD);
inline constexpr CommandFrame kSetZero = special_frame(0xFE);

// x in [range.min, range.max] (clamped; NaN gives min) to round((x - min) / span * (2^bits - 1)).
inline std::uint32_t pack_value(float value, const ValueRange& range, int bits) {
  const std::uint32_t top = (std::uint32_t(1) << bits) - 1;
  if (!(value > range.min)) return 0;
  if (value >= range.max) return top;
  const float steps = (value - range.min) / (range.max - range.min) * float(top);
  return std::uint32_t(std::lround(steps));
}

inline float unpack_value(std::uint32_t packed, const ValueRange& range, int bits) {
  const std::uint32_t top = (std::uint32_t(1) << bits) - 1;
  return range.min + float(packed) * (range.max - range.min) / float(top);
}

// One step of a packed value: the resolution of the encoding.
inline float value_step(const ValueRange& range, int bits) {
  return (range.max - range.min) / float((std::uint32_t(1) << bits) - 1);
}

inline CommandFrame encode_command(const MotorCommand& command, const ActuatorRanges& ranges) {
  const std::uint32_t p = pack_value(command.position_rad, ranges.position_rad, 16);
  const std::uint32_t v = pack_value(command.velocity_rad_s, ranges.velocity_rad_s, 12);
  const std::uint32_t kp = pack_value(command.kp, ranges.kp, 12);
  const std::uint32_t kd = pack_value(command.kd, ranges.kd, 12);
  const std::uint32_t t = pack_value(command.torque_nm, ranges.torque_nm, 12);
  return {std::uint8_t(p >> 8),
          std::uint8_t(p & 0xFF),
          std::uint8_t(v >> 4),
          std::uint8_t(((v & 0xF) << 4) | (kp >> 8)),
          std::uint8_t(kp & 0xFF),
          std::uint8_t(kd >> 4),
          std::uint8_t(((kd & 0xF) << 4) | (t >> 8)),
          std::uint8_t(t & 0xFF)};
}

// What a command frame asks for (the motor side: the HIL plant's emulated drivers).
inline CommandKind classify_command(std::span<const std::uint8_t> data) {
  if (data.size() != kCommandSize) return CommandKind::invalid;
  bool special = true;
  for (std::size_t index = 0; index + 1 < kCommandSize; ++index) special &= data[index] == 0xFF;
  if (special) {
    switch (data[7]) {
      case 0xFC: return CommandKind::enter_motor_mode;
      case 0xFD: return CommandKind::exit_motor_mode;
      case 0xFE: return CommandKind::set_zero;
      default: break;
    }
  }
  return CommandKind::motion;
}

// Decodes a motion command; false for a frame of the wrong size.
inline bool decode_command(std::span<const std::uint8_t> data, const ActuatorRanges& ranges,
                           MotorCommand& command) {
  if (data.size() != kCommandSize) return false;
  const std::uint32_t p = (std::uint32_t(data[0]) << 8) | data[1];
  const std::uint32_t v = (std::uint32_t(data[2]) << 4) | (data[3] >> 4);
  const std::uint32_t kp = (std::uint32_t(data[3] & 0xF) << 8) | data[4];
  const std::uint32_t kd = (std::uint32_t(data[5]) << 4) | (data[6] >> 4);
  const std::uint32_t t = (std::uint32_t(data[6] & 0xF) << 8) | data[7];
  command.position_rad = unpack_value(p, ranges.position_rad, 16);
  command.velocity_rad_s = unpack_value(v, ranges.velocity_rad_s, 12);
  command.kp = unpack_value(kp, ranges.kp, 12);
  command.kd = unpack_value(kd, ranges.kd, 12);
  command.torque_nm = unpack_value(t, ranges.torque_nm, 12);
  return true;
}

// The reply's bytes: 6, or 8 with `reply.has_status`. Returns the frame size.
inline std::size_t encode_reply(const MotorReply& reply, const ActuatorRanges& ranges,
                                std::array<std::uint8_t, kReplyWithStatusSize>& data) {
  const std::uint32_t p = pack_value(reply.position_rad, ranges.position_rad, 16);
  const std::uint32_t v = pack_value(reply.velocity_rad_s, ranges.velocity_rad_s, 12);
  const std::uint32_t t = pack_value(reply.torque_nm, ranges.torque_nm, 12);
  data = {reply.motor_id,
          std::uint8_t(p >> 8),
          std::uint8_t(p & 0xFF),
          std::uint8_t(v >> 4),
          std::uint8_t(((v & 0xF) << 4) | (t >> 8)),
          std::uint8_t(t & 0xFF),
          0,
          0};
  if (!reply.has_status) return kReplySize;
  const int temperature = reply.temperature_c + 40;
  data[6] = std::uint8_t(temperature < 0 ? 0 : (temperature > 255 ? 255 : temperature));
  data[7] = reply.error_code;
  return kReplyWithStatusSize;
}

// Decodes a 6- or 8-byte reply; false for any other size.
inline bool decode_reply(std::span<const std::uint8_t> data, const ActuatorRanges& ranges,
                         MotorReply& reply) {
  if (data.size() != kReplySize && data.size() != kReplyWithStatusSize) return false;
  reply.motor_id = data[0];
  const std::uint32_t p = (std::uint32_t(data[1]) << 8) | data[2];
  const std::uint32_t v = (std::uint32_t(data[3]) << 4) | (data[4] >> 4);
  const std::uint32_t t = (std::uint32_t(data[4] & 0xF) << 8) | data[5];
  reply.position_rad = unpack_value(p, ranges.position_rad, 16);
  reply.velocity_rad_s = unpack_value(v, ranges.velocity_rad_s, 12);
  reply.torque_nm = unpack_value(t, ranges.torque_nm, 12);
  reply.at_encoding_end = p == 0 || p == 0xFFFF || v == 0 || v == 0xFFF;
  reply.has_status = data.size() == kReplyWithStatusSize;
  reply.temperature_c = reply.has_status ? std::int16_t(int(data[6]) - 40) : std::int16_t(0);
  reply.error_code = reply.has_status ? data[7] : std::uint8_t(0);
  return true;
}

}  // namespace ep::motor
