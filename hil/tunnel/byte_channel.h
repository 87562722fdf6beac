// The byte stream under the tunnel's messages (hil/tunnel/tunnel_link.h), whatever carries it:
// a descriptor (a Unix socket to qemu's chardev, the guest's virtio-serial port, a socket pair
// in tests: hil/tunnel/fd_channel.h) or two rings in memory the host and the guest share
// (qemu's ivshmem device: hil/tunnel/shared_memory_channel.h), which a TCG guest reaches
// without an exit per write.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace ep::hil::tunnel {

class ByteChannel {
 public:
  virtual ~ByteChannel() = default;
  // Reads what is there, up to `size` bytes, without waiting: the count, 0 when nothing is
  // there now, -1 once the stream ended or failed (error() says which).
  virtual long read_some(char* buffer, std::size_t size) = 0;
  // Writes all of `bytes`, waiting while the stream is full. False once it ended or failed.
  virtual bool write_all(std::string_view bytes) = 0;
  // Waits up to `timeout_ms` until there is something to read (or the end).
  virtual void wait_readable(int timeout_ms) = 0;
  // A descriptor that polls readable with the stream, or -1 when it has none (then poll
  // read_some).
  virtual int poll_fd() const = 0;
  virtual const std::string& error() const = 0;
};

}  // namespace ep::hil::tunnel
