#include "hil/tunnel/tunnel_link.h"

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

TunnelLink::TunnelLink(int fd) : fd_(fd) {
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
}

TunnelLink::~TunnelLink() {
  if (fd_ >= 0) ::close(fd_);
}

bool TunnelLink::send(const Message& message) {
  queue(message);
  return flush();
}

bool TunnelLink::flush() {
  if (failed()) return false;
  const std::string bytes = std::move(pending_);
  pending_.clear();
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t count = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (count > 0) {
      written += std::size_t(count);
    } else if (count < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      pollfd descriptor{fd_, POLLOUT, 0};
      ::poll(&descriptor, 1, 1000);
      if (descriptor.revents & (POLLERR | POLLHUP | POLLNVAL)) {
        failure_ = "closed by the other end";
        return false;
      }
    } else {
      failure_ = std::string("write failed: ") + std::strerror(errno);
      return false;
    }
  }
  return true;
}

bool TunnelLink::receive(std::vector<Message>& messages, int timeout_ms) {
  if (failed()) return false;
  if (timeout_ms > 0) {
    pollfd descriptor{fd_, POLLIN, 0};
    ::poll(&descriptor, 1, timeout_ms);
  }
  char buffer[65536];
  for (;;) {
    const ssize_t count = ::read(fd_, buffer, sizeof buffer);
    if (count > 0) {
      reader_.append(std::string_view(buffer, std::size_t(count)));
      continue;
    }
    if (count == 0) {
      failure_ = "closed by the other end";
    } else if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      failure_ = std::string("read failed: ") + std::strerror(errno);
    }
    break;
  }
  Message message;
  std::string error;
  for (;;) {
    const MessageReader::Result result = reader_.next(message, error);
    if (result == MessageReader::Result::message) {
      messages.push_back(std::move(message));
    } else {
      if (result == MessageReader::Result::bad) failure_ = "a bad message: " + error;
      break;
    }
  }
  return !failed();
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
