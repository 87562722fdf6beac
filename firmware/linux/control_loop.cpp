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

namespace {

// The loop's state between ticks.
struct LoopState {
  std::int64_t deadline_ns = 0;     // timer: the next tick's absolute deadline
  std::uint64_t safe_since_ticks = 0;
  bool stop_passed = false;         // the stop request has been handed to the core
  bool synced_before = false;       // SYNC loss counts only once the plant has been heard
};

// Timer: sleeps to the absolute deadline; whole missed periods are overruns and the loop keeps
// its original phase. Returns how late the tick started [ns].
std::int64_t wait_for_deadline(const LoopOptions& options, LoopState& state,
                               LoopStatistics& statistics) {
  sleep_until(state.deadline_ns);
  const std::int64_t late_ns = monotonic_ns() - state.deadline_ns;
  statistics.jitter.record(late_ns);
  if (late_ns >= options.period_ns) {
    const std::int64_t missed = late_ns / options.period_ns;
    statistics.overruns += std::uint64_t(missed);
    state.deadline_ns += missed * options.period_ns;
  }
  state.deadline_ns += options.period_ns;
  return late_ns;
}

// Lockstep: replies are taken as they come; a SYNC (as the core judges it) starts the tick. Without SYNC for
// sync_timeout_ns the tick is forced (so the watchdog still runs), and once the plant has been
// heard that is a SAFE cause.
void wait_for_sync(FirmwareCore& core, FrameBus& bus, const LoopControl& control,
                   const LoopOptions& options, LoopState& state, LoopStatistics& statistics) {
  const std::int64_t give_up_ns = monotonic_ns() + options.sync_timeout_ns;
  bool synced = false;
  can::Frame frame;
  while (!synced && !control.stop.load(std::memory_order_relaxed)) {
    while (bus.receive(frame)) {
      if (core.on_frame(frame) == FrameVerdict::sync) {
        synced = true;
        break;
      }
    }
    if (synced) break;
    const std::int64_t left_ns = give_up_ns - monotonic_ns();
    if (left_ns <= 0) {
      ++statistics.sync_timeouts;
      if (state.synced_before) core.report_sync_lost();
      break;
    }
    bus.wait_readable(left_ns < 10000000 ? left_ns : 10000000);
  }
  state.synced_before |= synced;
  statistics.jitter.record(0);
}

// Between ticks: the newest replies, then the other threads' requests (stop, new weights).
void take_inputs(FirmwareCore& core, FrameBus& bus, LoopControl& control, LoopState& state) {
  can::Frame frame;
  // A SYNC here is not a tick's start (in timer mode there is none; in lockstep the tick was
  // started already), but the core still checks it.
  while (bus.receive(frame)) core.on_frame(frame);
  if (control.stop.load(std::memory_order_relaxed) && !state.stop_passed) {
    core.request_stop();
    state.stop_passed = true;
  }
  if (const fixed::ControllerWeights* weights =
          control.new_weights.exchange(nullptr, std::memory_order_acq_rel)) {
    control.reload_result.store(int(core.replace_weights(weights)), std::memory_order_release);
  }
}

// The tick's frames onto their buses; a failed send is a bus error (SAFE next tick).
void send_frames(FirmwareCore& core, FrameBus& bus, const TickFrames& frames,
                 LoopStatistics& statistics) {
  bool send_failed = false;
  for (std::size_t index = 0; index < frames.count; ++index) {
    const OutgoingFrame& outgoing = frames.frames[index];
    const can::Frame message = can::make_frame(outgoing.can_id, outgoing.data);
    if (!bus.send(core.config().bus_of_joint[outgoing.joint], message)) send_failed = true;
  }
  if (send_failed) {
    ++statistics.send_failures;
    core.report_bus_error();
  }
}

// Done once the stop was asked for (or the plan played out) and the zero-torque and exit
// frames have gone out.
bool stop_sequence_sent(const FirmwareCore& core, LoopState& state,
                        const LoopStatistics& statistics) {
  if (core.state() != State::safe) return false;
  if (state.safe_since_ticks == 0) state.safe_since_ticks = statistics.ticks;
  // A plan played to its end stops the program as an operator's stop does.
  const bool stopping = state.stop_passed || core.cause() == SafeCause::plan_complete;
  return stopping && statistics.ticks - state.safe_since_ticks > kExitMotorModeTicks;
}

}  // namespace

void run_control_loop(FirmwareCore& core, FrameBus& bus, TelemetryQueue& telemetry,
                      LoopControl& control, const LoopOptions& options,
                      LoopStatistics& statistics) {
  LoopState state;
  state.deadline_ns = monotonic_ns() + options.period_ns;
  while (options.max_ticks == 0 || statistics.ticks < options.max_ticks) {
    std::int64_t late_ns = 0;
    if (options.source == TickSource::timer) {
      late_ns = wait_for_deadline(options, state, statistics);
    } else {
      wait_for_sync(core, bus, control, options, state, statistics);
    }
    take_inputs(core, bus, control, state);
    const TickFrames& frames = core.tick();
    ++statistics.ticks;
    send_frames(core, bus, frames, statistics);
    TelemetrySample sample = telemetry_sample(core);
    sample.time_ns = monotonic_ns();
    sample.overruns = std::uint32_t(statistics.overruns);
    sample.jitter_ns = std::int32_t(late_ns);
    telemetry.push(sample);
    if (stop_sequence_sent(core, state, statistics)) break;
  }
}

}  // namespace ep::firmware
