// The quality of service and the time stamps of the telemetry topics, written once for both
// ends: the firmware's writers (firmware/linux/dds_telemetry.cpp) and the host's readers
// (host/telemetry/telemetry_subscriber.cpp). A writer and a reader that disagree on
// reliability, durability or history do not match, or match and lose what a late joiner
// should get, so the policy must not be written twice. With shared/can/can_socket.h this is the
// one part of shared/ that includes a library: the Fast DDS policy types the generated
// telemetry types already depend on.
#pragma once

#include <cstdint>
#include <fastdds/dds/core/policy/QosPolicies.hpp>

#include "shared/telemetry/telemetry_topics.h"

namespace ep::telemetry {

// Reliable, and kept for late joiners (TRANSIENT_LOCAL) up to `depth` samples, the oldest lost
// first: a slow reader never holds the writer up. Data sharing off: it crashed subscribers
// under overload (docs/dependencies.md section 2). `EntityQos` is a DataWriterQos or a
// DataReaderQos: both carry these policies.
template <typename EntityQos>
void apply_telemetry_qos(EntityQos& qos, std::int32_t depth = kHistoryDepth) {
  namespace dds = eprosima::fastdds::dds;
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.data_sharing().off();
}

// The firmware's one info message: only the newest is kept, for readers however late.
inline constexpr std::int32_t kFirmwareInfoDepth = 1;

inline constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;

// A ROS 2 time stamp (builtin_interfaces/Time: whole seconds and nanoseconds) from a wall time
// in ns since the epoch (not before it). `Stamp` is the generated builtin_interfaces::msg::Time.
template <typename Stamp>
Stamp stamp_from_ns(std::int64_t wall_time_ns) {
  Stamp stamp;
  stamp.sec(std::int32_t(wall_time_ns / kNanosecondsPerSecond));
  stamp.nanosec(std::uint32_t(wall_time_ns % kNanosecondsPerSecond));
  return stamp;
}

// ... and back.
template <typename Stamp>
std::int64_t ns_from_stamp(const Stamp& stamp) {
  return std::int64_t(stamp.sec()) * kNanosecondsPerSecond + std::int64_t(stamp.nanosec());
}

}  // namespace ep::telemetry
