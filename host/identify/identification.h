// Identifying a built robot from its stand recording (ep identify): the stand model's
// parameters fitted so that rollouts of the logged commands from the logged states reproduce
// the logged joint angles.
//
// Method (the practice of MuJoCo's system identification toolbox and of least squares on
// rollouts): the recording's fit segments cut into short windows, each rolled out from the
// state logged at its start (so errors do not accumulate); residuals are the joint-angle
// errors over every window. The parameters, each normalized by its prior (z = (p - mean) /
// sigma, the prior a uniform range with sigma = width / sqrt 12), are fitted by bounded
// Levenberg-Marquardt on the residuals plus the prior's z (a maximum a posteriori fit), with
// finite-difference Jacobians: both legs are fitted at once, a left and a right parameter
// perturbed in the same rollout (on a clamped torso the legs do not act on each other). The
// latency, a whole number of periods, is chosen by the lowest cost over its prior's range
// after a few iterations each. Uncertainty: the posterior covariance (J^T J / s^2 + I)^-1,
// with s the residuals' RMS and the count of residuals discounted by their correlation.
//
// Per leg: each joint's viscous damping, dry friction and armature, each motor's torque per
// command, each link's mass (thigh, shank, foot), each spring's rate and natural length, and
// the second pulley of each two-joint muscle (a spring's force on its joints is fixed by its
// rate, its length and its pulleys together: a one-joint muscle's radius, or a two-joint
// muscle's first, trades against its rate and is taken as specified; the second sets how its
// torque divides between its joints). What the stand cannot see (ground friction, the torso's mass and payload,
// the wheels) keeps its prior.
//
// Scale: multiplying a joint's motor torque, damping, friction, armature and springs, and the
// masses it moves, by one factor gives the same motion, so an absolute reference is needed.
// Each leg's weighed mass (--leg-mass-kg) fixes it where the links' gravity and inertia weigh
// much against the rest (the hips), but hardly at an ankle, which moves a 0.15 kg foot against
// a rotor ten times its inertia. A second recording of the same plan with a known mass hung at
// each foot (--loaded) gives every joint a known load. Without either, the prior ranges stand
// in, and what they leave open stays open.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "host/config/run_config.h"
#include "host/config/variations_file.h"
#include "host/design/design.h"
#include "host/identify/stand_log.h"
#include "host/sim/built_robot.h"
#include "host/sim/robot_model.h"
#include "shared/calibration/calibration_plan.h"

namespace ep::identify {

struct IdentifyOptions {
  double window_s = 0.25;       // each rollout of the fit, restarted from the logged state
  double check_window_s = 1.0;  // each rollout on the check segments
  int latency_iterations = 3;   // iterations at each candidate latency
  int max_iterations = 40;
  // Each leg's weighed mass, thigh + shank + foot [kg], and the scale's uncertainty.
  std::optional<std::array<double, robot::kLegCount>> leg_mass_kg;
  double leg_mass_uncertainty_kg = 0.005;
  // Width of an identified quantity's range in robot.toml: this many standard deviations each
  // side of the estimate.
  double range_sigmas = 3.0;
  int threads = 0;              // 0: every core
  // Called as the fit goes: what it is doing, and the cost.
  std::function<void(const std::string& stage, int iteration, double cost)> progress;
};

// One fitted quantity.
struct QuantityEstimate {
  std::string name;          // e.g. "joints.hip_l.damping_scale"
  std::string unit;
  ValueSpan prior{};
  double estimate = 0;
  double uncertainty = 0;    // one standard deviation, in the quantity's unit
  bool identified = false;
  std::string why;           // when not identified: what the data leave open
};

// Joint-angle prediction on the recording's check segments, which the fit did not use.
struct CheckPrediction {
  std::vector<double> time_s;             // from the check segment's start
  std::vector<JointArray> logged_rad;
  std::vector<JointArray> nominal_rad;     // the model as designed
  std::vector<JointArray> identified_rad;  // the identified robot
  double nominal_rms_rad = 0;
  double identified_rms_rad = 0;
  JointArray nominal_rms_per_joint_rad{};
  JointArray identified_rms_per_joint_rad{};
};

struct Identification {
  std::vector<QuantityEstimate> quantities;
  // What the springs come to at each joint: -d tau_j / d theta_j of the passive torque about
  // the plan's centre posture [N m/rad] (no prior: derived from the quantities above).
  std::vector<QuantityEstimate> lumped_stiffness;
  int latency_periods = 0;
  std::vector<double> latency_costs;  // the cost at each candidate latency, from the prior's min
  BuiltRobot robot;                   // the point estimate (the rest at the prior's middle)
  RobotVariations variations;         // the identified robot: narrow ranges where identified
  double fit_rms_rad = 0;             // joint-angle residual over the fit windows
  bool converged = false;
  int iterations = 0;
  CheckPrediction check;
  std::string scale_reference;        // how the absolute scale was fixed
};

// Throws InputError when the log and the plan disagree (see replay_plan), or when the prior
// fixes everything. A fit that does not converge, or an estimate at its prior's edge, is said
// so in its quantities (identified false, with why) and in `converged`.
// Each joint's lumped spring stiffness -d tau_j / d theta_j [N m/rad] of `built`'s springs at
// `posture_rad`.
JointArray lumped_joint_stiffness(const body::BodyDesign<double>& design_body,
                                  const BuiltRobot& built, const JointArray& posture_rad);

// One recording of the plan, and the mass hung at each foot while it was made [kg].
struct StandRecording {
  StandLog log;
  double foot_load_kg = 0;
};

// `recordings`: the first without a load (its check segments judge the fit), others of the
// same plan with a known mass hung at each foot.
Identification identify_robot(const std::vector<StandRecording>& recordings,
                              const calibration::CalibrationPlan& plan, const Design& design,
                              const RobotModel& stand, const RunConfig& config,
                              const RobotVariations& prior, const IdentifyOptions& options);

}  // namespace ep::identify
