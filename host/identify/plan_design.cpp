#include "host/identify/plan_design.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "host/common/input_error.h"
#include "host/identify/plan_command_source.h"
#include "host/sim/built_robot.h"
#include "host/sim/episode_runner.h"
#include "shared/body/two_legs.h"
#include "shared/calibration/plan_fit.h"
#include "shared/motor/torque_speed_envelope.h"

namespace ep::identify {
namespace {

using calibration::CalibrationPlan;
using calibration::JointSignal;
using calibration::Segment;
using calibration::SegmentUse;
using calibration::SignalKind;

constexpr int kJoints = robot::kActuatedJointCount;
constexpr int kSinesPerJoint = 4;
constexpr double kSettleS = 2.0;
constexpr double kRampS = 1.0;
// The PD law's damping time [s]: kd = kp * this. Short against the legs' own damping, so the
// law mostly stiffens the joint about the reference.
constexpr double kDampingTimeS = 0.02;
// The amplitudes tried, as fractions of the largest the joint ranges allow.
constexpr std::array<double, 6> kAmplitudeScales = {1.0, 0.85, 0.7, 0.55, 0.4, 0.25};

void set_name(Segment& segment, const char* name) {
  std::snprintf(segment.name.data(), segment.name.size(), "%s", name);
}

std::uint32_t ticks_of(double seconds, std::uint32_t period_us) {
  return std::uint32_t(std::llround(seconds * 1e6 / double(period_us)));
}

// Each joint's passive stiffness about `centre`: -d tau_j / d theta_j of the design's springs
// [N m/rad], by central differences.
std::array<double, kJoints> passive_stiffness(const Design& design, const JointArray& centre) {
  std::array<double, kJoints> stiffness{};
  if (!design.body) return stiffness;
  const body::LegBody<double> leg = body::make_leg_body(*design.body);
  constexpr double step_rad = 1e-4;
  for (int joint = 0; joint < kJoints; ++joint) {
    const int leg_index = joint / robot::kJointsPerLeg;
    const int in_leg = joint % robot::kJointsPerLeg;
    body::JointVector<double> angles = body::leg_joints(centre, leg_index);
    angles[std::size_t(in_leg)] += step_rad;
    const double above = body::passive_joint_torque_nm(leg, angles)[std::size_t(in_leg)];
    angles[std::size_t(in_leg)] -= 2 * step_rad;
    const double below = body::passive_joint_torque_nm(leg, angles)[std::size_t(in_leg)];
    stiffness[std::size_t(joint)] = std::max(0.0, -(above - below) / (2 * step_rad));
  }
  return stiffness;
}

// A multisine of `count` sines on the frequencies `first`, `first + stride`, ... of the
// log-spaced `grid`, amplitudes summing to `amplitude_rad`, Schroeder phases (low crest factor).
JointSignal multisine(const std::vector<double>& grid, std::size_t first, std::size_t stride,
                      double amplitude_rad, double phase_offset_rad) {
  JointSignal signal;
  signal.kind = SignalKind::multisine;
  signal.sine_count = kSinesPerJoint;
  for (int index = 0; index < kSinesPerJoint; ++index) {
    calibration::Sine& sine = signal.sines[std::size_t(index)];
    sine.frequency_hz = float(grid[first + std::size_t(index) * stride]);
    // Lower frequencies move the joints farther for the same torque: weight them less.
    sine.amplitude_rad = float(amplitude_rad / kSinesPerJoint);
    const double schroeder = std::numbers::pi * double(index * (index + 1)) / kSinesPerJoint;
    sine.phase_rad = float(std::remainder(schroeder + phase_offset_rad, 2 * std::numbers::pi));
  }
  return signal;
}

CalibrationPlan make_plan(const Design& design, const RobotModel& stand, const RunConfig& config,
                          const PlanDesignOptions& options, double amplitude_scale) {
  CalibrationPlan plan;
  plan.control_period_us = std::uint32_t(std::llround(config.episode.control_period_s * 1e6));
  plan.ramp_s = float(kRampS);
  std::array<double, kJoints> half_range{};
  JointArray centre{};
  for (int joint = 0; joint < kJoints; ++joint) {
    const JointBinding& binding = stand.joints()[std::size_t(joint)];
    centre[std::size_t(joint)] = 0.5 * (binding.range_min_rad + binding.range_max_rad);
    half_range[std::size_t(joint)] = 0.5 * (binding.range_max_rad - binding.range_min_rad);
    plan.centre_rad[std::size_t(joint)] = float(centre[std::size_t(joint)]);
  }
  const std::array<double, kJoints> springs = passive_stiffness(design, centre);
  std::array<double, kJoints> amplitude{};
  for (int joint = 0; joint < kJoints; ++joint) {
    const std::size_t j = std::size_t(joint);
    // A calibration stays at the rated torque: it runs for minutes.
    plan.torque_limit_nm[j] = float(std::min(config.actuator.rated_torque_nm[j],
                                             config.actuator.peak_torque_nm[j]));
    const double reach_rad = std::max(0.0, half_range[j] - options.margin_rad);
    amplitude[j] = amplitude_scale * reach_rad;
    // Stiff enough to move the joint through its reach at half the torque limit, over the
    // springs it works against.
    const double kp = 0.5 * double(plan.torque_limit_nm[j]) / std::max(reach_rad, 0.05) + springs[j];
    plan.stiffness_nm_per_rad[j] = float(kp);
    plan.damping_nm_s_per_rad[j] = float(kp * kDampingTimeS);
  }

  const std::uint32_t period_us = plan.control_period_us;
  auto add_segment = [&](const char* name, SegmentUse use, double seconds) -> Segment& {
    Segment& segment = plan.segments[plan.segment_count++];
    set_name(segment, name);
    segment.use = use;
    segment.ticks = ticks_of(seconds, period_us);
    return segment;
  };
  add_segment("settle", SegmentUse::fit, kSettleS);
  const char* one_joint_names[robot::kJointsPerLeg] = {"hips", "knees", "ankles"};
  for (int in_leg = 0; in_leg < robot::kJointsPerLeg; ++in_leg) {
    Segment& segment = add_segment(one_joint_names[in_leg], SegmentUse::fit, options.chirp_s);
    for (int leg = 0; leg < robot::kLegCount; ++leg) {
      const std::size_t joint = std::size_t(robot::actuated_joint_index(leg, in_leg));
      JointSignal& signal = segment.joints[joint];
      signal.kind = SignalKind::chirp;
      signal.amplitude_rad = float(amplitude[joint]);
      signal.start_frequency_hz = float(options.start_frequency_hz);
      signal.end_frequency_hz = float(options.end_frequency_hz);
    }
  }
  // Log-spaced frequencies, twice as many as the joints' sines: the fit's on the even ones,
  // the check's on the odd ones, so the check excites the robot at frequencies the fit never
  // saw.
  const std::size_t grid_size = 2 * kJoints * kSinesPerJoint;
  std::vector<double> grid(grid_size);
  for (std::size_t index = 0; index < grid_size; ++index) {
    grid[index] = options.start_frequency_hz *
                  std::pow(options.end_frequency_hz / options.start_frequency_hz,
                           double(index) / double(grid_size - 1));
  }
  Segment& together = add_segment("together", SegmentUse::fit, options.together_s);
  Segment& check = add_segment("check", SegmentUse::check, options.check_s);
  for (int joint = 0; joint < kJoints; ++joint) {
    const std::size_t j = std::size_t(joint);
    // Joint j takes every (2 * 6)-th frequency from its own start: no two joints share one.
    together.joints[j] = multisine(grid, 2 * j, 2 * kJoints, amplitude[j], 0.0);
    check.joints[j] = multisine(grid, 2 * j + 1, 2 * kJoints, amplitude[j], 1.0 + double(j));
  }
  return plan;
}

PlanRobotCheck check_one(const CalibrationPlan& plan, const Design& design, const RobotModel& stand,
                         const RunConfig& config, const BuiltRobot& built, std::string name) {
  RunConfig stand_config = config;
  stand_config.episode.control_steps = int(plan.total_ticks());
  EpisodeRunner runner(stand, stand_config);
  PlanCommandSource source(plan, config.actuator);
  EpisodeRecording recording;
  runner.run(design, 0, &recording, &source, &built);
  PlanRobotCheck check;
  check.robot = std::move(name);
  check.least_margin_rad = 1e9;
  for (const StepRecord& step : recording.steps) {
    for (int joint = 0; joint < kJoints; ++joint) {
      const std::size_t j = std::size_t(joint);
      const JointBinding& binding = stand.joints()[j];
      const double margin = std::min(step.angle_rad[j] - binding.range_min_rad,
                                     binding.range_max_rad - step.angle_rad[j]);
      if (margin < check.least_margin_rad) {
        check.least_margin_rad = margin;
        check.closest_joint = joint;
      }
      const double torque = std::abs(step.motor_torque_nm[j]);
      check.largest_motor_torque_nm = std::max(check.largest_motor_torque_nm, torque);
      // What the envelope allows at this velocity in the torque's direction.
      const motor::TorqueSpeedLimits<double> limits{config.actuator.peak_torque_nm[j],
                                                    config.actuator.no_load_speed_rad_s[j]};
      const double direction = step.motor_torque_nm[j] >= 0 ? 1.0 : -1.0;
      const double available = std::abs(motor::deliverable_torque_nm(
          limits, direction * config.actuator.peak_torque_nm[j], step.velocity_rad_s[j]));
      check.largest_torque_fraction =
          std::max(check.largest_torque_fraction,
                   torque / std::max(available, 1e-9) / built.motor_torque_scale[j]);
    }
  }
  return check;
}

}  // namespace

PlanCheck check_plan(const CalibrationPlan& plan, const Design& design, const RobotModel& stand,
                     const RunConfig& config, const RobotVariations& variations,
                     const PlanDesignOptions& options) {
  PlanCheck check;
  check.robots.push_back(check_one(plan, design, stand, config, nominal_robot(stand), "nominal"));
  for (int index = 0; index < options.check_robots; ++index) {
    const std::uint64_t seed = options.first_robot_seed + std::uint64_t(index);
    check.robots.push_back(check_one(plan, design, stand, config,
                                     draw_robot(variations, stand, seed),
                                     "seed " + std::to_string(seed)));
  }
  check.least_margin_rad = 1e9;
  for (const PlanRobotCheck& robot : check.robots) {
    check.least_margin_rad = std::min(check.least_margin_rad, robot.least_margin_rad);
    check.largest_torque_fraction =
        std::max(check.largest_torque_fraction, robot.largest_torque_fraction);
  }
  check.passed = check.least_margin_rad >= options.margin_rad &&
                 check.largest_torque_fraction <= 1.0 + 1e-9;
  return check;
}

DesignedPlan design_calibration_plan(const Design& design, const RobotModel& stand,
                                     const RunConfig& config, const RobotVariations& variations,
                                     const PlanDesignOptions& options) {
  if (!stand.on_stand()) throw InputError("a calibration plan is designed on the stand model");
  DesignedPlan designed;
  for (const double scale : kAmplitudeScales) {
    designed.plan = make_plan(design, stand, config, options, scale);
    designed.amplitude_scale = scale;
    designed.check = check_plan(designed.plan, design, stand, config, variations, options);
    if (designed.check.passed) return designed;
  }
  const PlanRobotCheck* worst = &designed.check.robots.front();
  for (const PlanRobotCheck& robot : designed.check.robots) {
    if (robot.least_margin_rad < worst->least_margin_rad) worst = &robot;
  }
  throw InputError(
      "no calibration plan keeps the joints " + std::to_string(options.margin_rad) +
      " rad inside their ranges: at the smallest excitation " +
      std::string(robot::kActuatedJointNames[std::size_t(worst->closest_joint)]) + " of robot " +
      worst->robot + " comes within " + std::to_string(worst->least_margin_rad) + " rad");
}

}  // namespace ep::identify
