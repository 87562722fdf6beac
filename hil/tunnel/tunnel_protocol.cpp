#include "hil/tunnel/tunnel_protocol.h"

#include <cstring>

namespace ep::hil::tunnel {
namespace {

bool known_type(std::uint8_t type) {
  return type >= std::uint8_t(MessageType::frame) && type <= std::uint8_t(MessageType::quit);
}

}  // namespace

std::string encode(const Message& message) {
  std::string bytes(kHeaderBytes, '\0');
  bytes[0] = char(message.type);
  const std::uint32_t length = std::uint32_t(message.payload.size());
  for (int index = 0; index < 4; ++index)
    bytes[std::size_t(1 + index)] = char(length >> (8 * index));
  return bytes + message.payload;
}

Message frame_message(const WireFrame& frame) {
  std::string payload(kFramePayloadBytes, '\0');
  for (int index = 0; index < 4; ++index)
    payload[std::size_t(index)] = char(frame.can_id >> (8 * index));
  payload[4] = char(frame.size);
  std::memcpy(payload.data() + 5, frame.data.data(), frame.data.size());
  return {MessageType::frame, payload};
}

std::optional<WireFrame> read_frame(std::string_view payload) {
  if (payload.size() != kFramePayloadBytes) return std::nullopt;
  WireFrame frame;
  for (int index = 0; index < 4; ++index) {
    frame.can_id |= std::uint32_t(std::uint8_t(payload[std::size_t(index)])) << (8 * index);
  }
  frame.size = std::uint8_t(payload[4]);
  if (frame.size > 8) return std::nullopt;
  std::memcpy(frame.data.data(), payload.data() + 5, frame.data.size());
  return frame;
}

std::string strings_payload(std::span<const std::string> strings) {
  std::string payload;
  for (const std::string& text : strings) {
    payload += text;
    payload += '\0';
  }
  return payload;
}

std::vector<std::string> read_strings(std::string_view payload) {
  std::vector<std::string> strings;
  std::size_t start = 0;
  while (start < payload.size()) {
    const std::size_t end = payload.find('\0', start);
    if (end == std::string_view::npos) {
      strings.emplace_back(payload.substr(start));
      break;
    }
    strings.emplace_back(payload.substr(start, end - start));
    start = end + 1;
  }
  return strings;
}

MessageReader::Result MessageReader::next(Message& message, std::string& error) {
  const std::size_t available = buffer_.size() - offset_;
  if (available < kHeaderBytes) return Result::need_more;
  const char* header = buffer_.data() + offset_;
  const std::uint8_t type = std::uint8_t(header[0]);
  std::uint32_t length = 0;
  for (int index = 0; index < 4; ++index) {
    length |= std::uint32_t(std::uint8_t(header[1 + index])) << (8 * index);
  }
  if (!known_type(type)) {
    error = "unknown message type " + std::to_string(type);
    return Result::bad;
  }
  if (length > kMaxPayloadBytes) {
    error = "a message of " + std::to_string(length) + " bytes (at most " +
            std::to_string(kMaxPayloadBytes) + ")";
    return Result::bad;
  }
  if (available < kHeaderBytes + length) return Result::need_more;
  message.type = MessageType(type);
  message.payload.assign(header + kHeaderBytes, length);
  offset_ += kHeaderBytes + length;
  // Keep the buffer from growing: drop what was read once it is most of it.
  if (offset_ > 65536 && offset_ * 2 > buffer_.size()) {
    buffer_.erase(0, offset_);
    offset_ = 0;
  }
  return Result::message;
}

}  // namespace ep::hil::tunnel
