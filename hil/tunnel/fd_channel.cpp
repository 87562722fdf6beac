#include "hil/tunnel/fd_channel.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <thread>
#include <unistd.h>

namespace ep::hil::tunnel {

FdChannel::FdChannel(int fd) : fd_(fd) {
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
}

FdChannel::~FdChannel() {
  if (fd_ >= 0) ::close(fd_);
}

long FdChannel::read_some(char* buffer, std::size_t size) {
  if (!error_.empty()) return -1;
  const ssize_t count = ::read(fd_, buffer, size);
  if (count > 0) return long(count);
  if (count == 0) {
    error_ = "closed by the other end";
    return -1;
  }
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
  error_ = std::string("read failed: ") + std::strerror(errno);
  return -1;
}

bool FdChannel::write_all(std::string_view bytes) {
  if (!error_.empty()) return false;
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t count = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (count > 0) {
      written += std::size_t(count);
    } else if (count < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      pollfd descriptor{fd_, POLLOUT, 0};
      ::poll(&descriptor, 1, 1000);
      if (descriptor.revents & (POLLERR | POLLHUP | POLLNVAL)) {
        error_ = "closed by the other end";
        return false;
      }
    } else {
      error_ = std::string("write failed: ") + std::strerror(errno);
      return false;
    }
  }
  return true;
}

void FdChannel::wait_readable(int timeout_ms) {
  pollfd descriptor{fd_, POLLIN, 0};
  ::poll(&descriptor, 1, timeout_ms);
}

int connect_unix_socket(const std::string& path, double timeout_s, std::string& error) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.size() >= sizeof address.sun_path) {
    error = "the socket path '" + path + "' is too long";
    return -1;
  }
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) {
      error = std::string("cannot make a socket: ") + std::strerror(errno);
      return -1;
    }
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0) return fd;
    const int reason = errno;
    ::close(fd);
    if (std::chrono::steady_clock::now() >= give_up) {
      error = "cannot connect to '" + path + "' within " + std::to_string(int(timeout_s)) +
              " s: " + std::strerror(reason);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace ep::hil::tunnel
