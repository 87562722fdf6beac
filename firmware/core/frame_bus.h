// The buses the firmware's loop talks to, as the core declares them: the seam between the
// portable controller and the platform (ros2_control's hardware interface, in miniature).
// Implementations: firmware/linux/can_buses.h (SocketCAN), and test and benchmark doubles.
// Every call runs on the real-time loop thread: none may allocate or block beyond its timeout.
#pragma once

#include <cstdint>

#include "shared/can/can_frame.h"

namespace ep::firmware {

class FrameBus {
 public:
  virtual ~FrameBus() = default;
  // Queues `frame` on bus `bus`; false when it could not (a bus error).
  virtual bool send(int bus, const can::Frame& frame) = 0;
  // The next received frame of any bus, without waiting; false when there is none.
  virtual bool receive(can::Frame& frame) = 0;
  // Waits until a frame may be readable or `timeout_ns` passed.
  virtual void wait_readable(std::int64_t timeout_ns) = 0;
};

}  // namespace ep::firmware
