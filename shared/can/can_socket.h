// A SocketCAN raw socket (Linux): the one way the firmware and the HIL plant reach a CAN bus.
// Classic frames, standard 11-bit ids, non-blocking; a large receive buffer because bursts are
// otherwise dropped silently (docs/dependencies.md section 3); every received frame carries the
// kernel's timestamp and whether this socket sent it. Errors come back as text that says what to
// do, never as exceptions, so both sides can decide how to fail.
#pragma once

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <span>
#include <string>

#include "shared/can/can_frame.h"

namespace ep::can {

enum class ReceiveStatus { frame, none, error };

struct SocketOptions {
  // The frames to receive (at most 16); empty: every frame, unless receive_nothing.
  std::span<const IdFilter> filters;
  bool receive_nothing = false;  // a node that only sends
  // The socket's own frames come back (CAN_RAW_RECV_OWN_MSGS), marked Frame::echo: a node that
  // listens on the ids it sends on can tell its frames from another node's.
  bool receive_own = false;
  int receive_buffer_bytes = 1 << 20;
};

class CanSocket {
 public:
  CanSocket() = default;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;
  CanSocket(CanSocket&& other) noexcept : fd_(other.fd_), interface_(std::move(other.interface_)) {
    other.fd_ = -1;
  }
  CanSocket& operator=(CanSocket&& other) noexcept {
    if (this != &other) {
      close();
      fd_ = other.fd_;
      interface_ = std::move(other.interface_);
      other.fd_ = -1;
    }
    return *this;
  }
  ~CanSocket() { close(); }

  // Opens and binds a raw socket on `interface`. On failure returns false with `error` saying
  // what is missing and how to get it.
  bool open(const std::string& interface, const SocketOptions& options, std::string& error) {
    close();
    interface_ = interface;
    fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd_ < 0) {
      error = errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT
                  ? "this kernel has no SocketCAN (socket(PF_CAN): " + std::string(std::strerror(errno)) +
                        "); use a kernel with the can, can-raw and vcan modules (modprobe vcan), "
                        "or the VM runner (hil/)"
                  : "cannot open a CAN socket: " + std::string(std::strerror(errno));
      return false;
    }
    const unsigned index = ::if_nametoindex(interface.c_str());
    if (index == 0) {
      error = "no CAN interface '" + interface + "' (for a virtual bus: ip link add " + interface +
              " type vcan && ip link set up " + interface + ")";
      close();
      return false;
    }
    if (!set_filters(options, error) || !set_option(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS,
                                                    int(options.receive_own), "receive own", error) ||
        !set_option(SOL_SOCKET, SO_TIMESTAMPNS, 1, "timestamps", error)) {
      close();
      return false;
    }
    // SO_RCVBUFFORCE needs CAP_NET_ADMIN; without it SO_RCVBUF gets what the limits allow.
    const int buffer_bytes = options.receive_buffer_bytes;
    if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &buffer_bytes, sizeof buffer_bytes) != 0) {
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer_bytes, sizeof buffer_bytes);
    }
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = int(index);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
      error = "cannot bind to CAN interface '" + interface + "': " + std::strerror(errno);
      close();
      return false;
    }
    return true;
  }

  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  // False when the frame could not be queued (errno says why: ENOBUFS for a full queue, ENETDOWN
  // for a bus that is down).
  bool send(const Frame& frame) {
    can_frame raw{};
    raw.can_id = frame.id & CAN_SFF_MASK;
    raw.can_dlc = frame.size;
    std::memcpy(raw.data, frame.data.data(), frame.size);
    return ::write(fd_, &raw, sizeof raw) == ssize_t(sizeof raw);
  }

  ReceiveStatus receive(Frame& frame) {
    can_frame raw{};
    iovec data{&raw, sizeof raw};
    alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec))> control{};
    msghdr message{};
    message.msg_iov = &data;
    message.msg_iovlen = 1;
    message.msg_control = control.data();
    message.msg_controllen = control.size();
    const ssize_t count = ::recvmsg(fd_, &message, 0);
    if (count < 0) return errno == EAGAIN || errno == EWOULDBLOCK ? ReceiveStatus::none
                                                                   : ReceiveStatus::error;
    if (count != ssize_t(sizeof raw) || (raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG))) {
      return ReceiveStatus::none;  // not a classic data frame: not ours
    }
    frame.id = raw.can_id & CAN_SFF_MASK;
    frame.size = raw.can_dlc > 8 ? 8 : raw.can_dlc;
    std::memcpy(frame.data.data(), raw.data, frame.size);
    // The kernel marks the loopback of a frame this very socket sent.
    frame.echo = (message.msg_flags & MSG_CONFIRM) != 0;
    frame.timestamp_ns = 0;
    for (cmsghdr* header = CMSG_FIRSTHDR(&message); header != nullptr;
         header = CMSG_NXTHDR(&message, header)) {
      if (header->cmsg_level == SOL_SOCKET && header->cmsg_type == SCM_TIMESTAMPNS) {
        timespec stamp{};
        std::memcpy(&stamp, CMSG_DATA(header), sizeof stamp);
        frame.timestamp_ns = std::int64_t(stamp.tv_sec) * 1000000000 + stamp.tv_nsec;
      }
    }
    return ReceiveStatus::frame;
  }

  // Waits up to `timeout_ms` for a frame to arrive (-1: forever). False on timeout or signal.
  bool wait_readable(int timeout_ms) const {
    pollfd descriptor{fd_, POLLIN, 0};
    return ::poll(&descriptor, 1, timeout_ms) > 0 && (descriptor.revents & POLLIN);
  }

  int fd() const { return fd_; }
  const std::string& interface() const { return interface_; }

 private:
  bool set_option(int level, int name, int value, const char* what, std::string& error) {
    if (::setsockopt(fd_, level, name, &value, sizeof value) == 0) return true;
    error = "cannot set CAN socket option (" + std::string(what) + ") on '" + interface_ +
            "': " + std::strerror(errno);
    return false;
  }

  bool set_filters(const SocketOptions& options, std::string& error) {
    if (options.filters.empty() && !options.receive_nothing) return true;
    std::array<can_filter, 16> kernel_filters{};
    if (options.filters.size() > kernel_filters.size()) {
      error = "more than 16 CAN filters for '" + interface_ + "'";
      return false;
    }
    const std::size_t count = options.receive_nothing ? 0 : options.filters.size();
    for (std::size_t index = 0; index < count; ++index) {
      kernel_filters[index] = {options.filters[index].id,
                               options.filters[index].mask | CAN_EFF_FLAG | CAN_RTR_FLAG};
    }
    // Zero filters: the kernel passes nothing.
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, count ? kernel_filters.data() : nullptr,
                     socklen_t(count * sizeof(can_filter))) != 0) {
      error = "cannot set CAN filters on '" + interface_ + "': " + std::strerror(errno);
      return false;
    }
    return true;
  }

  int fd_ = -1;
  std::string interface_;
};

}  // namespace ep::can
