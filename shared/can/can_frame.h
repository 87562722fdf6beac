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
  std::span<const std::uint8_t> bytes() const { return std::span(data).first(size); }
};

// Accept frames whose id & mask == id & mask (the kernel filters them).
struct IdFilter {
  std::uint32_t id;
  std::uint32_t mask;
};

}  // namespace ep::can
