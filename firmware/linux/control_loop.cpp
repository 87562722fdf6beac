#include "firmware/linux/control_loop.h"

#include <ctime>

namespace ep::firmware {
namespace {

timespec to_timespec(std::int64_t ns) {
  return {time_t(ns / 1000000000), long(ns % 1000000000)};
}

void sleep_until(std::int64_t deadline_ns) {
  const timespec deadline = to_timespec(deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) != 0) {
    // EINTR (a signal): sleep on to the same absolute deadline.
  }
}

}  // namespace

std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return std::int64_t(now.tv_sec) * 1000000000 + now.tv_nsec;
}

void run_control_loop(FirmwareCore& core, FrameBus& bus, TelemetryQueue& telemetry,
                      LoopControl& control, const LoopOptions& options,
                      LoopStatistics& statistics) {
  std::int64_t deadline_ns = monotonic_ns() + options.period_ns;
  std::uint64_t safe_since_ticks = 0;
  bool stop_passed = false;
  bool synced_before = false;  // SYNC loss counts only once the plant has been heard
  can::Frame frame;
  while (options.max_ticks == 0 || statistics.ticks < options.max_ticks) {
    std::int64_t late_ns = 0;
    if (options.source == TickSource::timer) {
      sleep_until(deadline_ns);
      late_ns = monotonic_ns() - deadline_ns;
      statistics.jitter.record(late_ns);
      if (late_ns >= options.period_ns) {
        // Missed whole periods: count them and keep to the original phase.
        const std::int64_t missed = late_ns / options.period_ns;
        statistics.overruns += std::uint64_t(missed);
        deadline_ns += missed * options.period_ns;
      }
      deadline_ns += options.period_ns;
    } else {
      // Lockstep: replies are taken as they come; the SYNC frame starts the tick.
      const std::int64_t give_up_ns = monotonic_ns() + options.sync_timeout_ns;
      bool synced = false;
      while (!synced && !control.stop.load(std::memory_order_relaxed)) {
        while (bus.receive(frame)) {
          if (frame.id == motor::kSyncCanId) {
            synced = true;
            break;
          }
          core.on_frame(frame.bytes());
        }
        if (synced) break;
        const std::int64_t left_ns = give_up_ns - monotonic_ns();
        if (left_ns <= 0) {
          ++statistics.sync_timeouts;
          if (synced_before) core.report_sync_lost();
          break;
        }
        bus.wait_readable(left_ns < 10000000 ? left_ns : 10000000);
      }
      synced_before |= synced;
      statistics.jitter.record(0);
    }
    while (bus.receive(frame)) {
      if (frame.id != motor::kSyncCanId) core.on_frame(frame.bytes());
    }
    if (control.stop.load(std::memory_order_relaxed) && !stop_passed) {
      core.request_stop();
      stop_passed = true;
    }
    if (const fixed::ControllerWeights* weights =
            control.new_weights.exchange(nullptr, std::memory_order_acq_rel)) {
      control.reload_result.store(int(core.replace_weights(weights)), std::memory_order_release);
    }
    const TickFrames& frames = core.tick();
    ++statistics.ticks;
    bool send_failed = false;
    for (std::size_t index = 0; index < frames.count; ++index) {
      const OutgoingFrame& outgoing = frames.frames[index];
      can::Frame message;
      message.id = outgoing.can_id;
      message.size = std::uint8_t(outgoing.data.size());
      for (std::size_t byte = 0; byte < outgoing.data.size(); ++byte) {
        message.data[byte] = outgoing.data[byte];
      }
      if (!bus.send(core.config().bus_of_joint[outgoing.joint], message)) send_failed = true;
    }
    if (send_failed) {
      ++statistics.send_failures;
      core.report_bus_error();
    }
    TelemetrySample sample = telemetry_sample(core);
    sample.time_ns = monotonic_ns();
    sample.overruns = std::uint32_t(statistics.overruns);
    sample.jitter_ns = std::int32_t(late_ns);
    telemetry.push(sample);
    if (core.state() == State::safe) {
      if (safe_since_ticks == 0) safe_since_ticks = statistics.ticks;
      // Done once the stop was asked for and the zero-torque and exit frames have gone out.
      if (stop_passed &&
          statistics.ticks - safe_since_ticks > kExitMotorModeTicks) {
        break;
      }
    }
  }
}

}  // namespace ep::firmware
