// The fixed-rate loop of the firmware (docs/design.md 8.3), on its own thread: wait for the
// tick (absolute-deadline timer, or a SYNC frame from the bus), take the newest motor replies,
// run the core, send one frame per motor, hand a telemetry sample to the SPSC queue. No
// allocation, lock or logging on this thread once run() has started; the bus is behind an
// interface (firmware/core/frame_bus.h) so tests and benchmarks can run the loop without CAN.
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/core/firmware_core.h"
#include "firmware/core/frame_bus.h"
#include "firmware/core/spsc_queue.h"
#include "firmware/core/telemetry_sample.h"
#include "firmware/linux/jitter_histogram.h"

namespace ep::firmware {

enum class TickSource { timer, sync };

struct LoopOptions {
  TickSource source = TickSource::timer;
  std::int64_t period_ns = 5000000;
  // In sync mode, a tick is forced after this long without SYNC, so the watchdog still runs.
  std::int64_t sync_timeout_ns = 1000000000;
  std::uint64_t max_ticks = 0;                  // 0: until stopped
};

using TelemetryQueue = SpscQueue<TelemetrySample, 256>;

struct LoopStatistics {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;        // timer ticks that started a whole period late or more
  std::uint64_t sync_timeouts = 0;   // sync ticks forced by the timeout
  std::uint64_t send_failures = 0;
  JitterHistogram jitter;            // timer: tick start minus deadline; sync: 0
};

// Requests from other threads, read by the loop between ticks.
struct LoopControl {
  std::atomic<bool> stop{false};
  // New verified weights to switch to; the loop takes them and stores the core's answer.
  std::atomic<const fixed::ControllerWeights*> new_weights{nullptr};
  std::atomic<int> reload_result{-1};  // a WeightsReload value once taken
};

std::int64_t monotonic_ns();

// Runs until a stop was requested and the SAFE sequence has gone out, or max_ticks.
void run_control_loop(FirmwareCore& core, FrameBus& bus, TelemetryQueue& telemetry,
                      LoopControl& control, const LoopOptions& options,
                      LoopStatistics& statistics);

}  // namespace ep::firmware
