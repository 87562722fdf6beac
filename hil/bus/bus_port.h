// A node's access to the HIL's CAN bus: what the plant and the second node send and receive
// through, whatever carries the bus. SocketCAN (hil/bus/socketcan_bus.h: a vcan, or a real
// interface with a USB adapter) or the tunnel to a VM's vcan (hil/tunnel/tunnel_bus.h); the
// firmware on the other side cannot tell which.
#pragma once

#include <memory>
#include <string>

#include "shared/can/can_frame.h"
#include "shared/can/can_socket.h"

namespace ep::hil {

// One node's port: classic frames, standard ids, non-blocking.
class BusPort {
 public:
  virtual ~BusPort() = default;
  // False when the frame could not be put on the bus.
  virtual bool send(const can::Frame& frame) = 0;
  // The next frame for this node (as its filters select), none, or an error of the bus itself.
  virtual can::ReceiveStatus receive(can::Frame& frame) = 0;
  // Waits up to `timeout_ms` for a frame for this node. False on timeout.
  virtual bool wait_readable(int timeout_ms) = 0;
  // After receive said error: what failed (the interface went down, the tunnel closed).
  virtual std::string failure() const = 0;
};

// The bus the run's nodes share: opens a port per node.
class Bus {
 public:
  virtual ~Bus() = default;
  // A port with `options`' filters (receive_own is not offered: no node of the harness needs
  // its own frames back). Throws InputError naming the bus when it cannot.
  virtual std::unique_ptr<BusPort> open_port(const can::SocketOptions& options) = 0;
  // The interface's name, for recordings and reports.
  virtual const std::string& interface() const = 0;
};

}  // namespace ep::hil
