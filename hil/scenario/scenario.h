// A HIL scenario file: how long the robot walks and from which initial postures, the faults to
// inject and when, and what must hold for the run to pass (docs/design.md 9.3).
//
//   {
//     "format": "ep-hil-scenario", "version": 1,
//     "name": "silent knee",
//     "description": "the left knee's driver stops answering mid-walk",
//     "control_steps": 5000,          episode length once the motors are armed
//     "seeds": [1000, 1001],          initial-posture seeds, one firmware run each
//     "reply_bytes": 8,               6, or 8 (replies with temperature and error code); overrides
//                                     the actuators file's for this scenario (default: its own)
//     "driver_timeout_ticks": 20,     a driver zeroes its torque after this long without commands
//                                     (default: motor::kDriverTimeout)
//     "after_safe_ticks": 10,         ticks the plant keeps running once the firmware is SAFE
//     "variations": "../../models/variations/default.toml",
//     "robot_seed": 7,                the plant is the robot of this episode seed (as ep eval
//                                     --variations FILE --seed 7 draws it) from the file
//                                     (relative to the scenario file), as built
//                                     (host/sim/built_robot.h); the host's run beside it too
//     "calibration_plan": "stand_plan.json",  the robot on its stand (torso clamped, feet in the
//                                     air) and the firmware started with --calibrate this plan
//                                     (relative to the scenario file): its commands are checked
//                                     against the plan replayed from the recorded replies, and it
//                                     must end in SAFE plan_complete; control_steps must cover
//                                     the plan
//     "foot_load_kg": 0.5,            on the stand, a known mass hung at each foot
//     "faults": [
//       {"type": "frame_loss", "start_step": 0, "rate": 0.01},
//       {"type": "delay", "start_step": 0, "ticks": 1},
//       {"type": "silent_motor", "start_step": 1000, "joint": "knee_l"},
//       {"type": "motor_error", "start_step": 1000, "joint": "hip_r", "code": 3},
//       {"type": "stuck_encoder", "start_step": 1000, "joint": "ankle_l"},
//       {"type": "bus_silence", "start_step": 1000},
//     A second node on the bus (hil/rogue/rogue_node.h), every tick from start_step:
//       {"type": "bad_sync", "start_step": 1000},           a 1-byte frame on the SYNC id
//       {"type": "second_sync", "start_step": 1000},        an empty SYNC right after the plant's
//       {"type": "spoofed_feedback", "start_step": 1000, "joint": "knee_l"},
//                                       a copy of the joint's reply with velocity code 0xFFF
//       {"type": "duplicate_feedback", "start_step": 1000, "joint": "knee_l"},
//                                       an exact copy of the joint's reply
//       {"type": "foreign_master", "start_step": 1000},     +peak torque commands to all motors
//       {"type": "flood", "start_step": 0, "frames": 500},  frames on unrelated ids per tick
//       {"type": "bus_noise", "start_step": 0}              a short frame on the reply id, a reply
//                                       naming no motor, a frame on an unrelated id
//     ],
//     "expect": {
//       "safe_cause": "feedback_timeout",   or null: the firmware must stay in RUN
//       "safe_within_ticks": 2,             of the tick when detection became possible
//       "min_distance_ratio": 0.9,          mean HIL distance / mean host distance
//       "min_distance_m": 0                 mean HIL distance
//     }
//   }
//
// Every key but "format" and "version" is optional (the defaults above, no faults, and
// "expect": {"safe_cause": null, "min_distance_ratio": 0.9}). Unknown keys are refused.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "shared/motor/actuator_description.h"

namespace ep::hil {

enum class FaultType {
  frame_loss,
  delay,
  silent_motor,
  motor_error,
  stuck_encoder,
  bus_silence,
  // Sent by a second node on the bus, not by the plant's drivers:
  bad_sync,
  second_sync,
  spoofed_feedback,
  duplicate_feedback,
  foreign_master,
  flood,
  bus_noise,
};

const char* fault_type_name(FaultType type);
// Whether another node than the robot's drivers sends this fault's frames.
bool is_rogue_fault(FaultType type);

struct Fault {
  FaultType type = FaultType::frame_loss;
  int start_step = 0;       // control step of the episode from which it is active
  int joint = -1;           // actuated index (silent_motor, motor_error, stuck_encoder,
                            // spoofed_feedback, duplicate_feedback)
  double rate = 0.0;        // frame_loss: probability that a frame (either way) is lost
  int delay_ticks = 0;      // delay: replies reach the firmware this many ticks late
  std::uint8_t error_code = 1;  // motor_error
  int frames = 500;             // flood: frames per tick
};

struct Expectation {
  std::optional<std::string> safe_cause;  // the SAFE cause required; none: must stay in RUN
  int safe_within_ticks = 2;
  std::optional<double> min_distance_ratio;
  std::optional<double> min_distance_m;
};

struct Scenario {
  std::string name = "nominal";
  std::string description;
  int control_steps = 5000;
  std::vector<std::uint64_t> seeds{1000};
  std::optional<int> reply_bytes;  // none: the actuators file's
  std::uint32_t driver_timeout_ticks = std::uint32_t(motor::kDriverTimeout.default_value);
  std::uint32_t after_safe_ticks = 10;
  // The robot as built, when the scenario names one: drawn from this file with robot_seed.
  std::optional<std::filesystem::path> variations;
  std::uint64_t robot_seed = 0;
  // The stand: the plan the firmware plays, and the mass hung at each foot [kg].
  std::optional<std::filesystem::path> calibration_plan;
  double foot_load_kg = 0.0;
  std::vector<Fault> faults;
  Expectation expect;
};

// The built-in scenario without a file: a nominal walk that must reach 90% of the host.
Scenario nominal_scenario();

// Throws InputError naming the file and the key.
Scenario read_scenario_file(const std::filesystem::path& path);

}  // namespace ep::hil
