// Bounded little-endian byte cursors for binary files: a writer into and a reader out of a
// caller's buffer. Neither ever touches a byte outside its span; running past the end sets a
// flag instead, which the caller checks once at the end (no exceptions, no heap).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

namespace ep::util {

class LittleEndianWriter {
 public:
  explicit LittleEndianWriter(std::span<std::uint8_t> buffer) : buffer_(buffer) {}

  template <typename Integer>
    requires std::is_integral_v<Integer>
  void put(Integer value) {
    using Unsigned = std::make_unsigned_t<Integer>;
    const Unsigned bits = Unsigned(value);
    for (std::size_t byte = 0; byte < sizeof(Integer); ++byte) {
      put_byte(std::uint8_t((bits >> (8 * byte)) & 0xFFu));
    }
  }
  void put_bytes(std::span<const std::uint8_t> bytes) {
    for (const std::uint8_t byte : bytes) put_byte(byte);
  }
  std::size_t position() const { return position_; }
  bool overflowed() const { return overflowed_; }

 private:
  void put_byte(std::uint8_t byte) {
    if (position_ < buffer_.size()) {
      buffer_[position_] = byte;
    } else {
      overflowed_ = true;
    }
    ++position_;
  }
  std::span<std::uint8_t> buffer_;
  std::size_t position_ = 0;
  bool overflowed_ = false;
};

class LittleEndianReader {
 public:
  explicit LittleEndianReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  // The next value, or 0 once past the end (then exhausted() is true).
  template <typename Integer>
    requires std::is_integral_v<Integer>
  Integer get() {
    using Unsigned = std::make_unsigned_t<Integer>;
    Unsigned bits = 0;
    for (std::size_t byte = 0; byte < sizeof(Integer); ++byte) {
      bits = Unsigned(bits | (Unsigned(get_byte()) << (8 * byte)));
    }
    return Integer(bits);
  }
  void get_bytes(std::span<std::uint8_t> out) {
    for (std::uint8_t& byte : out) byte = get_byte();
  }
  void skip(std::size_t count) {
    for (std::size_t byte = 0; byte < count; ++byte) get_byte();
  }
  std::size_t position() const { return position_; }
  bool exhausted() const { return exhausted_; }

 private:
  std::uint8_t get_byte() {
    if (position_ >= bytes_.size()) {
      exhausted_ = true;
      return 0;
    }
    return bytes_[position_++];
  }
  std::span<const std::uint8_t> bytes_;
  std::size_t position_ = 0;
  bool exhausted_ = false;
};

}  // namespace ep::util
