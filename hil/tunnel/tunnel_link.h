// One end of the tunnel: whole messages out, whole messages in, on a byte channel
// (hil/tunnel/byte_channel.h). A stream that ends or carries bytes that are no message is a
// failure the link names; nothing is thrown, so each side decides how to end.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hil/tunnel/byte_channel.h"
#include "hil/tunnel/tunnel_protocol.h"

namespace ep::hil::tunnel {

class TunnelLink {
 public:
  explicit TunnelLink(std::unique_ptr<ByteChannel> channel) : channel_(std::move(channel)) {}

  // Writes all of `message`, waiting while the stream is full. False once the link failed.
  bool send(const Message& message);
  // Keeps `message` for the next flush: a burst of frames crosses in one write.
  void queue(const Message& message) { pending_ += encode(message); }
  // Writes what was queued. False once the link failed.
  bool flush();
  // Appends the complete messages that arrive within `timeout_ms` (0: only what is there now;
  // it returns as soon as something arrived). False once the link failed (its end included).
  bool receive(std::vector<Message>& messages, int timeout_ms);

  bool failed() const { return !failure_.empty(); }
  // What ended the link: "closed by the other end", a read or write error, a bad message.
  const std::string& failure() const { return failure_; }
  ByteChannel& channel() { return *channel_; }

 private:
  std::unique_ptr<ByteChannel> channel_;
  MessageReader reader_;
  std::string pending_;
  std::string failure_;
};

}  // namespace ep::hil::tunnel
