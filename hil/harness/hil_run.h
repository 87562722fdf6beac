// One HIL run (docs/design.md 9): for each of the scenario's seeds, the plant on the CAN
// interface, the firmware started against it (or already running elsewhere), the episode
// walked, the firmware stopped, and the run judged: distance against the host's, SAFE cause and
// latency against the faults, command limits, the bit-exact and telemetry checks.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/check/bit_exact_check.h"
#include "hil/check/release_check.h"
#include "hil/check/telemetry_check.h"
#include "hil/scenario/scenario.h"
#include "shared/telemetry/telemetry_topics.h"

namespace ep::hil {

// The interface the robot is played on when none is given.
inline constexpr std::string_view kDefaultInterface = "vcan0";
// Lockstep: how long a plant tick waits for the firmware's frames when nothing else is said.
inline constexpr int kDefaultFrameWaitMs = 500;
// Real time: the firmware's feedback watchdog, stuck-encoder and rejected-feedback thresholds
// on the bench, in ticks (200 ms at 200 Hz): the plant is no real-time system (see
// bench_actuators in hil_run.cpp).
inline constexpr int kRealTimeBenchThresholdTicks = 40;

struct HilSetup {
  std::filesystem::path design_path;
  std::filesystem::path weights_path;
  std::string interface = std::string(kDefaultInterface);
  bool lockstep = true;
  // The firmware program; empty: it runs elsewhere (started by the user on the same bus).
  std::filesystem::path firmware_path;
  // Telemetry; -1: do not subscribe (and start the firmware --no-dds).
  int dds_domain = telemetry::kDefaultDomain;
  std::filesystem::path out_dir;  // per-seed recordings, logs and the actuators file
  // The tunnel to a VM whose agent runs the firmware on its vcan (qemu's chardev socket); none:
  // the interface is this host's.
  std::optional<std::filesystem::path> tunnel_socket;
  // The drivers fitted to the robot (an actuators file); none: the AK80-6-class defaults.
  std::optional<std::filesystem::path> actuators_path;
  Scenario scenario;
  int frame_wait_ms = kDefaultFrameWaitMs;
};

struct SeedOutcome {
  std::uint64_t seed = 0;
  double distance_m = 0;
  double host_distance_m = 0;
  bool fell = false;
  int control_steps = 0;           // physics control steps the plant ran
  std::uint64_t ticks = 0;         // plant ticks, arming included
  PlantCounters counters;
  std::string final_state;         // before the harness stopped the firmware
  std::string safe_cause;          // "" when it never went SAFE on its own
  std::optional<std::uint64_t> detectable_tick;  // plant ticks
  std::optional<std::int64_t> safe_latency_ticks;  // SAFE tick - detectable tick
  int firmware_exit_status = -1;
  std::optional<BitExactResult> bit_exact;         // lockstep only
  std::optional<TelemetryCheck> telemetry;         // with DDS
  std::optional<ReleaseCheck> release;             // when the harness stopped the firmware
  double wall_s = 0;
  double simulated_s = 0;
  std::filesystem::path candump_path;
  std::filesystem::path firmware_log_path;
  // The scenario's second node: its recording and the frames it sent (none without one).
  std::filesystem::path second_node_path;
  std::uint64_t second_node_frames = 0;
  std::vector<std::string> failures;               // why this seed did not pass
};

struct HilOutcome {
  std::vector<SeedOutcome> seeds;
  // The robot the plant was when the scenario builds one (host/sim/built_robot.h's report).
  nlohmann::json robot;
  double distance_m = 0;         // means over seeds
  double host_distance_m = 0;
  double max_command_nm = 0;
  double torque_limit_nm = 0;    // the weights' largest actuator limit
  std::vector<std::string> failures;
  bool passed = false;
};

// Throws InputError for bad inputs (design, weights, scenario, interface, firmware path).
HilOutcome run_hil(const HilSetup& setup);

}  // namespace ep::hil
