// How closely the fixed-point controller follows the float design it was made from:
// open loop (torques on the same observations) and closed loop (distance walked in the plant).
#pragma once

#include <cstdint>
#include <vector>

#include "host/config/run_config.h"
#include "host/design/design.h"
#include "host/export/calibration.h"
#include "host/sim/robot_model.h"
#include "shared/fixed/controller_weights.h"

namespace ep {

struct TorqueParity {
  std::size_t observations = 0;
  JointArray largest_error_nm{};  // max |tau_fixed - tau_float| per joint, both deliverable
  // The same over each actuator's range, 2 x its peak torque.
  JointArray largest_error_of_range{};
  double worst_error_of_range = 0;  // max over joints
};

// `design`: the float design as trained; `weights`: its fixed-point export. Both torques are
// compared as the motors would deliver them: within the actuators' torque-speed envelope at
// the observation's velocities.
TorqueParity torque_parity(const Design& design, MuscleRealization muscles,
                           const fixed::ControllerWeights& weights, const ActuatorConfig& actuator,
                           const ObservationSet& observations);

struct ClosedLoopParity {
  std::vector<std::uint64_t> seeds;
  std::vector<double> float_distance_m;  // the trained float design
  std::vector<double> fixed_distance_m;  // the fixed-point controller on the scaled body
  std::vector<bool> fixed_fell;
  double worst_ratio = 0;  // min over seeds of fixed / float distance
};

// Runs the float `design` and, on `plant_design`'s body (the scaled one, whose springs the
// robot has), the fixed-point `weights`, one episode per seed each. `config.episode.muscles`
// must be the mode the weights were exported for.
ClosedLoopParity closed_loop_parity(const RobotModel& robot, const RunConfig& config,
                                    const Design& design, const Design& plant_design,
                                    const fixed::ControllerWeights& weights,
                                    const std::vector<std::uint64_t>& seeds);

}  // namespace ep
