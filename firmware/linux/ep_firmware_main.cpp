// ep-firmware: the robot's controller program (docs/design.md 8). Loads and verifies the
// weights file, opens the CAN buses, and runs the fixed-rate loop on the main thread; a signal
// thread turns SIGTERM/SIGINT into a stop (zero torque, exit motor mode, exit) and SIGHUP into a
// reload of the weights file between ticks; a telemetry thread takes the loop's samples from the
// lock-free queue, publishes them over DDS and prints a status line now and then.
#include <signal.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "firmware/core/firmware_core.h"
#include "firmware/linux/actuators_file.h"
#include "firmware/linux/can_buses.h"
#include "firmware/linux/control_loop.h"
#ifdef EP_HAVE_DDS
#include "firmware/linux/dds_telemetry.h"
#endif
#include "firmware/linux/firmware_error.h"
#include "firmware/linux/firmware_options.h"
#include "firmware/linux/firmware_version.h"
#include "firmware/linux/plan_file.h"
#include "firmware/linux/realtime.h"
#include "firmware/linux/weights_loader.h"
#include "shared/calibration/plan_fit.h"
#include "shared/fixed/actuators_fit.h"
#include "shared/util/exit_status.h"

namespace {

using namespace ep::firmware;

// Static storage: the loop's data never comes from the heap. Two weights buffers so a reload
// can be verified into one while the loop runs the other.
ep::fixed::ControllerWeights g_weights[2];
ep::calibration::CalibrationPlan g_plan;
FirmwareCore g_core;
TelemetryQueue g_telemetry;
LoopControl g_control;
LoopStatistics g_statistics;

void log_line(const std::string& text) { std::fprintf(stderr, "ep-firmware: %s\n", text.c_str()); }

// Signals go to the signal thread only: blocked in every thread, before any thread starts (DDS
// starts its own threads, which would otherwise take a SIGTERM and end the process at once).
sigset_t block_stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

// What the program runs with once its inputs are checked (no device opened yet).
struct Inputs {
  FirmwareOptions options;
  ep::motor::ActuatorsConfig actuators;
  std::optional<PublicKey> key;
};

// Parse: the command line, the actuators file, the key and the weights, checked against each
// other. Throws FirmwareError.
Inputs read_inputs(int argc, char** argv) {
  Inputs inputs;
  inputs.options = parse_firmware_options(argc, argv);
  if (inputs.options.help) {
    std::fputs(usage_text().c_str(), stdout);
    std::exit(0);
  }
  if (inputs.options.version) {
    std::fputs(version_text(firmware_version()).c_str(), stdout);
    std::exit(0);
  }
  if (inputs.options.actuators) inputs.actuators = read_actuators_file(*inputs.options.actuators);
  if (inputs.options.key) inputs.key = read_public_key_file(*inputs.options.key);
  load_weights_file(inputs.options.weights, inputs.key, g_weights[0]);
  if (inputs.options.plan) {
    read_plan_file(*inputs.options.plan, g_plan);
    // Refused before the bus is touched, naming the plan's field.
    if (const ep::calibration::PlanFit fit = ep::calibration::check_plan_fit(g_plan, g_weights[0]);
        !fit.fits()) {
      std::array<char, 200> problem{};
      ep::calibration::describe_plan_fit(fit, problem);
      throw FirmwareError("calibration plan '" + *inputs.options.plan + "' " + problem.data());
    }
  }
  for (const int bus : inputs.actuators.bus_of_joint) {
    if (std::size_t(bus) >= inputs.options.interfaces.size()) {
      throw FirmwareError("the actuators file puts a motor on bus " + std::to_string(bus) +
                          " but --can names " + std::to_string(inputs.options.interfaces.size()));
    }
  }
  return inputs;
}

// Why the core refused to start, in words.
std::string refusal(const ep::motor::ActuatorsConfig& actuators) {
  // A design runs only within the envelope it was trained for (the core checks the same).
  if (const ep::fixed::ActuatorsFit fit = ep::fixed::check_actuators_fit(g_weights[0], actuators);
      g_core.cause() == SafeCause::config_rejected && !fit.fits()) {
    std::array<char, 200> problem{};
    ep::fixed::describe_actuators_fit(fit, problem);
    return "refusing to start: the actuators file's " + std::string(problem.data());
  }
  std::string text = std::string("refusing to start: ") + safe_cause_name(g_core.cause());
  if (g_core.cause() == SafeCause::config_rejected) {
    return text + " (bus load " + std::to_string(int(100 * g_core.bus_load())) +
           "% of the busiest bus, limit " + std::to_string(int(100 * actuators.max_bus_load)) +
           "%)";
  }
  return text + " (the weights need 12 inputs: joint angles and velocities)";
}

// The signal thread: SIGTERM/SIGINT ask the loop to stop; SIGHUP reads the weights file into
// the spare buffer and hands it to the loop, which takes it between ticks if it is compatible.
void handle_signals(const sigset_t& signals, const Inputs& inputs, const std::atomic<bool>& done) {
  int active = 0;
  while (!done.load()) {
    const timespec timeout{0, 100000000};
    const int signal = sigtimedwait(&signals, nullptr, &timeout);
    if (signal == SIGTERM || signal == SIGINT) {
      log_line(std::string("stop requested (") + strsignal(signal) + ")");
      g_control.stop.store(true);
    } else if (signal == SIGHUP) {
      const int spare = 1 - active;
      try {
        load_weights_file(inputs.options.weights, inputs.key, g_weights[spare]);
      } catch (const FirmwareError& error) {
        log_line(std::string("reload refused, keeping the running weights: ") + error.what());
        continue;
      }
      g_control.reload_result.store(-1);
      g_control.new_weights.store(&g_weights[spare]);
      while (g_control.reload_result.load() < 0 && !done.load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      const auto result = WeightsReload(g_control.reload_result.load());
      if (result == WeightsReload::accepted) active = spare;
      log_line(result == WeightsReload::accepted
                   ? "reloaded " + inputs.options.weights
                   : std::string("reload refused, keeping the running weights: ") +
                         weights_reload_name(result));
    }
  }
}

void print_status(const TelemetrySample& sample) {
  std::fprintf(stderr,
               "ep-firmware: tick %llu %s%s%s%s, overruns %u, jitter %.1f us, neuron %.3f, "
               "torque hip_l %.2f N m\n",
               (unsigned long long)sample.tick, state_name(sample.state),
               sample.mode == Mode::calibrate ? " (calibrate)" : "",
               sample.state == State::safe ? " cause " : "",
               sample.state == State::safe ? safe_cause_name(sample.cause) : "", sample.overruns,
               sample.jitter_ns / 1000.0, double(sample.neuron_activation),
               double(sample.commanded_torque_nm[0]));
}

// Where the telemetry thread sends the loop's samples: DDS when built and asked for, and a
// status line on stderr at each state change and every status_every_s.
class TelemetryOutput {
 public:
  explicit TelemetryOutput(const FirmwareOptions& options) : status_every_s_(options.status_every_s) {
#ifdef EP_HAVE_DDS
    if (options.dds) dds_.emplace(DdsOptions{options.dds_domain, options.dds_profile});
    // ROS stamps are wall-clock times; the loop stamps ticks on the monotonic clock.
    timespec monotonic{}, wall{};
    clock_gettime(CLOCK_MONOTONIC, &monotonic);
    clock_gettime(CLOCK_REALTIME, &wall);
    wall_minus_monotonic_ns_ = (std::int64_t(wall.tv_sec) - monotonic.tv_sec) * 1000000000 +
                               (wall.tv_nsec - monotonic.tv_nsec);
#endif
  }

  void take(const TelemetrySample& sample) {
#ifdef EP_HAVE_DDS
    if (dds_) dds_->publish(sample, sample.time_ns + wall_minus_monotonic_ns_, g_telemetry.dropped());
#endif
    if (sample.state != last_state_ || sample.time_ns >= next_report_ns_) {
      print_status(sample);
      last_state_ = sample.state;
      next_report_ns_ = sample.time_ns + std::int64_t(status_every_s_ * 1e9);
    }
  }

  // Reliable readers get the last samples (the stop) before the participant goes away.
  void finish() {
#ifdef EP_HAVE_DDS
    if (dds_) dds_->wait_for_acknowledgments(std::chrono::milliseconds(500));
#endif
  }

 private:
  double status_every_s_;
  State last_state_ = State::boot;
  std::int64_t next_report_ns_ = 0;
#ifdef EP_HAVE_DDS
  std::optional<DdsTelemetry> dds_;
  std::int64_t wall_minus_monotonic_ns_ = 0;
#endif
};

// The telemetry thread: drains the loop's queue into `output` until the loop is done.
void forward_telemetry(TelemetryOutput& output, const std::atomic<bool>& done) {
  TelemetrySample sample;
  for (;;) {
    // Read before draining: the samples of the last ticks (the stop's SAFE) still go out.
    const bool finishing = done.load();
    bool any = false;
    while (g_telemetry.pop(sample)) {
      any = true;
      output.take(sample);
    }
    if (finishing) break;
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  output.finish();
}

// Activate: real-time scheduling when permitted (said either way), then the loop's options.
LoopOptions activate(const FirmwareOptions& options) {
  const RealtimeReport realtime = enter_realtime(options.realtime);
  for (std::size_t start = 0; start < realtime.text.size();) {
    const std::size_t end = realtime.text.find('\n', start);
    log_line(realtime.text.substr(start, end - start));
    start = end + 1;
  }
  LoopOptions loop;
  loop.source = options.tick;
  loop.period_ns = std::int64_t(g_weights[0].control_period_us) * 1000;
  loop.max_ticks = options.max_ticks;
  log_line("running " + options.weights + " at " +
           std::to_string(1e6 / g_weights[0].control_period_us).substr(0, 5) + " Hz on " +
           std::to_string(options.interfaces.size()) + " bus(es), tick " +
           (options.tick == TickSource::timer ? "timer" : "sync") + ", bus load " +
           std::to_string(int(100 * g_core.bus_load() + 0.5)) + "%, telemetry " +
           (options.dds ? "on DDS domain " + std::to_string(options.dds_domain) : std::string("off")));
  if (options.plan) {
    log_line("calibrating: RUN plays " + *options.plan + " (" +
             std::to_string(g_plan.total_ticks()) + " ticks, " +
             std::to_string(int(g_plan.duration_s() + 0.5)) + " s), then stops");
  }
  return loop;
}

void print_final_report() {
  const JitterHistogram& jitter = g_statistics.jitter;
  std::fprintf(stderr,
               "ep-firmware: stopped in %s (cause %s) after %llu ticks; overruns %llu, sync "
               "timeouts %llu, send failures %llu, telemetry dropped %llu; tick lateness p50 "
               "%lld us, p99 %lld us, max %lld us\n",
               state_name(g_core.state()), safe_cause_name(g_core.cause()),
               (unsigned long long)g_statistics.ticks, (unsigned long long)g_statistics.overruns,
               (unsigned long long)g_statistics.sync_timeouts,
               (unsigned long long)g_statistics.send_failures,
               (unsigned long long)g_telemetry.dropped(),
               (long long)(jitter.quantile_ns(0.5) / 1000), (long long)(jitter.quantile_ns(0.99) / 1000),
               (long long)(jitter.max_ns() / 1000));
  const BusCounters& bus = g_core.bus_counters();
  std::fprintf(stderr,
               "ep-firmware: frames not believed: %u ignored, %u implausible replies, %u "
               "duplicate replies, %u bad SYNC frames, %u early SYNCs, %u foreign commands\n",
               bus.ignored_frames, bus.implausible_replies, bus.duplicate_replies,
               bus.bad_sync_frames, bus.early_syncs, bus.foreign_commands);
}

}  // namespace

// Lifecycle (ros2_control's, docs/design.md 8.2): parse the inputs (no I/O beyond reading
// them), configure (the buses, DDS), activate (real time), run the loop on this thread with
// the signal and telemetry threads beside it, then report.
int main(int argc, char** argv) {
  const sigset_t signals = block_stop_signals();
  Inputs inputs;
  try {
    inputs = read_inputs(argc, argv);
  } catch (const FirmwareError& error) {
    log_line(std::string("error: ") + error.what());
    return ep::util::kExitBadInput;
  } catch (const std::exception& error) {
    // Before any device is open: say so and exit as every program does on a bug, rather than
    // end in std::terminate.
    log_line(std::string("internal error: ") + error.what());
    return ep::util::kExitInternalError;
  }
  if (g_core.start(&g_weights[0], inputs.actuators, inputs.options.plan ? &g_plan : nullptr) ==
      State::safe) {
    log_line("error: " + refusal(inputs.actuators));
    return ep::util::kExitBadInput;
  }
  std::optional<CanBuses> buses;
  std::optional<TelemetryOutput> telemetry_output;
  try {
    buses.emplace(inputs.options.interfaces, listened_ids(g_weights[0], inputs.actuators));
    telemetry_output.emplace(inputs.options);
  } catch (const FirmwareError& error) {
    log_line(std::string("error: ") + error.what());
    return ep::util::kExitBadInput;
  }

  std::atomic<bool> done{false};
  std::thread signal_thread([&] { handle_signals(signals, inputs, done); });
  std::thread telemetry_thread([&] { forward_telemetry(*telemetry_output, done); });
  const LoopOptions loop = activate(inputs.options);
  run_control_loop(g_core, *buses, g_telemetry, g_control, loop, g_statistics);
  done.store(true);
  signal_thread.join();
  telemetry_thread.join();
  print_final_report();
  const bool requested = is_orderly_stop(g_core.cause()) || g_core.cause() == SafeCause::none;
  return requested ? ep::util::kExitDone : ep::util::kExitStopped;
}
