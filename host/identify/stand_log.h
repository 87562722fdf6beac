// A recording of the bus while the robot played a calibration plan on its stand (candump -L:
// the builder's `candump -L can0 > stand.log`, or the HIL's recording), read back into the
// ticks the firmware ran: per tick, the joint state the drivers had last reported before the
// tick's commands (what the firmware computed them from) and the torques it commanded.
//
// Ticks are found from the commands alone, so a recording with SYNC frames (lockstep) and one
// without (the firmware on its timer) read the same: a tick is one burst of commands, one per
// motor, and a reply is the state of the tick whose commands come after it. The plan's ticks
// are the bursts of motion commands after arming and before the SAFE sequence's zero-torque
// burst and exit frames.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "host/config/run_config.h"
#include "shared/calibration/calibration_plan.h"
#include "shared/motor/actuators_config.h"

namespace ep::identify {

// Where each joint's motor is on the bus and how it is mounted (the weights' CAN ids and
// directions, the actuators file's zero offsets, ranges and reply id).
struct BusMap {
  std::array<std::uint8_t, robot::kActuatedJointCount> can_id{1, 2, 3, 4, 5, 6};
  std::array<int, robot::kActuatedJointCount> direction{1, 1, 1, 1, 1, 1};
  motor::ActuatorsConfig actuators{};
};

struct StandTick {
  JointArray angle_rad{};       // joint frame, the newest reply before the tick's commands
  JointArray velocity_rad_s{};
  JointArray reported_torque_nm{};
  JointArray command_nm{};      // joint frame, as decoded from the tick's command frames
};

struct StandLog {
  std::vector<StandTick> ticks;       // the plan's ticks, in order
  std::size_t frames = 0;             // in the recording
  std::size_t arming_bursts = 0;      // enter-motor-mode bursts before the plan
  bool released = false;              // ended with zero torque, then exit motor mode
};

// Throws InputError naming the file for a recording that is not candump format, holds no replies
// from the map's motors, never armed them, is truncated (no exit frames at its end), or whose
// firmware left the plan early (SAFE, or another plan: fewer or more ticks than `plan`'s).
StandLog read_stand_log(const std::filesystem::path& path, const BusMap& map,
                        const calibration::CalibrationPlan& plan);

// The plan's command for each tick recomputed from the tick's logged state, against the logged
// one: the first tick (and joint) whose command differs by more than two steps of the drivers'
// torque encoding, or -1 when every tick matches (the log was recorded with this plan).
struct PlanReplay {
  long first_mismatch_tick = -1;
  int joint = -1;
  double logged_nm = 0;
  double replayed_nm = 0;
};
PlanReplay replay_plan(const StandLog& log, const calibration::CalibrationPlan& plan,
                       const ActuatorConfig& envelope, const motor::ActuatorRanges& ranges);

}  // namespace ep::identify
