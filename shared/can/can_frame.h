// A classic CAN frame as this project's code passes it around, and a kernel id filter: plain
// data with no OS headers, so the portable firmware core can take frames too
// (shared/can/can_socket.h is the Linux side).
#pragma once

#include <array>
#include <cstdint>
#include <span>

namespace ep::can {

struct Frame {
  std::uint32_t id = 0;  // 11-bit standard id
  std::uint8_t size = 0;
  std::array<std::uint8_t, 8> data{};
  // Received frames only. `echo`: this socket sent it (SocketCAN's loopback of a node's own
  // frames, CAN_RAW_RECV_OWN_MSGS), so it is not another node's. `timestamp_ns`: when the kernel
  // took it off the bus [ns, CLOCK_REALTIME]; 0 when the bus gave no time.
  bool echo = false;
  std::int64_t timestamp_ns = 0;
  std::span<const std::uint8_t> bytes() const { return std::span(data).first(size); }
};

// A frame of `bytes` (at most 8; more are cut) on `id`.
inline Frame make_frame(std::uint32_t id, std::span<const std::uint8_t> bytes) {
  Frame frame;
  frame.id = id;
  frame.size = std::uint8_t(bytes.size() < frame.data.size() ? bytes.size() : frame.data.size());
  for (std::size_t index = 0; index < frame.size; ++index) frame.data[index] = bytes[index];
  return frame;
}

// Accept frames whose id & mask == id & mask (the kernel filters them).
struct IdFilter {
  std::uint32_t id;
  std::uint32_t mask;
};

}  // namespace ep::can
