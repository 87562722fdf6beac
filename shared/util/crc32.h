// CRC-32 as in zlib, PNG and Ethernet (IEEE 802.3: reflected polynomial 0xEDB88320, initial and
// final XOR 0xFFFFFFFF); crc32("123456789") = 0xCBF43926. Guards the weights file against
// corruption in storage or transfer; it is not a defence against tampering (signatures are).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace ep::util {

namespace crc32_detail {

constexpr std::array<std::uint32_t, 256> make_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t byte = 0; byte < 256; ++byte) {
    std::uint32_t value = byte;
    for (int bit = 0; bit < 8; ++bit) value = (value & 1u) ? (value >> 1) ^ 0xEDB88320u : value >> 1;
    table[byte] = value;
  }
  return table;
}

inline constexpr std::array<std::uint32_t, 256> kTable = make_table();

}  // namespace crc32_detail

// CRC-32 of `bytes`. Continue a running CRC by passing the previous result as `crc`.
constexpr std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0) {
  crc = ~crc;
  for (const std::uint8_t byte : bytes) {
    crc = crc32_detail::kTable[(crc ^ byte) & 0xFFu] ^ (crc >> 8);
  }
  return ~crc;
}

}  // namespace ep::util
