#include "hil/check/telemetry_check.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace ep::hil {

TelemetryCheck check_telemetry(const std::vector<telemetry::TelemetryRecord>& records,
                               const BusPlant& plant, const std::array<MotorSetup, kMotorCount>& motors,
                               bool lockstep, std::optional<std::uint64_t> ticks_diverge_at) {
  TelemetryCheck check;
  check.samples = records.size();
  if (records.empty()) {
    check.problem = "no telemetry received";
    return check;
  }
  // By tick, in case DDS delivered out of order.
  std::map<std::uint64_t, const telemetry::TelemetryRecord*> by_tick;
  for (const telemetry::TelemetryRecord& record : records) by_tick[record.tick] = &record;
  const telemetry::TelemetryRecord& last = *by_tick.rbegin()->second;
  check.last_state = last.state_name;
  check.not_believed = last.not_believed;
  std::optional<std::uint64_t> first_run;
  for (const auto& [tick, record] : by_tick) {
    if (!first_run && record->state_name == "RUN") first_run = tick;
    if (!check.first_safe_tick && record->state_name == "SAFE") {
      check.first_safe_tick = tick;
      check.first_safe_cause = record->safe_cause_name;
    }
  }
  if (!first_run) {
    check.problem = "the firmware never reported RUN";
    check.passed = plant.first_run_tick() == std::nullopt;  // consistent: it never ran on the bus
    return check;
  }
  if (!plant.first_run_tick()) {
    check.problem = "the firmware reported RUN, but the bus never saw it command every motor";
    return check;
  }
  if (!lockstep) {
    check.passed = true;
    return check;
  }
  check.tick_offset = std::int64_t(*first_run) - std::int64_t(*plant.first_run_tick());
  const std::vector<TickRecord>& ticks = plant.ticks();
  for (const auto& [tick, record] : by_tick) {
    if (record->state_name != "RUN") continue;
    const std::int64_t plant_tick = std::int64_t(tick) - *check.tick_offset;
    if (plant_tick < 1 || plant_tick > std::int64_t(ticks.size())) continue;
    if (ticks_diverge_at && plant_tick >= std::int64_t(*ticks_diverge_at)) continue;
    const TickRecord& seen = ticks[std::size_t(plant_tick - 1)];
    ++check.run_samples_compared;
    bool matching = true;
    for (int joint = 0; joint < kMotorCount; ++joint) {
      const MotorSetup& setup = motors[std::size_t(joint)];
      const std::optional<FrameBytes>& command = seen.command[std::size_t(joint)];
      motor::MotorCommand decoded;
      if (!command || motor::classify_command(*command) != motor::CommandKind::motion ||
          !motor::decode_command(*command, setup.ranges, decoded)) {
        matching = false;
        break;
      }
      const float step = motor::value_step(setup.ranges.torque_nm, 12);
      matching &= std::abs(float(setup.direction) * decoded.torque_nm -
                           record->commanded_torque_nm[std::size_t(joint)]) <= step;
    }
    if (!matching) ++check.mismatches;
  }
  if (check.mismatches > 0) {
    check.problem = std::to_string(check.mismatches) + " RUN samples disagree with the bus";
  } else if (check.run_samples_compared == 0) {
    check.problem = "no RUN sample could be matched to a plant tick";
  } else {
    check.passed = true;
  }
  return check;
}

}  // namespace ep::hil
