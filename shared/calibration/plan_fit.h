// Whether a calibration plan may be played with a robot's weights: the same control period, a
// torque clamp within each joint's peak torque (the envelope the weights carry), and every
// reference, centre plus the largest excursion of each segment's signal, inside the joint's
// range. The firmware refuses a plan that does not fit (exit status 2, naming the field) before
// it touches the bus; `ep calibration-plan` checks what it writes the same way. No heap, no
// exceptions.
#pragma once

#include <array>
#include <cstdio>
#include <span>

#include "shared/calibration/calibration_plan.h"
#include "shared/fixed/controller_weights.h"
#include "shared/fixed/scale_conversion.h"

namespace ep::calibration {

struct PlanFit {
  int joint = -1;        // the first joint that does not fit; -1: the plan fits
  int segment = -1;      // the segment, where the problem is one segment's
  const char* field = "";  // the plan file's key
  float needed_min = 0;    // what the plan asks [its unit]
  float needed_max = 0;
  float allowed_min = 0;   // what the weights allow
  float allowed_max = 0;
  bool period_differs = false;
  bool fits() const { return joint < 0 && !period_differs; }
};

inline PlanFit check_plan_fit(const CalibrationPlan& plan, const fixed::ControllerWeights& weights) {
  PlanFit fit;
  if (plan.control_period_us != weights.control_period_us) {
    fit.period_differs = true;
    fit.field = "control_period_us";
    fit.needed_min = fit.needed_max = float(plan.control_period_us);
    fit.allowed_min = fit.allowed_max = float(weights.control_period_us);
    return fit;
  }
  const double angle_per_step = fixed::scale_value(weights.input_scale);
  for (int joint = 0; joint < kJointCount; ++joint) {
    const std::size_t j = std::size_t(joint);
    const fixed::JointActuator& actuator = weights.actuators[j];
    const float peak_nm = float(actuator.torque_limit * fixed::scale_value(weights.torque_scale));
    const float low = float(actuator.position_min * angle_per_step);
    const float high = float(actuator.position_max * angle_per_step);
    if (!(plan.torque_limit_nm[j] <= peak_nm)) {
      return {joint, -1, "torque_limit_nm", -plan.torque_limit_nm[j], plan.torque_limit_nm[j],
              -peak_nm, peak_nm, false};
    }
    if (!(plan.centre_rad[j] >= low && plan.centre_rad[j] <= high)) {
      return {joint, -1, "centre_rad", plan.centre_rad[j], plan.centre_rad[j], low, high, false};
    }
    for (int index = 0; index < plan.segment_count; ++index) {
      const float bound = signal_bound_rad(plan.segments[std::size_t(index)].joints[j]);
      const float reach_low = plan.centre_rad[j] - bound;
      const float reach_high = plan.centre_rad[j] + bound;
      if (!(reach_low >= low && reach_high <= high)) {
        return {joint, index, "joints", reach_low, reach_high, low, high, false};
      }
    }
  }
  return fit;
}

// The misfit in words into `out` (NUL-terminated), naming the field and the joint.
inline void describe_plan_fit(const PlanFit& fit, std::span<char> out) {
  if (out.empty()) return;
  if (fit.fits()) {
    std::snprintf(out.data(), out.size(), "the plan fits the weights");
    return;
  }
  if (fit.period_differs) {
    std::snprintf(out.data(), out.size(),
                  "control_period_us: the plan runs at %g us, the weights at %g us",
                  double(fit.needed_min), double(fit.allowed_min));
    return;
  }
  const std::string_view joint = robot::kActuatedJointNames[std::size_t(fit.joint)];
  if (fit.segment >= 0) {
    std::snprintf(out.data(), out.size(),
                  "segments[%d].joints.%.*s: the reference reaches [%g, %g] rad, outside the "
                  "joint's range [%g, %g] rad in the weights",
                  fit.segment, int(joint.size()), joint.data(), double(fit.needed_min),
                  double(fit.needed_max), double(fit.allowed_min), double(fit.allowed_max));
  } else if (fit.field == std::string_view("torque_limit_nm")) {
    std::snprintf(out.data(), out.size(),
                  "torque_limit_nm: %.*s's %g N m exceeds the peak torque %g N m of the weights' "
                  "envelope",
                  int(joint.size()), joint.data(), double(fit.needed_max), double(fit.allowed_max));
  } else {
    std::snprintf(out.data(), out.size(),
                  "%s: %.*s's %g rad lies outside the joint's range [%g, %g] rad in the weights",
                  fit.field, int(joint.size()), joint.data(), double(fit.needed_min),
                  double(fit.allowed_min), double(fit.allowed_max));
  }
}

}  // namespace ep::calibration
