// A SocketCAN raw socket (Linux): the one way the firmware and the HIL plant reach a CAN bus.
// Classic frames, standard 11-bit ids, non-blocking; a large receive buffer because bursts are
// otherwise dropped silently (NOTES.md). Errors come back as text that says what to do, never
// as exceptions, so both sides can decide how to fail.
#pragma once

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>

#include "shared/can/can_frame.h"

namespace ep::can {

enum class ReceiveStatus { frame, none, error };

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

  // Opens and binds a raw socket on `interface`. Empty `filters`: every frame. On failure
  // returns false with `error` saying what is missing and how to get it.
  bool open(const std::string& interface, std::span<const IdFilter> filters,
            int receive_buffer_bytes, std::string& error) {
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
    if (!filters.empty()) {
      std::array<can_filter, 16> kernel_filters{};
      const std::size_t count = filters.size() < kernel_filters.size() ? filters.size()
                                                                         : kernel_filters.size();
      for (std::size_t index_filter = 0; index_filter < count; ++index_filter) {
        kernel_filters[index_filter] = {filters[index_filter].id,
                                        filters[index_filter].mask | CAN_EFF_FLAG | CAN_RTR_FLAG};
      }
      if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, kernel_filters.data(),
                       socklen_t(count * sizeof(can_filter))) != 0) {
        error = "cannot set CAN filters on '" + interface + "': " + std::strerror(errno);
        close();
        return false;
      }
    }
    // SO_RCVBUFFORCE needs CAP_NET_ADMIN; without it SO_RCVBUF gets what the limits allow.
    if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &receive_buffer_bytes,
                     sizeof receive_buffer_bytes) != 0) {
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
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
    const ssize_t count = ::read(fd_, &raw, sizeof raw);
    if (count < 0) return errno == EAGAIN || errno == EWOULDBLOCK ? ReceiveStatus::none
                                                                   : ReceiveStatus::error;
    if (count != ssize_t(sizeof raw) || (raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG))) {
      return ReceiveStatus::none;  // not a classic data frame: not ours
    }
    frame.id = raw.can_id & CAN_SFF_MASK;
    frame.size = raw.can_dlc > 8 ? 8 : raw.can_dlc;
    std::memcpy(frame.data.data(), raw.data, frame.size);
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
  int fd_ = -1;
  std::string interface_;
};

}  // namespace ep::can
