// The HIL's bus on a SocketCAN interface of this host: each port its own raw socket, as each
// node of a real bus has its own controller.
#pragma once

#include <cerrno>
#include <cstring>
#include <memory>
#include <string>

#include "hil/bus/bus_port.h"
#include "host/common/input_error.h"
#include "shared/can/can_socket.h"

namespace ep::hil {

class SocketCanPort final : public BusPort {
 public:
  explicit SocketCanPort(can::CanSocket socket) : socket_(std::move(socket)) {}
  bool send(const can::Frame& frame) override { return socket_.send(frame); }
  can::ReceiveStatus receive(can::Frame& frame) override {
    const can::ReceiveStatus status = socket_.receive(frame);
    if (status == can::ReceiveStatus::error) {
      failure_ = "cannot read '" + socket_.interface() + "': " + std::strerror(errno);
    }
    return status;
  }
  bool wait_readable(int timeout_ms) override { return socket_.wait_readable(timeout_ms); }
  std::string failure() const override { return failure_; }

 private:
  can::CanSocket socket_;
  std::string failure_;
};

class SocketCanBus final : public Bus {
 public:
  explicit SocketCanBus(std::string interface) : interface_(std::move(interface)) {}
  std::unique_ptr<BusPort> open_port(const can::SocketOptions& options) override {
    can::CanSocket socket;
    std::string error;
    if (!socket.open(interface_, options, error)) throw InputError(error);
    return std::make_unique<SocketCanPort>(std::move(socket));
  }
  const std::string& interface() const override { return interface_; }

 private:
  std::string interface_;
};

}  // namespace ep::hil
