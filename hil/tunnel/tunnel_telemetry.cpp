#include "hil/tunnel/tunnel_telemetry.h"

#include <nlohmann/json.hpp>

#include "host/common/input_error.h"

namespace ep::hil::tunnel {

std::string telemetry_json(const telemetry::TelemetryRecord& record) {
  const telemetry::NotBelievedCounts& counts = record.not_believed;
  const nlohmann::json document = {
      {"stamp_ns", record.stamp_ns},
      {"tick", record.tick},
      {"state", record.state},
      {"state_name", record.state_name},
      {"safe_cause", record.safe_cause},
      {"safe_cause_name", record.safe_cause_name},
      {"mode_name", record.mode_name},
      {"overruns", record.overruns},
      {"jitter_ns", record.jitter_ns},
      {"neuron_activation", record.neuron_activation},
      {"saturated_joints", record.saturated_joints},
      {"telemetry_dropped", record.telemetry_dropped},
      {"not_believed",
       {counts.ignored_frames, counts.implausible_replies, counts.duplicate_replies,
        counts.bad_sync_frames, counts.early_syncs, counts.foreign_commands}},
      {"angle_rad", record.angle_rad},
      {"velocity_rad_s", record.velocity_rad_s},
      {"measured_torque_nm", record.measured_torque_nm},
      {"commanded_torque_nm", record.commanded_torque_nm}};
  return document.dump();
}

telemetry::TelemetryRecord telemetry_from_json(const std::string& text) {
  try {
    const nlohmann::json document = nlohmann::json::parse(text);
    telemetry::TelemetryRecord record;
    record.stamp_ns = document.at("stamp_ns").get<std::int64_t>();
    record.tick = document.at("tick").get<std::uint64_t>();
    record.state = document.at("state").get<std::uint8_t>();
    record.state_name = document.at("state_name").get<std::string>();
    record.safe_cause = document.at("safe_cause").get<std::uint8_t>();
    record.safe_cause_name = document.at("safe_cause_name").get<std::string>();
    record.mode_name = document.at("mode_name").get<std::string>();
    record.overruns = document.at("overruns").get<std::uint32_t>();
    record.jitter_ns = document.at("jitter_ns").get<std::int32_t>();
    record.neuron_activation = document.at("neuron_activation").get<float>();
    record.saturated_joints = document.at("saturated_joints").get<std::uint8_t>();
    record.telemetry_dropped = document.at("telemetry_dropped").get<std::uint64_t>();
    const auto counts = document.at("not_believed").get<std::array<std::uint32_t, 6>>();
    record.not_believed = {counts[0], counts[1], counts[2], counts[3], counts[4], counts[5]};
    record.angle_rad = document.at("angle_rad").get<std::array<float, 6>>();
    record.velocity_rad_s = document.at("velocity_rad_s").get<std::array<float, 6>>();
    record.measured_torque_nm = document.at("measured_torque_nm").get<std::array<float, 6>>();
    record.commanded_torque_nm = document.at("commanded_torque_nm").get<std::array<float, 6>>();
    return record;
  } catch (const nlohmann::json::exception& error) {
    throw InputError(std::string("a telemetry sample from the VM: ") + error.what());
  }
}

}  // namespace ep::hil::tunnel
