// SHA-256 (FIPS 180-4), for the identity of models, configs and weights files: a design file
// names the hash of the model it was trained on, and the firmware's weights file will too.
// Header-only, no heap, usable on the host and the target alike.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace ep::util {

using Sha256Digest = std::array<std::uint8_t, 32>;

class Sha256 {
 public:
  Sha256() = default;

  void update(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    total_bytes_ += size;
    while (size > 0) {
      const std::size_t take = std::min(size, block_.size() - block_used_);
      for (std::size_t index = 0; index < take; ++index) block_[block_used_ + index] = bytes[index];
      block_used_ += take;
      bytes += take;
      size -= take;
      if (block_used_ == block_.size()) {
        compress();
        block_used_ = 0;
      }
    }
  }
  void update(std::string_view text) { update(text.data(), text.size()); }

  Sha256Digest finish() {
    const std::uint64_t bit_length = total_bytes_ * 8;
    const std::uint8_t pad = 0x80;
    update(&pad, 1);
    const std::uint8_t zero = 0;
    while (block_used_ != 56) update(&zero, 1);
    std::uint8_t length[8];
    for (int index = 0; index < 8; ++index) length[index] = std::uint8_t(bit_length >> (56 - 8 * index));
    update(length, 8);
    Sha256Digest digest{};
    for (int word = 0; word < 8; ++word) {
      for (int byte = 0; byte < 4; ++byte) {
        digest[std::size_t(4 * word + byte)] = std::uint8_t(state_[std::size_t(word)] >> (24 - 8 * byte));
      }
    }
    return digest;
  }

 private:
  static constexpr std::uint32_t rotate_right(std::uint32_t value, int bits) {
    return (value >> bits) | (value << (32 - bits));
  }

  void compress() {
    static constexpr std::array<std::uint32_t, 64> kRound = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
        0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
        0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
        0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
        0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
        0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
        0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
        0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
        0xc67178f2};
    std::array<std::uint32_t, 64> schedule{};
    for (int index = 0; index < 16; ++index) {
      schedule[std::size_t(index)] = std::uint32_t(block_[std::size_t(4 * index)]) << 24 |
                                     std::uint32_t(block_[std::size_t(4 * index + 1)]) << 16 |
                                     std::uint32_t(block_[std::size_t(4 * index + 2)]) << 8 |
                                     std::uint32_t(block_[std::size_t(4 * index + 3)]);
    }
    for (std::size_t index = 16; index < 64; ++index) {
      const std::uint32_t s0 = rotate_right(schedule[index - 15], 7) ^
                               rotate_right(schedule[index - 15], 18) ^ (schedule[index - 15] >> 3);
      const std::uint32_t s1 = rotate_right(schedule[index - 2], 17) ^
                               rotate_right(schedule[index - 2], 19) ^ (schedule[index - 2] >> 10);
      schedule[index] = schedule[index - 16] + s0 + schedule[index - 7] + s1;
    }
    std::array<std::uint32_t, 8> v = state_;
    for (std::size_t index = 0; index < 64; ++index) {
      const std::uint32_t s1 = rotate_right(v[4], 6) ^ rotate_right(v[4], 11) ^ rotate_right(v[4], 25);
      const std::uint32_t choice = (v[4] & v[5]) ^ (~v[4] & v[6]);
      const std::uint32_t temporary1 = v[7] + s1 + choice + kRound[index] + schedule[index];
      const std::uint32_t s0 = rotate_right(v[0], 2) ^ rotate_right(v[0], 13) ^ rotate_right(v[0], 22);
      const std::uint32_t majority = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
      const std::uint32_t temporary2 = s0 + majority;
      v[7] = v[6];
      v[6] = v[5];
      v[5] = v[4];
      v[4] = v[3] + temporary1;
      v[3] = v[2];
      v[2] = v[1];
      v[1] = v[0];
      v[0] = temporary1 + temporary2;
    }
    for (std::size_t index = 0; index < 8; ++index) state_[index] += v[index];
  }

  std::array<std::uint32_t, 8> state_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                         0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::array<std::uint8_t, 64> block_{};
  std::size_t block_used_ = 0;
  std::uint64_t total_bytes_ = 0;
};

// Lower-case hexadecimal of a digest (64 characters).
inline std::array<char, 64> to_hex(const Sha256Digest& digest) {
  constexpr char kDigits[] = "0123456789abcdef";
  std::array<char, 64> text{};
  for (std::size_t index = 0; index < digest.size(); ++index) {
    text[2 * index] = kDigits[digest[index] >> 4];
    text[2 * index + 1] = kDigits[digest[index] & 0xF];
  }
  return text;
}

}  // namespace ep::util
