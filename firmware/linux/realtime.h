// Real-time setup of the loop thread (docs/design.md 8.3): SCHED_FIFO, locked memory, a CPU of
// its own, each when permitted. What could not be had is said, not hidden: the loop still runs,
// with more jitter.
#pragma once

#include <string>

namespace ep::firmware {

struct RealtimeRequest {
  int priority = 80;  // SCHED_FIFO priority, 1..99; 0: leave the scheduler alone
  int cpu = -1;       // pin to this CPU; -1: no pinning
};

struct RealtimeReport {
  bool fifo = false;
  bool memory_locked = false;
  bool pinned = false;
  std::string text;  // one line per item, with the system's reason for what failed
};

// For the calling thread (mlockall is process-wide).
RealtimeReport enter_realtime(const RealtimeRequest& request);

}  // namespace ep::firmware
