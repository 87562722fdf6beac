// The HIL's telemetry check: what the firmware says over DDS it did (state, commanded
// torques, fault cause) must match what the plant saw on the bus. Lockstep runs are compared
// tick by tick: the firmware's tick counter and the plant's SYNC count differ by a constant,
// found from the first tick in which the firmware commanded every motor.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hil/plant/bus_plant.h"
#include "host/telemetry/telemetry_subscriber.h"

namespace ep::hil {

struct TelemetryCheck {
  std::uint64_t samples = 0;
  std::uint64_t run_samples_compared = 0;  // RUN samples matched to a plant tick
  std::uint64_t mismatches = 0;            // commanded torque beyond one protocol step
  std::optional<std::int64_t> tick_offset;  // firmware tick - plant tick
  std::optional<std::uint64_t> first_safe_tick;  // firmware ticks
  std::string first_safe_cause;             // of the first SAFE sample, "" when none
  std::string last_state;
  telemetry::NotBelievedCounts not_believed;  // as of the firmware's last sample
  bool passed = false;
  std::string problem;                      // why not, when not
};

// `records`: the telemetry samples in arrival order; `plant`: what the bus saw. From
// `ticks_diverge_at` (a plant tick) on, the firmware's ticks no longer correspond to the plant's
// (a second SYNC producer gave it extra ones): samples from then are not compared.
TelemetryCheck check_telemetry(const std::vector<telemetry::TelemetryRecord>& records,
                               const BusPlant& plant, const std::array<MotorSetup, kMotorCount>& motors,
                               bool lockstep, std::optional<std::uint64_t> ticks_diverge_at);

}  // namespace ep::hil
