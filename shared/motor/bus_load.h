// Load of a classic CAN bus (docs/design.md section 8.7): worst-case bits per frame with
// bit stuffing, and the share of the bitrate a control loop uses. The firmware refuses a
// configuration whose load is impossible.
#pragma once

#include <cstddef>

namespace ep::motor {

// Bits on the wire of a classic CAN data frame with an 11-bit id and `data_bytes` bytes, worst
// case: 47 bits of framing (SOF, id, control, CRC, delimiters, ACK, EOF, interframe space) plus
// the data, plus one stuff bit per 4 bits of the 34 + 8 n stuffable bits. 8 bytes: 135 bits.
constexpr std::size_t worst_case_frame_bits(std::size_t data_bytes) {
  const std::size_t stuffable = 34 + 8 * data_bytes;
  return 47 + 8 * data_bytes + (stuffable - 1) / 4;
}

// Fraction of `bitrate_bps` used by `motors` command (8 bytes) and reply (`reply_bytes`) pairs
// at `rate_hz` per motor. Above 1 the bus cannot carry it; a margin is wise well below that.
constexpr double bus_load(std::size_t motors, double rate_hz, std::size_t reply_bytes,
                          double bitrate_bps) {
  const double bits_per_tick =
      double(motors) * double(worst_case_frame_bits(8) + worst_case_frame_bits(reply_bytes));
  return bits_per_tick * rate_hz / bitrate_bps;
}

}  // namespace ep::motor
