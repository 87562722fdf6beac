// The actuators file (`ep-firmware --actuators FILE.json`): the motors' protocol ranges, how they
// are mounted, which bus each is on, and the safety thresholds (firmware/core/firmware_config.h).
//
//   {
//     "format": "ep-actuators", "version": 1,
//     "ranges": {"position_rad": [-12.5, 12.5], "velocity_rad_s": [-50, 50],
//                "kp": [0, 500], "kd": [0, 5], "torque_nm": [-12, 12]},
//     "reply_bytes": 6,                      6, or 8 for replies with temperature and error
//     "reply_can_id": 0,                     the id the drivers answer on (their host id)
//     "bitrate_bps": 1000000,
//     "bus_of_joint": [0, 0, 0, 0, 0, 0],    index into --can, actuated order
//     "zero_offset_rad": [0, 0, 0, 0, 0, 0], motor position at the joint's zero
//     "no_load_speed_rad_s": [38, 38, 38, 38, 38, 38],
//     "arming_timeout_ticks": 200, "feedback_timeout_ticks": 5,
//     "joint_range_margin_rad": 0.1, "max_bus_load": 0.8,
//     "encoder_stuck_replies": 3, "encoder_stuck_velocity_rad_s": 0.5
//   }
//
// Every key is optional (the defaults above); unknown keys and bad values are refused.
#pragma once

#include <array>
#include <filesystem>

#include "firmware/core/firmware_config.h"

namespace ep::firmware {

// Throws FirmwareError naming the file and the key.
FirmwareConfig read_actuators_file(const std::filesystem::path& path);

}  // namespace ep::firmware
