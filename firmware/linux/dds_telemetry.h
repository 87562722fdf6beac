// The firmware's telemetry over Fast DDS 2.9 (docs/design.md 8.8): each sample the loop queued
// becomes a sensor_msgs/JointState on rt/ep/joint_states and an ep_msgs/Telemetry on
// rt/ep/telemetry. Runs on the telemetry thread, never on the loop thread (DDS allocates and
// locks). The DDS types stay behind this interface so the program builds without Fast DDS.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "firmware/core/telemetry_sample.h"

namespace ep::firmware {

struct DdsOptions {
  int domain = 0;
  // A Fast DDS XML profiles file; its participant profile named "ep_firmware" configures the
  // participant (transports, DDS Security plugins and their certificates).
  std::optional<std::string> profile_path;
};

class DdsTelemetry {
 public:
  // Throws FirmwareError when the profile cannot be loaded or DDS refuses the participant.
  explicit DdsTelemetry(const DdsOptions& options);
  ~DdsTelemetry();
  DdsTelemetry(const DdsTelemetry&) = delete;
  DdsTelemetry& operator=(const DdsTelemetry&) = delete;

  // `dropped`: samples the loop could not queue so far. `wall_time_ns`: the tick's time on the
  // wall clock (ROS stamps are wall-clock times).
  void publish(const TelemetrySample& sample, std::int64_t wall_time_ns, std::uint64_t dropped);

  // Waits until every matched reliable reader has acknowledged what was written, at most
  // `timeout`; false when some had not.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);

  // Readers currently matched on the telemetry topic (for the status line).
  int matched_readers() const;

 private:
  struct Participant;
  std::unique_ptr<Participant> participant_;
};

}  // namespace ep::firmware
