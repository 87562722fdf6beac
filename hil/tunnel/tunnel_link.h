// One end of the tunnel's byte stream: whole messages out, whole messages in, on a
// non-blocking descriptor (the host's Unix socket to qemu's chardev, or the guest's
// virtio-serial port). A stream that ends or carries bytes that are no message is a failure the
// link names; nothing is thrown, so each side decides how to end.
#pragma once

#include <string>
#include <vector>

#include "hil/tunnel/tunnel_protocol.h"

namespace ep::hil::tunnel {

class TunnelLink {
 public:
  // Takes `fd` (a connected stream) and makes it non-blocking.
  explicit TunnelLink(int fd);
  ~TunnelLink();
  TunnelLink(const TunnelLink&) = delete;
  TunnelLink& operator=(const TunnelLink&) = delete;

  // Writes all of `message`, waiting while the stream is full. False once the link failed.
  bool send(const Message& message);
  // Keeps `message` for the next flush: a burst of frames crosses in one write (each write to a
  // virtio-serial port costs the VM an exit).
  void queue(const Message& message) { pending_ += encode(message); }
  // Writes what was queued. False once the link failed.
  bool flush();
  // Appends the complete messages that arrive within `timeout_ms` (0: only what is there now;
  // it returns as soon as something arrived). False once the link failed (its end included).
  bool receive(std::vector<Message>& messages, int timeout_ms);

  bool failed() const { return !failure_.empty(); }
  // What ended the link: "closed by the other end", a read or write error, a bad message.
  const std::string& failure() const { return failure_; }
  // Forgets an end of stream seen before the other end ever connected (the guest's port reads
  // as ended until the host connects).
  void forget_failure() { failure_.clear(); }
  int fd() const { return fd_; }

 private:
  int fd_;
  MessageReader reader_;
  std::string pending_;
  std::string failure_;
};

// Connects to the Unix socket at `path`, retrying while it does not exist or refuses, for up to
// `timeout_s`. Returns the descriptor, or -1 with `error` saying why.
int connect_unix_socket(const std::string& path, double timeout_s, std::string& error);

}  // namespace ep::hil::tunnel
