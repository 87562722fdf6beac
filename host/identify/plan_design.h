// The calibration plan for a design (`ep calibration-plan`): an excitation for the robot on a
// stand, checked by simulation on the model and on robots drawn across a variations file so
// that every joint keeps a margin to its range and every torque stays within the envelope.
//
// The plan (shared/calibration/calibration_plan.h), both legs at once (on a clamped torso the
// legs do not act on each other):
//   settle     the gains ramp up about the centre posture
//   hips, knees, ankles   one joint of each leg at a time: a chirp from low to high frequency
//   together   every joint at once: multisines on frequencies no two joints share
//   check      every joint at once on other frequencies and phases: held out of the fit, to
//              judge the identified model on data it did not see
// The excitation's amplitudes are shrunk until the simulated robots keep the margin.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/config/run_config.h"
#include "host/config/variations_file.h"
#include "host/design/design.h"
#include "host/sim/robot_model.h"
#include "shared/calibration/calibration_plan.h"

namespace ep::identify {

struct PlanDesignOptions {
  double margin_rad = 0.1;        // least distance to a joint's range end on every robot
  int check_robots = 8;           // drawn from the variations besides the nominal robot
  std::uint64_t first_robot_seed = 7'000'000;  // their seeds: first, first + 1, ...
  double chirp_s = 16.0;          // each one-joint segment
  double together_s = 24.0;
  double check_s = 16.0;
  double start_frequency_hz = 0.1;
  double end_frequency_hz = 3.0;
};

// How the plan fared on one robot.
struct PlanRobotCheck {
  std::string robot;                 // "nominal" or "seed N"
  double least_margin_rad = 0;       // to the nearest range end, over the whole plan
  int closest_joint = 0;             // actuated index of the joint that came closest
  double largest_motor_torque_nm = 0;
  double largest_torque_fraction = 0;  // of the envelope's peak, at the joint's velocity
};

struct PlanCheck {
  std::vector<PlanRobotCheck> robots;
  double least_margin_rad = 0;
  double largest_torque_fraction = 0;
  bool passed = false;               // every robot kept the margin and the envelope
};

struct DesignedPlan {
  calibration::CalibrationPlan plan;
  double amplitude_scale = 1;        // of the largest excitation the joint ranges allow
  PlanCheck check;
};

// The plan for `design` on the stand. `stand` is the design's model loaded on the stand at
// `config`'s step; `config` the design's settings (physical muscles). Throws InputError when
// no amplitude keeps the margin (naming the joint and robot).
DesignedPlan design_calibration_plan(const Design& design, const RobotModel& stand,
                                     const RunConfig& config, const RobotVariations& variations,
                                     const PlanDesignOptions& options);

// Plays `plan` on the nominal robot and on `options.check_robots` robots drawn from
// `variations`, and measures margins and torques.
PlanCheck check_plan(const calibration::CalibrationPlan& plan, const Design& design,
                     const RobotModel& stand, const RunConfig& config,
                     const RobotVariations& variations, const PlanDesignOptions& options);

}  // namespace ep::identify
