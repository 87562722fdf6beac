// The tunnel's stream on a descriptor: a Unix socket to qemu's chardev, the guest's
// virtio-serial port, a socket in tests. Non-blocking; closed with this object.
#pragma once

#include <string>

#include "hil/tunnel/byte_channel.h"

namespace ep::hil::tunnel {

class FdChannel final : public ByteChannel {
 public:
  explicit FdChannel(int fd);  // takes `fd` and makes it non-blocking
  ~FdChannel() override;
  FdChannel(const FdChannel&) = delete;
  FdChannel& operator=(const FdChannel&) = delete;

  long read_some(char* buffer, std::size_t size) override;
  bool write_all(std::string_view bytes) override;
  void wait_readable(int timeout_ms) override;
  int poll_fd() const override { return fd_; }
  const std::string& error() const override { return error_; }

 private:
  int fd_;
  std::string error_;
};

// Connects to the Unix socket at `path`, retrying while it does not exist or refuses, for up to
// `timeout_s`. Returns the descriptor, or -1 with `error` saying why.
int connect_unix_socket(const std::string& path, double timeout_s, std::string& error);

}  // namespace ep::hil::tunnel
