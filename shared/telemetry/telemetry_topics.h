// The DDS topics the firmware publishes and their ROS 2 names (docs/design.md section 8.8). The IDL
// types beside this file are compiled by fastddsgen -typeros2 at build time into the
// ep_telemetry_types library; this header is plain C++ so both sides agree on the names.
#pragma once

namespace ep::telemetry {

// "rt/" is the ROS 2 prefix for topics: ros2 topic echo /ep/joint_states reads this one.
inline constexpr const char* kJointStatesTopic = "rt/ep/joint_states";
inline constexpr const char* kTelemetryTopic = "rt/ep/telemetry";
// Published once at start (durable): what the firmware is, as `ep-firmware --version` says.
inline constexpr const char* kFirmwareInfoTopic = "rt/ep/firmware_info";

// The DDS domain when none is given (ROS_DOMAIN_ID's default).
inline constexpr int kDefaultDomain = 0;
// The largest domain id a participant can take with the default port mapping (RTPS 9.6.1.1).
inline constexpr int kLargestDomain = 232;

// How many samples a late-joining reader still gets (TRANSIENT_LOCAL, KEEP_LAST), so a
// subscriber started just after the firmware sees the first ticks, and the writer's history
// bound: a slow reader loses old samples, it never slows the firmware's telemetry thread.
inline constexpr int kHistoryDepth = 200;

}  // namespace ep::telemetry
