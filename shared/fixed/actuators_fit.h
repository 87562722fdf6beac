// Whether the drivers fitted to a robot (its actuators file) can carry what the weights were
// trained for: each joint's peak torque within the driver's torque range, its no-load speed
// within the velocity range, and its whole joint range (plus the firmware's margin, through the
// mounting) within the position range. A driver that cannot encode a value would clamp it
// silently, running the design outside the envelope it was trained in, so the firmware refuses
// to start and the HIL refuses the bench. No heap, no exceptions.
#pragma once

#include <array>
#include <cstdio>
#include <span>

#include "shared/fixed/controller_weights.h"
#include "shared/fixed/scale_conversion.h"
#include "shared/motor/actuators_config.h"

namespace ep::fixed {

struct ActuatorsFit {
  int joint = -1;             // the first joint that does not fit; -1: all fit
  const char* field = "";     // the actuators file's key: "ranges.torque_nm", ...
  float needed_min = 0;       // what the weights need of that range [its unit]
  float needed_max = 0;
  float available_min = 0;    // what the driver encodes
  float available_max = 0;
  bool fits() const { return joint < 0; }
};

// The first limit of `weights` that the drivers of `actuators` cannot carry.
inline ActuatorsFit check_actuators_fit(const ControllerWeights& weights,
                                        const motor::ActuatorsConfig& actuators) {
  const motor::ActuatorRanges& ranges = actuators.ranges;
  const double angle_per_step = scale_value(weights.input_scale);
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    const JointActuator& actuator = weights.actuators[std::size_t(joint)];
    const float peak_nm = float(actuator.torque_limit * scale_value(weights.torque_scale));
    const float speed = actuator.no_load_speed_rad_s;
    // Motor position = zero offset + direction * joint angle, at both ends of the range.
    const float margin = actuators.joint_range_margin_rad;
    const float offset = actuators.zero_offset_rad[std::size_t(joint)];
    const float low = float(actuator.position_min * angle_per_step) - margin;
    const float high = float(actuator.position_max * angle_per_step) + margin;
    const float motor_low = actuator.direction > 0 ? offset + low : offset - high;
    const float motor_high = actuator.direction > 0 ? offset + high : offset - low;
    // What the weights need of each range, give or take half a step of the weights' own
    // quantization (a 12 N m peak is stored as 12.0002 N m at its torque scale).
    struct Need {
      const char* field;
      float min;
      float max;
      motor::ValueRange range;
      float slack;
    };
    const float torque_slack = float(0.5 * scale_value(weights.torque_scale));
    const float angle_slack = float(0.5 * angle_per_step);
    const std::array<Need, 3> needs = {
        {{"ranges.torque_nm", -peak_nm, peak_nm, ranges.torque_nm, torque_slack},
         {"ranges.velocity_rad_s", -speed, speed, ranges.velocity_rad_s, 0.0f},
         {"ranges.position_rad", motor_low, motor_high, ranges.position_rad, angle_slack}}};
    for (const Need& need : needs) {
      if (need.min < need.range.min - need.slack || need.max > need.range.max + need.slack) {
        return {joint, need.field, need.min, need.max, need.range.min, need.range.max};
      }
    }
  }
  return {};
}

// The misfit in words into `out` (NUL-terminated), naming the field and the joint.
inline void describe_actuators_fit(const ActuatorsFit& fit, std::span<char> out) {
  if (out.empty()) return;
  if (fit.fits()) {
    std::snprintf(out.data(), out.size(), "the drivers fit the weights");
    return;
  }
  const std::string_view joint = robot::kActuatedJointNames[std::size_t(fit.joint)];
  std::snprintf(out.data(), out.size(),
                "%s [%g, %g] cannot carry %.*s's [%g, %g] that the weights were trained for",
                fit.field, double(fit.available_min), double(fit.available_max),
                int(joint.size()), joint.data(), double(fit.needed_min), double(fit.needed_max));
}

}  // namespace ep::fixed
