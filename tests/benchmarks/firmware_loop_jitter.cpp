// The firmware's control loop at its configured rate on this machine, against in-process motors
// (no CAN here): how late each tick starts after its absolute deadline, p50 / p99 / max, and the
// overruns. Real-time scheduling is requested as ep-firmware does and the outcome printed.
// Measures and reports; asserts nothing. Usage: firmware_loop_jitter [SECONDS] [RATE_HZ]
#include <cstdio>
#include <cstdlib>

#include "firmware/linux/control_loop.h"
#include "firmware/linux/realtime.h"
#include "tests/support/constant_torque_weights.h"
#include "tests/support/loopback_motors.h"

int main(int argc, char** argv) {
  using namespace ep::firmware;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  const double rate_hz = argc > 2 ? std::atof(argv[2]) : 200.0;
  static ep::fixed::ControllerWeights weights = ep::test::constant_torque_weights(1.0f);
  weights.control_period_us = std::uint32_t(1e6 / rate_hz);
  ep::motor::ActuatorsConfig config;
  config.max_bus_load = 1.0;
  static FirmwareCore core;
  if (core.start(&weights, config) != State::arming) {
    std::printf("cannot start: %s\n", safe_cause_name(core.cause()));
    return 1;
  }
  static ep::test::LoopbackMotors motors(config.ranges);
  static TelemetryQueue telemetry;
  static LoopControl control;
  static LoopStatistics statistics;
  const RealtimeReport realtime = enter_realtime({});
  std::printf("%s", realtime.text.c_str());
  LoopOptions options;
  options.period_ns = std::int64_t(weights.control_period_us) * 1000;
  options.max_ticks = std::uint64_t(seconds * rate_hz);
  run_control_loop(core, motors, telemetry, control, options, statistics);
  const JitterHistogram& jitter = statistics.jitter;
  std::printf("loop at %.0f Hz for %llu ticks (%.1f s), state %s: tick lateness p50 %lld us, "
              "p99 %lld us, max %lld us; overruns %llu\n",
              rate_hz, (unsigned long long)statistics.ticks, seconds, state_name(core.state()),
              (long long)(jitter.quantile_ns(0.5) / 1000), (long long)(jitter.quantile_ns(0.99) / 1000),
              (long long)(jitter.max_ns() / 1000), (unsigned long long)statistics.overruns);
  return 0;
}
