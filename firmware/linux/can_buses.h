// The FrameBus of the real program: one SocketCAN socket per interface given with --can.
#pragma once

#include <poll.h>

#include <array>
#include <string>
#include <vector>

#include "firmware/core/frame_bus.h"
#include "shared/can/can_socket.h"

namespace ep::firmware {

class CanBuses final : public FrameBus {
 public:
  // Opens every interface (throws FirmwareError naming the one that failed and why). The
  // kernel passes only what the loop reads: SYNC (0x080) and the motors' replies, which come on
  // `reply_can_id` (the drivers' host id); other traffic on a shared bus never reaches the loop.
  CanBuses(const std::vector<std::string>& interfaces, std::uint32_t reply_can_id);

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
