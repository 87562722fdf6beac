// The FrameBus of the real program: one SocketCAN socket per interface given with --can.
#pragma once

#include <poll.h>

#include <array>
#include <span>
#include <string>
#include <vector>

#include "firmware/core/frame_bus.h"
#include "shared/can/can_socket.h"

namespace ep::firmware {

class CanBuses final : public FrameBus {
 public:
  // Opens every interface (throws FirmwareError naming the one that failed and why). The
  // kernel passes only `filters`, the ids the core reads (FirmwareCore::listened_ids: SYNC, the
  // replies, the motors' command ids), so other traffic on a shared bus never reaches the loop;
  // the firmware's own frames come back marked as echoes, so the core can tell them from another
  // master's.
  CanBuses(const std::vector<std::string>& interfaces, std::span<const can::IdFilter> filters);

  bool send(int bus, const can::Frame& frame) override;
  bool receive(can::Frame& frame) override;
  void wait_readable(std::int64_t timeout_ns) override;
  std::size_t size() const { return sockets_.size(); }

 private:
  std::vector<can::CanSocket> sockets_;
  std::vector<pollfd> poll_set_;
  std::size_t next_ = 0;  // round-robin start, so one busy bus cannot starve another
};

}  // namespace ep::firmware
