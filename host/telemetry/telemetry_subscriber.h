// Reads the firmware's DDS telemetry (docs/design.md 8.8): the ep_msgs/Telemetry samples on
// rt/ep/telemetry, a count and the joint names of the sensor_msgs/JointState samples on
// rt/ep/joint_states, and the firmware's ep_msgs/FirmwareInfo on rt/ep/firmware_info.
// Used by `ep telemetry` and by the HIL harness to check what the firmware says it did. The
// DDS types stay behind this interface.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "shared/telemetry/telemetry_topics.h"

namespace ep::telemetry {

// The frames the firmware did not believe, counted since its start (firmware/core/firmware_core.h,
// BusCounters).
struct NotBelievedCounts {
  std::uint32_t ignored_frames = 0;       // wrong size, unknown motor, unrelated id
  std::uint32_t implausible_replies = 0;  // values no motor can send
  std::uint32_t duplicate_replies = 0;    // more replies than commands
  std::uint32_t bad_sync_frames = 0;      // non-empty frames on the SYNC id
  std::uint32_t early_syncs = 0;          // SYNCs from a second producer
  std::uint32_t foreign_commands = 0;     // commands to the motors from another node
};

// One ep_msgs/Telemetry sample, as plain data. Arrays in the robot's actuated joint order.
struct TelemetryRecord {
  std::int64_t stamp_ns = 0;  // wall clock of the tick
  std::uint64_t tick = 0;
  std::uint8_t state = 0;
  std::string state_name;
  std::uint8_t safe_cause = 0;
  std::string safe_cause_name;
  std::string mode_name;  // "control", or "calibrate" while a plan plays
  std::uint32_t overruns = 0;
  std::int32_t jitter_ns = 0;
  float neuron_activation = 0;
  std::uint8_t saturated_joints = 0;
  std::uint64_t telemetry_dropped = 0;
  NotBelievedCounts not_believed;
  std::array<float, 6> angle_rad{};
  std::array<float, 6> velocity_rad_s{};
  std::array<float, 6> measured_torque_nm{};
  std::array<float, 6> commanded_torque_nm{};
};

// The firmware's ep_msgs/FirmwareInfo, published once at its start: what `ep-firmware
// --version` prints.
struct FirmwareInfoRecord {
  std::int64_t stamp_ns = 0;  // wall clock at the firmware's start
  std::string package_version;
  std::string source_revision;
  std::vector<std::uint16_t> weights_format_versions;
  std::uint16_t actuators_format_version = 0;
};

struct SubscriberOptions {
  int domain = kDefaultDomain;
  // A Fast DDS XML profiles file; its participant profile named `profile_name` configures the
  // participant (e.g. DDS Security). Without it: the default participant.
  std::optional<std::string> profile_path;
  std::string profile_name = "ep_telemetry";
};

class TelemetrySubscriber {
 public:
  // Throws InputError when the profile cannot be used or DDS refuses the participant.
  explicit TelemetrySubscriber(const SubscriberOptions& options);
  ~TelemetrySubscriber();
  TelemetrySubscriber(const TelemetrySubscriber&) = delete;
  TelemetrySubscriber& operator=(const TelemetrySubscriber&) = delete;

  // The next sample in arrival order, waiting at most `timeout`; nullopt when none came.
  std::optional<TelemetryRecord> next(std::chrono::milliseconds timeout);

  std::uint64_t joint_states_received() const;
  // The joint names of the newest JointState received (the joints it had measured), in order;
  // empty before the first.
  std::vector<std::string> last_joint_state_names() const;
  // The newest firmware info received; nullopt before the first.
  std::optional<FirmwareInfoRecord> firmware_info() const;
  // Writers matched on the telemetry topic so far (a firmware discovered and accepted).
  int matched_writers() const;

 private:
  struct Participant;
  std::unique_ptr<Participant> participant_;
};

}  // namespace ep::telemetry
