// The messages between the HIL harness on the host and its agent in the VM (docs/hil.md, "The
// tunnel"), on one byte stream (a virtio-serial port; a socket pair in tests). Each message: its
// type (1 byte), its payload's length (4 bytes, little endian), the payload. A CAN frame keeps
// its SocketCAN id word (flags in its top bits), its length and its 8 data bytes, so the relay
// passes every frame as the bus carried it, in the order it carried them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ep::hil::tunnel {

enum class MessageType : std::uint8_t {
  frame = 1,      // both ways: a CAN frame
  start = 2,      // host: start the firmware (interface, DDS domain, log path, program, arguments)
  signal = 3,     // host: send the firmware this signal (decimal text)
  exited = 4,     // guest: the firmware exited with this status (decimal text)
  ready = 5,      // guest: the agent is up and its bus open
  telemetry = 6,  // guest: one telemetry sample (JSON, tunnel_telemetry.h)
  matched = 7,    // guest: the telemetry reader matched this many writers (decimal text)
  failure = 8,    // guest: what went wrong in the agent (text); it stops after sending it
  quit = 9,       // host: the run is over: stop the firmware and exit
};

inline constexpr std::size_t kHeaderBytes = 5;
inline constexpr std::size_t kMaxPayloadBytes = 1 << 20;
inline constexpr std::size_t kFramePayloadBytes = 13;

struct Message {
  MessageType type = MessageType::frame;
  std::string payload;
};

// The bytes of `message` on the stream.
std::string encode(const Message& message);

struct WireFrame {
  std::uint32_t can_id = 0;  // SocketCAN's id word: the id and its EFF/RTR/ERR flags
  std::uint8_t size = 0;     // 0..8
  std::array<std::uint8_t, 8> data{};
};

Message frame_message(const WireFrame& frame);
// Nullopt when the payload is not a frame's (wrong length, size above 8).
std::optional<WireFrame> read_frame(std::string_view payload);

// Strings joined by NUL bytes (a start message's payload), and back.
std::string strings_payload(std::span<const std::string> strings);
std::vector<std::string> read_strings(std::string_view payload);

// Splits a byte stream into messages: append what was read, then take the complete ones.
class MessageReader {
 public:
  enum class Result { message, need_more, bad };
  void append(std::string_view bytes) { buffer_.append(bytes); }
  // `error` names what is wrong with the stream when the result is bad.
  Result next(Message& message, std::string& error);

 private:
  std::string buffer_;
  std::size_t offset_ = 0;
};

}  // namespace ep::hil::tunnel
